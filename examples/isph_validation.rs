//! The fluid's validation study: every case at several resolutions, error against
//! resolution and wall time, written to `docs/validation/isph.md` and `isph.csv`, with the
//! plots `isph_hydrostatic.png`, `isph_taylor_green.png`, `isph_poiseuille.png`,
//! `isph_standing_wave.png`, `isph_dam_break.png` and `isph_buchner_p1.png`.
//!
//! ```text
//! cargo run --release --example isph_validation -- [OUT_DIR=docs/validation]
//! ```

mod common;
use floe::scenario::plot;

use floe::isph::cases::{
    Cost, buchner, buchner_params, front_error, hydrostatic_tank, martin_moyce, mean_over,
    poiseuille, reference_points, standing_wave, taylor_green, wave_params,
};
use floe::isph::{ConjugateGradient, FluidParams, SparseCholesky};
use plot::{Panel, Series};
use std::fmt::Write as _;
use std::path::Path;

const HYDROSTATIC: &str = "hydrostatic tank 2-D, 10 s";
const TAYLOR_GREEN: &str = "Taylor–Green Re = 100, t ≤ 1";
const POISEUILLE: &str = "Poiseuille (Morris 1997), steady";
const MARTIN_MOYCE: &str = "dam break, Martin & Moyce (1952) front, T ≤ 3.3";
const BUCHNER: &str = "dam break, Buchner (2002) P1 plateau, t* ∈ [3.2, 4.5]";
const STANDING: [&str; 3] = [
    "standing wave (d = 1.2 m, λ = 3.428 m), mode 1, 8 periods",
    "standing wave (d = 1.2 m, λ = 3.428 m), mode 2, 8 periods",
    "standing wave, interior part 2 e₂ − e₁ (progressive-wave dispersion)",
];
const DE_COURCY: &str =
    "dam break, P1 plateau against De Courcy et al. (2024)'s H/400 simulation, t* ∈ [3.2, 4.5]";

/// The mean of `p*` over `t* ∈ [3.2, 4.5]` and the first `t*` with `p* > 0.1` (the surge's
/// arrival at the probe) of a pressure history.
fn plateau_and_arrival(history: &[(f64, f64)]) -> (f64, f64) {
    let mean = mean_over(history, 3.2..=4.5);
    let arrival = history
        .iter()
        .find(|&&(_, p)| p > 0.1)
        .map_or(f64::INFINITY, |&(t, _)| t);
    (mean, arrival)
}

/// One row: case, resolution label and particles along its length scale, the pressure
/// solver where the case compares them, error measure and value, cost.
struct Row {
    case: &'static str,
    resolution: String,
    n: usize,
    solver: Option<&'static str>,
    measure: &'static str,
    error: f64,
    cost: Cost,
}

/// One run as plotted: particles along the length scale, error, wall time (s).
struct Point {
    n: f64,
    error: f64,
    wall: f64,
}

/// The rows of `case` (and of `solver`, where given) as points.
fn points(rows: &[Row], case: &str, solver: Option<&str>) -> Vec<Point> {
    rows.iter()
        .filter(|r| r.case == case && (solver.is_none() || r.solver == solver))
        .map(|r| Point {
            n: r.n as f64,
            error: r.error,
            wall: r.cost.wall_seconds,
        })
        .collect()
}

