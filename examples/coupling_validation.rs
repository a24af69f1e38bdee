//! The coupling's validation study (issue 6): error, resolution and wall time of every
//! coupled case, written to `docs/validation/coupling.md`, `coupling.csv` and `coupling.png`.
//!
//! - floating rigid box at rest (density ratios 0.5 and 0.917, 20 and 40 particles over the
//!   depth): draft against Archimedes; heave period of the first excursion and of the first
//!   crossings against linear potential flow in the same tank (`cases::tank_heave`); the
//!   worst step's Newton residual of the interface forces;
//! - the same box released 1 cm higher (6 s): with the divergence-free source at 20 over the
//!   depth, the heave period while the swing is large (t < 1.5 s) and once it has decayed
//!   (t ≥ 3 s); with the paper scene's source (`PpeSource::Blend(0.05)`, the step capped at
//!   2.25 ms) at 20 and 40 over the depth, also the draft and the first five crossings;
//! - hydrostatic plate (O'Connor & Rogers 2021): mid-span deflection over t ∈ [0.25, 0.5] s
//!   against plate theory and against the same plate loaded dry, with the default solid
//!   (linear gradient, clamped particles) at `PLATE` particles through the thickness, and
//!   with the quadratic gradient and the clamp as its face at 4;
//! - elastic gate (Antoci et al. 2007, `E = 7.8 MPa`, `ν = 0.47`, 3 across, 0.4 s): peak tip
//!   displacements against the experiment and another SPH code; closest approach of the
//!   water to the gate;
//! - violently sloshing tank with a floating plate (10 periods, 10 over the depth): closest
//!   approach of the water to the plate and the walls;
//! - melting block (the CI variant: Δx = 2 mm, the block at 0 °C with 99.5% of its latent
//!   heat supplied, 2 s): mass and energy across the conversions.
//!
//! ```text
//! cargo run --release --example coupling_validation -- [OUT_DIR=docs/validation] [PLATE=3,4]
//! ```
//! 22 minutes on two cores beside a two-thread run (1304 s, session 27); the gate (746 s),
//! the floating boxes (272 s) and the 4-across plates (51 s, 167 s) are most of it.

mod common;
use floe::scenario::plot;

use floe::coupling::CouplingIterations;
use floe::coupling::cases::{
    BoxSample, ElasticGate, FloatingBox, FloatingBoxRun, HydrostaticPlate, MeltingBlock,
    dry_plate_deflection, elastic_gate, floating_box, heave_period, hydrostatic_plate,
    melting_block, sloshing_tank, tank_heave,
};
use floe::elastic::{ClampModel, ElasticParams, GradientOrder};
use floe::isph::PpeSource;
use std::fmt::Write as _;
use std::path::Path;

/// The experiment's peak gate-tip displacements read from Antoci et al.'s plots (m; the
/// vertical one the middle of its 12–15 mm), and another SPH code's at `E = 7.8 MPa`.
const GATE_PEAKS: [(&str, f64, f64); 2] = [
    ("the experiment", 0.040, 0.0135),
    ("another SPH code", 0.0458, 0.0196),
];

/// One line of the study: a measured `value` against its `reference` (`error` their relative
/// difference; for bounds and conservation laws, whose reference is a limit or zero, the
/// value itself), with the run's size and cost.
struct Row {
    case: &'static str,
    variant: String,
    resolution: String,
    measure: String,
    value: f64,
    reference: f64,
    error: f64,
    particles: usize,
    steps: usize,
    wall_s: f64,
}

/// A row whose error is `value / reference − 1`.
fn against(
    case: &'static str,
    variant: &str,
    resolution: &str,
    measure: String,
    (value, reference): (f64, f64),
    (particles, steps, wall_s): (usize, usize, f64),
) -> Row {
    Row {
        case,
        variant: variant.into(),
        resolution: resolution.into(),
        measure,
        value,
        reference,
        error: value / reference - 1.0,
        particles,
        steps,
        wall_s,
    }
}

/// A row of a bound or a conservation law: its error is the value itself.
fn bound(
    case: &'static str,
    variant: &str,
    resolution: &str,
    measure: &str,
    (value, limit): (f64, f64),
    cost: (usize, usize, f64),
) -> Row {
    Row {
        error: value,
        ..against(
            case,
            variant,
            resolution,
            measure.into(),
            (value, limit),
            cost,
        )
    }
}

/// The floating box of the issue: 0.2 m × 0.1 m in a tank 0.6 m wide with 0.2 m of water,
/// free, released `release` whole spacings above its lattice-rounded draft.
/// `blend`: the density-invariant weight of the PPE source (0: divergence-free), with the
/// step capped at [`BLEND_MAX_DT`].
fn box_case(ratio: f64, n_depth: usize, t_end: f64, release: u32, blend: f64) -> FloatingBox {
    let (depth, height) = (0.2, 0.1);
    let dx = depth / n_depth as f64;
    FloatingBox {
        tank_width: 0.6,
        depth,
        size: (0.2, height),
        density_ratio: ratio,
        initial_draft: ((ratio * height / dx).round() - f64::from(release)) * dx,
        n_depth,
        t_end,
        free: true,
        relaxation: 1.0,
        coupling: CouplingIterations::default(),
        sway: None,
        lid: None,
        cavitation_pressure: f64::NEG_INFINITY,
        source: PpeSource::with_density_weight(blend),
        max_dt: if blend > 0.0 {
            BLEND_MAX_DT
        } else {
            f64::INFINITY
        },
    }
}

/// The step cap of the blended floating boxes (s): the blended source's density term is
/// weighted by `1/Δt²` and the box's equilibrium depends on the step (`FloatingBox::max_dt`);
/// from 9.1 ms (the fluid's own limit at 20 over the depth) to 4.5 and 2.25 ms the draft
/// at 20 over the depth goes −1.9%, +0.4%, +0.6% (ratio 0.917), −0.8%, −0.4%, +0.3% (0.5).
const BLEND_MAX_DT: f64 = 2.25e-3;