/// Two log-log panels of one case: its error against wall time, and against resolution (or
/// `right` instead, where given), one series per `(name, points)`.
fn case_plot(
    path: &Path,
    title: &str,
    error_label: &str,
    n_label: &str,
    series: &[(&str, Vec<Point>)],
    right: Option<Panel>,
) -> Result<(), String> {
    let curves = |f: fn(&Point) -> (f64, f64)| {
        series
            .iter()
            .enumerate()
            .map(|(style, (name, p))| Series {
                name: name.to_string(),
                points: p.iter().map(f).collect(),
                style,
            })
            .collect()
    };
    let left = Panel {
        title: format!("{title}: error against wall time"),
        x_label: "wall time (s)".into(),
        y_label: error_label.into(),
        log_x: true,
        log_y: true,
        series: curves(|p| (p.wall, p.error)),
    };
    let right = right.unwrap_or_else(|| Panel {
        title: format!("{title}: error against resolution"),
        x_label: n_label.into(),
        y_label: error_label.into(),
        log_x: true,
        log_y: true,
        series: curves(|p| (p.n, p.error)),
    });
    plot::line_plot(path, 2, &[left, right])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = common::out_dir(0, "docs/validation")?;
    let mut rows = Vec::new();
    for n in [20, 40] {
        for (name, solver) in [
            (
                "CG + IC(0)",
                Box::new(ConjugateGradient::default()) as Box<dyn floe::isph::PressureSolver>,
            ),
            ("sparse Cholesky", Box::new(SparseCholesky)),
        ] {
            let r = hydrostatic_tank::<2>(1.0, 1.0, n, 10.0, solver)?;
            rows.push(Row {
                case: HYDROSTATIC,
                resolution: format!("{n} over depth, {name}"),
                n,
                solver: Some(name),
                measure: "pressure L2",
                error: r.pressure_l2,
                cost: r.cost,
            });
        }
    }
    let r = hydrostatic_tank::<2>(1.0, 1.0, 40, 100.0, Box::new(ConjugateGradient::default()))?;
    rows.push(Row {
        case: "hydrostatic tank 2-D, 100 s",
        resolution: "40 over depth".into(),
        n: 40,
        solver: None,
        measure: "pressure L2",
        error: r.pressure_l2,
        cost: r.cost,
    });
    let r = hydrostatic_tank::<3>(0.3, 0.3, 12, 10.0, Box::new(ConjugateGradient::default()))?;
    rows.push(Row {
        case: "hydrostatic tank 3-D, 10 s",
        resolution: "12 over depth".into(),
        n: 12,
        solver: None,
        measure: "pressure L2",
        error: r.pressure_l2,
        cost: r.cost,
    });
    for n in [25, 50, 100] {
        let r = taylor_green(n, 100.0, 1.0)?;
        rows.push(Row {
            case: TAYLOR_GREEN,
            resolution: format!("{n} × {n}"),
            n,
            solver: None,
            measure: "worst KE error",
            error: r.worst_ke_error,
            cost: r.cost,
        });
    }
    for n in [10, 20, 40] {
        let r = poiseuille(n, 1.0)?;
        rows.push(Row {
            case: POISEUILLE,
            resolution: format!("{n} across"),
            n,
            solver: None,
            measure: "profile L2",
            error: r.profile_l2,
            cost: r.cost,
        });
    }

    for n in [15, 30, 60] {
        let dx = 1.2 / n as f64;
        let runs = [1, 2].map(|mode| {
            standing_wave(
                mode as f64 * 3.428 / 2.0,
                1.2,
                0.02,
                mode,
                n,
                8.0,
                wave_params(1.2),
            )
        });
        let [one, two] = runs;
        let (one, two) = (one?, two?);
        let errors = [one.period_error(), two.period_error()];
        for (k, r) in [&one, &two].into_iter().enumerate() {
            rows.push(Row {
                case: STANDING[k],
                resolution: format!(
                    "{n} over depth, Δx = {:.0} mm, error {:+.2}%",
                    dx * 1e3,
                    100.0 * errors[k]
                ),
                n,
                solver: None,
                measure: "|period error| against linear theory",
                error: errors[k].abs(),
                cost: r.cost,
            });
        }
        let interior: f64 = 2.0 * errors[1] - errors[0];
        rows.push(Row {
            case: STANDING[2],
            resolution: format!(
                "{n} over depth, Δx = {:.0} mm, error {:+.2}%",
                dx * 1e3,
                100.0 * interior
            ),
            n,
            solver: None,
            measure: "|period error| against linear theory",
            error: interior.abs(),
            cost: Cost {
                fluid_particles: one.cost.fluid_particles + two.cost.fluid_particles,
                boundary_particles: one.cost.boundary_particles + two.cost.boundary_particles,
                steps: one.cost.steps + two.cost.steps,
                wall_seconds: one.cost.wall_seconds + two.cost.wall_seconds,
            },
        });
    }

    let reference = |name: &str| -> Result<Vec<(f64, f64)>, std::io::Error> {
        Ok(reference_points(&std::fs::read_to_string(
            Path::new("tests/reference").join(name),
        )?))
    };
    let front = reference("damBreak_MartinMoyce1952_n2eq1_front.csv")?;
    for n in [20, 40, 80] {
        let r = martin_moyce(0.2, n, 3.35, FluidParams::water(), |_, _| {})?;
        let (shift, error) = front_error(&r.history, &front, 0.3);
        let reached = r.history.last().map_or(0.0, |h| h.0);
        rows.push(Row {
            case: MARTIN_MOYCE,
            resolution: format!("{n} across, release shift {shift:+.2}, reached T = {reached:.2}"),
            n,
            solver: None,
            measure: "RMS of Z",
            error,
            cost: r.cost,
        });
    }
    // P1 against the experiment and against a converged simulation of the same 2-D flow.
    let experiment = reference("damBreak_Buchner2002_exp_P1.csv")?;
    let simulation = reference("damBreak_DeCourcy2024_sim_P4.csv")?;
    let references = [(BUCHNER, &experiment), (DE_COURCY, &simulation)]
        .map(|(case, points)| (case, plateau_and_arrival(points)));
    // The runs first, the references drawn over them.
    let mut pressure_series = Vec::new();
    for (k, n) in [20, 30, 40].into_iter().enumerate() {
        let r = buchner(0.6, n, &[0.16], 7.0, buchner_params())?;
        let history = r.series(0);
        let (p, a) = plateau_and_arrival(&history);
        let reached = history.last().map_or(0.0, |h| h.0);
        for &(case, (plateau, arrival)) in &references {
            rows.push(Row {
                case,
                resolution: format!(
                    "{n} over H, arrival {:+.2} in t*, reached t* = {reached:.2}",
                    a - arrival
                ),
                n,
                solver: None,
                measure: "relative error of mean p*",
                error: (p - plateau).abs() / plateau,
                cost: r.cost,
            });
        }
        pressure_series.push(Series {
            name: format!("{n} over H"),
            points: history,
            style: k + 2,
        });
    }
    pressure_series.push(Series {
        name: "experiment (Buchner 2002)".into(),
        points: experiment,
        style: 0,
    });
    pressure_series.push(Series {
        name: "simulation, H/400 (De Courcy et al. 2024)".into(),
        points: simulation,
        style: 1,
    });

    let mut md = String::from(
        "# Incompressible fluid (floe-isph): validation\n\n\
         Generated by `cargo run --release --example isph_validation` (do not edit). Error,\n\
         resolution and wall time of each run, on this machine with all threads (compare\n\
         within the table only).\n\n\
         | case | resolution | error measure | error | fluid particles | steps | wall time (s) | µs per particle-step |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in &rows {
        let per = r.cost.wall_seconds * 1e6
            / (r.cost.fluid_particles as f64 * r.cost.steps.max(1) as f64);
        writeln!(
            md,
            "| {} | {} | {} | {:.3e} | {} | {} | {:.2} | {:.1} |",
            r.case,
            r.resolution,
            r.measure,
            r.error,
            r.cost.fluid_particles,
            r.cost.steps,
            r.cost.wall_seconds,
            per
        )?;
    }
    md.push_str(&format!("\nThreads: {}.\n", rayon::current_num_threads()));
    md.push_str(
        "\n## Plots\n\n\
         Written by the same command, from the rows above (log-log; wall time as in the table).\n\n\
         ![Hydrostatic tank 2-D, 10 s: pressure error and wall time of CG + IC(0) and sparse \
         Cholesky](isph_hydrostatic.png)\n\n\
         ![Taylor–Green Re = 100: worst kinetic-energy error against wall time and \
         resolution](isph_taylor_green.png)\n\n\
         ![Poiseuille: profile error against wall time and resolution](isph_poiseuille.png)\n\n\
         ![Standing waves at the paper's depth and wavelength: period error against wall \
         time and resolution](isph_standing_wave.png)\n\n\
         ![Dam breaks: Martin & Moyce front RMS error and Buchner plateau error against wall \
         time and resolution](isph_dam_break.png)\n\n\
         ![Buchner dam break: pressure at P1 over the experiment and De Courcy et al.'s \
         simulation](isph_buchner_p1.png)\n",
    );
    std::fs::write(out.join("isph.md"), md)?;
    common::write_csv(
        &out.join("isph.csv"),
        "case,resolution,measure,error,fluid_particles,steps,wall_s",
        rows.iter().map(|r| {
            format!(
                "\"{}\",\"{}\",\"{}\",{:.6e},{},{},{:.3}",
                r.case,
                r.resolution,
                r.measure,
                r.error,
                r.cost.fluid_particles,
                r.cost.steps,
                r.cost.wall_seconds
            )
        }),
    )?;

    let solvers = ["CG + IC(0)", "sparse Cholesky"]
        .map(|name| (name, points(&rows, HYDROSTATIC, Some(name))));
    let cost = Panel {
        title: "Hydrostatic tank 2-D, 10 s: wall time against resolution".into(),
        x_label: "particles over depth".into(),
        y_label: "wall time (s)".into(),
        log_x: true,
        log_y: true,
        series: solvers
            .iter()
            .enumerate()
            .map(|(style, (name, p))| Series {
                name: name.to_string(),
                points: p.iter().map(|p| (p.n, p.wall)).collect(),
                style,
            })
            .collect(),
    };
    case_plot(
        &out.join("isph_hydrostatic.png"),
        "Hydrostatic tank 2-D, 10 s",
        "pressure L2 error",
        "particles over depth",
        &solvers,
        Some(cost),
    )?;
    case_plot(
        &out.join("isph_taylor_green.png"),
        "Taylor–Green Re = 100",
        "worst kinetic-energy error",
        "particles per side",
        &[("25², 50², 100²", points(&rows, TAYLOR_GREEN, None))],
        None,
    )?;
    case_plot(
        &out.join("isph_poiseuille.png"),
        "Poiseuille",
        "profile L2 error",
        "particles across",
        &[("10, 20, 40 across", points(&rows, POISEUILLE, None))],
        None,
    )?;
    case_plot(
        &out.join("isph_standing_wave.png"),
        "Standing waves, d = 1.2 m, λ = 3.428 m",
        "|period error|",
        "particles over the depth",
        &[
            ("mode 1, 15/30/60", points(&rows, STANDING[0], None)),
            ("mode 2, 15/30/60", points(&rows, STANDING[1], None)),
            ("interior 2e₂ − e₁", points(&rows, STANDING[2], None)),
        ],
        None,
    )?;
    case_plot(
        &out.join("isph_dam_break.png"),
        "Dam breaks",
        "relative error",
        "particles across (M&M) / over H (Buchner)",
        &[
            (
                "Martin & Moyce front, 20/40/80",
                points(&rows, MARTIN_MOYCE, None),
            ),
            ("Buchner P1 plateau, 20/30/40", points(&rows, BUCHNER, None)),
            (
                "P1 plateau against De Courcy, 20/30/40",
                points(&rows, DE_COURCY, None),
            ),
        ],
        None,
    )?;
    plot::line_plot(
        &out.join("isph_buchner_p1.png"),
        1,
        &[Panel {
            title: "Buchner dam break: pressure at P1 (y = 0.16 m)".into(),
            x_label: "t* = t √(g/H)".into(),
            y_label: "p* = p/(ρ g H)".into(),
            log_x: false,
            log_y: false,
            series: pressure_series,
        }],
    )?;
    println!(
        "wrote {}/isph.md, isph.csv and its PNG plots",
        out.display()
    );
    Ok(())
}