/// Mean of `f` over the samples with `t ≥ from`.
fn mean_from(run: &FloatingBoxRun, from: f64, f: fn(&BoxSample) -> f64) -> f64 {
    let v: Vec<f64> = run.samples.iter().filter(|s| s.t >= from).map(f).collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// A named curve of the plot: (t, value) points.
type Curve = (String, Vec<(f64, f64)>);

/// The floating-box rows; returns the release-one runs' heave (t, centre − its mean) for
/// the plot.
fn floating_boxes(rows: &mut Vec<Row>) -> Result<Vec<Curve>, String> {
    const CASE: &str = "floating box at rest";
    let mut curves = Vec::new();
    for ratio in [0.5, 0.917] {
        let variant = format!("ρ_s/ρ = {ratio}");
        for (n_depth, t_end, release, blend) in [
            (20, 3.0, 0, 0.0),
            (40, 3.0, 0, 0.0),
            (20, 6.0, 1, 0.0),
            (20, 6.0, 1, 0.05),
            (40, 6.0, 2, 0.05),
        ] {
            let case = box_case(ratio, n_depth, t_end, release, blend);
            let run = floating_box(&case).map_err(|e| e.to_string())?;
            let tank = tank_heave(&case).ok_or("no heave mode in the tank")?.period;
            let resolution = format!("{n_depth} over the depth");
            let cost = (
                run.particles.0 + run.particles.1,
                run.samples.len(),
                run.wall_seconds,
            );
            let newton = run
                .samples
                .iter()
                .map(|s| s.newton_residual)
                .fold(0.0, f64::max);
            let mut variant = variant.clone();
            if release > 0 {
                let lift = f64::from(release) * case.depth / n_depth as f64;
                variant += &format!(", released {:.0} mm higher", 1e3 * lift);
            }
            if blend > 0.0 {
                variant += &format!(
                    ", PPE source {:.0}% density-invariant, Δt ≤ {} ms",
                    100.0 * blend,
                    1e3 * BLEND_MAX_DT
                );
            }
            rows.push(bound(
                CASE,
                &variant,
                &resolution,
                "Newton residual |ΣF| / Σ|F|, worst step",
                (newton, 0.0),
                cost,
            ));
            // The runs judged against the issue's points (the released divergence-free run is
            // for its windows only), over the last third of the run.
            let judged = release == 0 || blend > 0.0;
            let settled_from = 2.0 / 3.0 * t_end;
            if judged {
                let draft = mean_from(&run, settled_from, |s| s.draft);
                rows.push(against(
                    CASE,
                    &variant,
                    &resolution,
                    format!("draft (t ≥ {settled_from:.0} s) vs Archimedes"),
                    (draft, run.archimedes),
                    cost,
                ));
            }
            if release == 0 {
                let lowest = run
                    .samples
                    .iter()
                    .min_by(|a, b| a.bottom.total_cmp(&b.bottom))
                    .ok_or("no samples")?;
                rows.push(against(
                    CASE,
                    &variant,
                    &resolution,
                    "heave period, twice the first excursion, vs tank potential flow".into(),
                    (2.0 * lowest.t, tank),
                    cost,
                ));
            }
            if judged {
                let equilibrium = mean_from(&run, settled_from, |s| s.centre);
                if let Some(period) = heave_period(&run.samples, equilibrium) {
                    rows.push(against(
                        CASE,
                        &variant,
                        &resolution,
                        "heave period, first five crossings, vs tank potential flow".into(),
                        (period, tank),
                        cost,
                    ));
                }
            }
            if release == 0 {
                continue;
            }
            for (from, to, what) in [(0.0, 1.5, "t < 1.5 s"), (3.0, t_end, "t ≥ 3 s")] {
                let window: Vec<BoxSample> = run
                    .samples
                    .iter()
                    .filter(|s| s.t >= from && s.t < to)
                    .copied()
                    .collect();
                let mean = window.iter().map(|s| s.centre).sum::<f64>() / window.len() as f64;
                let swing = window
                    .iter()
                    .map(|s| (s.centre - mean).abs())
                    .fold(0.0, f64::max);
                if let Some(period) = heave_period(&window, mean) {
                    rows.push(against(
                        CASE,
                        &variant,
                        &resolution,
                        format!(
                            "heave period, crossings at {what} (swing ±{:.1} mm), vs tank \
                             potential flow",
                            1e3 * swing
                        ),
                        (period, tank),
                        cost,
                    ));
                }
            }
            let settled = mean_from(&run, 3.0, |s| s.centre);
            curves.push((
                format!(
                    "{ratio}, {n_depth}/depth{}",
                    if blend > 0.0 { ", blend" } else { "" }
                ),
                run.samples
                    .iter()
                    .map(|s| (s.t, 1e3 * (s.centre - settled)))
                    .collect(),
            ));
        }
    }
    Ok(curves)
}

/// The hydrostatic-plate rows at `n_thick` particles through the plate with `solid`.
fn plate(
    rows: &mut Vec<Row>,
    n_thick: usize,
    variant: &str,
    solid: ElasticParams<2>,
) -> Result<(), String> {
    const CASE: &str = "hydrostatic plate (O'Connor & Rogers 2021)";
    let case = HydrostaticPlate {
        n_thick,
        t_end: 0.5,
        relaxation: 0.2,
        coupling: CouplingIterations::default(),
        max_dt: f64::INFINITY,
        solid: ElasticParams {
            background_damping: 0.02 * HydrostaticPlate::first_mode(),
            ..solid
        },
    };
    let dry_start = std::time::Instant::now();
    let dry = dry_plate_deflection(&case).map_err(|e| e.to_string())?;
    let dry_s = dry_start.elapsed().as_secs_f64();
    let run = hydrostatic_plate(&case).map_err(|e| e.to_string())?;
    let mean = run.mean_deflection(0.25, 0.5);
    let theory = HydrostaticPlate::theory();
    let resolution = format!("{n_thick} across the plate");
    let cost = (
        run.particles.0 + run.particles.1,
        run.samples.len(),
        run.wall_seconds,
    );
    rows.push(against(
        CASE,
        variant,
        &resolution,
        "mid-span deflection, mean over [0.25, 0.5] s, vs plate theory".into(),
        (mean, theory),
        cost,
    ));
    rows.push(against(
        CASE,
        variant,
        &resolution,
        "coupled vs dry plate (the coupling's share)".into(),
        (mean, dry),
        cost,
    ));
    rows.push(against(
        CASE,
        &format!("{variant}, dry"),
        &resolution,
        "dry plate under the column's load vs plate theory".into(),
        (dry, theory),
        (run.particles.1, 0, dry_s),
    ));
    Ok(())
}

/// The elastic-gate rows; returns the tip's (t, dx, dy) in mm for the plot.
fn gate(rows: &mut Vec<Row>) -> Result<Vec<(f64, f64, f64)>, String> {
    const CASE: &str = "elastic gate (Antoci et al. 2007)";
    let n_thick = 3;
    let run = elastic_gate(&ElasticGate {
        n_thick,
        youngs_modulus: 7.8e6,
        poisson_ratio: 0.47,
        t_end: 0.4,
        relaxation: 1.0,
        coupling: CouplingIterations::up_to(30),
        solid: ElasticParams {
            gradient: GradientOrder::Quadratic,
            hourglass: 5.0,
            clamp: ClampModel::Face,
            ..ElasticParams::default()
        },
        basin: None,
    })
    .map_err(|e| e.to_string())?;
    if let Some(e) = &run.stopped {
        return Err(format!("the elastic gate stopped: {e}"));
    }
    let variant = "E = 7.8 MPa, ν = 0.47, quadratic gradient, face clamp";
    let resolution = format!("{n_thick} across the gate");
    let cost = (
        run.particles.0 + run.particles.1,
        run.samples.len(),
        run.wall_seconds,
    );
    let peak = |f: fn(&floe::coupling::cases::GateSample) -> f64| {
        run.samples.iter().map(f).fold(0.0, f64::max)
    };
    let (px, py) = (peak(|s| s.dx), peak(|s| s.dy));
    for (source, rx, ry) in GATE_PEAKS {
        rows.push(against(
            CASE,
            variant,
            &resolution,
            format!("peak horizontal tip displacement vs {source}"),
            (px, rx),
            cost,
        ));
        rows.push(against(
            CASE,
            variant,
            &resolution,
            format!("peak vertical tip displacement vs {source}"),
            (py, ry),
            cost,
        ));
    }
    let closest = run
        .samples
        .iter()
        .map(|s| s.gaps.fluid_solid)
        .fold(1.0, f64::min);
    rows.push(bound(
        CASE,
        variant,
        &resolution,
        "closest water to the gate / Δx (bound ≥ 0.5)",
        (closest, 0.5),
        cost,
    ));
    Ok(run
        .samples
        .iter()
        .map(|s| (s.t, 1e3 * s.dx, 1e3 * s.dy))
        .collect())
}

/// The sloshing-tank rows (the CI test's size).
fn sloshing(rows: &mut Vec<Row>) -> Result<(), String> {
    const CASE: &str = "sloshing tank with a floating plate, 10 periods";
    let (n_depth, amplitude) = (10, 0.025);
    let run = floating_box(&sloshing_tank(n_depth, amplitude, 10.0)).map_err(|e| e.to_string())?;
    let cost = (
        run.particles.0 + run.particles.1,
        run.samples.len(),
        run.wall_seconds,
    );
    let variant = format!("sway amplitude {amplitude} m at the first mode");
    let resolution = format!("{n_depth} over the depth");
    let closest = |f: fn(&floe::coupling::cases::Gaps) -> f64| {
        run.samples.iter().map(|s| f(&s.gaps)).fold(1.0, f64::min)
    };
    rows.push(bound(
        CASE,
        &variant,
        &resolution,
        "closest water to the plate / Δx (bound ≥ 0.5)",
        (closest(|g| g.fluid_solid), 0.5),
        cost,
    ));
    rows.push(bound(
        CASE,
        &variant,
        &resolution,
        "closest water to the walls / Δx (bound ≥ 0.5)",
        (closest(|g| g.fluid_wall), 0.5),
        cost,
    ));
    Ok(())
}

/// The melting-block rows (the CI variant).
fn melting(rows: &mut Vec<Row>) -> Result<(), String> {
    const CASE: &str = "melting block in still water, insulated tank";
    let dx = 0.002;
    let run = melting_block(&MeltingBlock {
        dx,
        water_temperature: 20.0,
        ice_temperature: 0.0,
        ice_liquid_fraction: 0.995,
        t_end: 2.0,
    })
    .map_err(|e| e.to_string())?;
    let worst = |f: fn(&floe::coupling::cases::MeltSample) -> f64| {
        run.samples.iter().map(|s| f(s).abs()).fold(0.0, f64::max)
    };
    let converted = run.samples.last().map_or(0, |s| s.converted);
    let variant = format!(
        "ice at 0 °C, φ = 0.995, {converted} of {} particles converted",
        run.block_particles
    );
    let resolution = format!("{} across the block", (0.02 / dx).round());
    let cost = (
        run.samples.first().map_or(0, |s| s.particles),
        run.samples.len(),
        run.wall_seconds,
    );
    rows.push(bound(
        CASE,
        &variant,
        &resolution,
        "worst |ΔM| / M",
        (worst(|s| s.mass_error), 0.0),
        cost,
    ));
    rows.push(bound(
        CASE,
        &variant,
        &resolution,
        "worst |ΔE| / E (bound 1e-9)",
        (worst(|s| s.energy_error), 1e-9),
        cost,
    ));
    Ok(())
}

/// `coupling.png`: the released boxes' heave and the gate's tip over time.
fn plot(path: &Path, boxes: Vec<Curve>, tip: &[(f64, f64, f64)]) -> Result<(), String> {
    let heave = plot::Panel {
        title: "Floating box released 1 cm higher (ρ_s/ρ, resolution, PPE source blended \
                5% density-invariant): heave about its mean (t ≥ 3 s)"
            .into(),
        x_label: "t (s)".into(),
        y_label: "centre of mass (mm)".into(),
        log_x: false,
        log_y: false,
        series: boxes
            .into_iter()
            .enumerate()
            .map(|(style, (name, points))| plot::Series {
                name,
                points,
                style,
            })
            .collect(),
    };
    let t_end = tip.last().map_or(0.0, |p| p.0);
    let mut series = vec![
        plot::Series {
            name: "horizontal".into(),
            points: tip.iter().map(|p| (p.0, p.1)).collect(),
            style: 0,
        },
        plot::Series {
            name: "vertical".into(),
            points: tip.iter().map(|p| (p.0, p.2)).collect(),
            style: 1,
        },
    ];
    for (k, (name, px, py)) in GATE_PEAKS.iter().enumerate() {
        for (what, level) in [("horizontal", px), ("vertical", py)] {
            series.push(plot::Series {
                name: format!("{name}, {what} peak"),
                points: vec![(0.0, 1e3 * level), (t_end, 1e3 * level)],
                style: 2 + k,
            });
        }
    }
    let gate = plot::Panel {
        title: "Elastic gate, E = 7.8 MPa, 3 across: tip displacement".into(),
        x_label: "t (s)".into(),
        y_label: "displacement (mm)".into(),
        log_x: false,
        log_y: false,
        series,
    };
    plot::line_plot(path, 2, &[heave, gate])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = common::out_dir(0, "docs/validation")?;
    let plates: Vec<usize> = common::arg(1, "PLATE", "3,4".to_string())?
        .split(',')
        .map(|s| {
            s.trim()
                .parse::<usize>()
                .map_err(|e| format!("PLATE = '{s}': {e}"))
        })
        .collect::<Result<_, _>>()?;
    let mut rows = Vec::new();
    let start = std::time::Instant::now();
    let progress = |what: &str, rows: &[Row]| {
        println!(
            "{what}: {} rows so far, {:.0} s",
            rows.len(),
            start.elapsed().as_secs_f64()
        );
    };
    let boxes = floating_boxes(&mut rows)?;
    progress("floating boxes", &rows);
    for &n in &plates {
        plate(
            &mut rows,
            n,
            "linear gradient, clamped particles, ζ₁ = 1%",
            ElasticParams::default(),
        )?;
        progress(&format!("hydrostatic plate, {n} across"), &rows);
    }
    plate(
        &mut rows,
        4,
        "quadratic gradient, face clamp, ζ₁ = 1%",
        ElasticParams {
            gradient: GradientOrder::Quadratic,
            clamp: ClampModel::Face,
            ..ElasticParams::default()
        },
    )?;
    progress(
        "hydrostatic plate, quadratic gradient and face clamp",
        &rows,
    );
    let tip = gate(&mut rows)?;
    progress("elastic gate", &rows);
    sloshing(&mut rows)?;
    progress("sloshing tank", &rows);
    melting(&mut rows)?;
    progress("melting block", &rows);

    let mut md = String::from(
        "# Coupling (floe-coupling): validation\n\n\
         Generated by `cargo run --release --example coupling_validation` (do not edit).\n\
         Value, reference and error of each run with its size and wall time, on this machine\n\
         with all threads (compare within the table only). For a bound or a conservation law\n\
         the error column is the value itself. Cases: `floe_coupling::cases`; what each\n\
         figure means and what was tried: [README.md](README.md#coupling-issue-6).\n\n\
         | case | variant | resolution | measure | value | reference | error | particles | steps | wall time (s) | µs per particle-step |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    // A `|` inside a cell would end it.
    let cell = |s: &str| s.replace('|', "\\|");
    for r in &rows {
        // The dry plate's relaxation has no fluid steps.
        let per = if r.steps == 0 {
            "—".to_string()
        } else {
            format!(
                "{:.1}",
                r.wall_s * 1e6 / (r.particles as f64 * r.steps as f64)
            )
        };
        writeln!(
            md,
            "| {} | {} | {} | {} | {:.4e} | {:.4e} | {:+.3e} | {} | {} | {:.1} | {} |",
            cell(r.case),
            cell(&r.variant),
            r.resolution,
            cell(&r.measure),
            r.value,
            r.reference,
            r.error,
            r.particles,
            r.steps,
            r.wall_s,
            per
        )?;
    }
    writeln!(
        md,
        "\nThreads: {}. Plot: [coupling.png](coupling.png).",
        rayon::current_num_threads()
    )?;
    std::fs::write(out.join("coupling.md"), md)?;
    common::write_csv(
        &out.join("coupling.csv"),
        "case,variant,resolution,measure,value,reference,error,particles,steps,wall_s",
        rows.iter().map(|r| {
            format!(
                "\"{}\",\"{}\",\"{}\",\"{}\",{:.6e},{:.6e},{:.6e},{},{},{:.3}",
                r.case,
                r.variant,
                r.resolution,
                r.measure,
                r.value,
                r.reference,
                r.error,
                r.particles,
                r.steps,
                r.wall_s
            )
        }),
    )?;
    plot(&out.join("coupling.png"), boxes, &tip)?;
    println!("wrote {}", out.display());
    Ok(())
}
