//! The validation study of the solids (floe-elastic): oscillating plate period against the
//! plate formula vs resolution vs wall time, the hourglass and damping coefficients, energy,
//! disorder, the large-amplitude tip trajectory against SPHinXsys, static sag, and the
//! sub-steps per fluid step of the paper's ice. Writes `docs/validation/elastic.md` and
//! `docs/validation/elastic.csv` (regenerate, do not edit).
//!
//! ```text
//! cargo run --release --example elastic_validation -- [OUT_DIR=docs/validation]
//! ```

mod common;

use floe::elastic::cases::{
    PLATE_LENGTH, PLATE_THICKNESS, PlateRun, cantilever_sag, ice_floe, oscillating_plate,
    plate_material,
};
use floe::elastic::{
    ClampModel, ElasticParams, GradientOrder, Material, NeoHookean, SaintVenantKirchhoff, Structure,
};
use std::fmt::Write;

/// One line of the CSV.
struct Row {
    case: &'static str,
    resolution: String,
    setting: String,
    measure: &'static str,
    value: f64,
    reference: f64,
    particles: usize,
    substeps: u64,
    wall_seconds: f64,
}

fn svk() -> SaintVenantKirchhoff {
    SaintVenantKirchhoff::new(plate_material()).expect("valid material")
}

fn undamped() -> ElasticParams<2> {
    ElasticParams {
        kelvin_voigt: 0.0,
        ..ElasticParams::default()
    }
}

fn period_row(case: &'static str, setting: String, r: &PlateRun) -> Row {
    Row {
        case,
        resolution: format!("{} across", r.n_across),
        setting,
        measure: "period error",
        value: r.period / r.theory_period - 1.0,
        reference: r.theory_period,
        particles: r.cost.particles,
        substeps: r.cost.substeps,
        wall_seconds: r.cost.wall_seconds,
    }
}

/// A tip series: (t, x, y).
type TipSeries = Vec<(f64, f64, f64)>;

/// Reads the SPHinXsys tip series.
fn sphinxsys() -> Result<TipSeries, Box<dyn std::error::Error>> {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/reference/oscillating_plate_sphinxsys_tip_vf005.csv"
    );
    let text = std::fs::read_to_string(path)?;
    let mut out = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.trim().parse())
            .collect::<Result<_, _>>()?;
        out.push((v[0], v[1], v[2]));
    }
    Ok(out)
}

/// Tip deflection of a run at time `t`, linearly interpolated.
fn tip_at(r: &PlateRun, t: f64) -> f64 {
    let s = &r.samples;
    let y0 = s[0].tip[1];
    let k = s.partition_point(|p| p.t < t).clamp(1, s.len() - 1);
    let (a, b) = (&s[k - 1], &s[k]);
    let w = (t - a.t) / (b.t - a.t);
    a.tip[1] + w * (b.tip[1] - a.tip[1]) - y0
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = common::out_dir(0, "docs/validation")?;
    let mut rows = Vec::new();
    let mut md = String::new();
    let threads = rayon::current_num_threads();
    let load = || std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    let load_start = load();

    // 1. Period vs resolution, no damping, default hourglass control.
    println!("period vs resolution ...");
    let mut period_runs = Vec::new();
    for n in [4, 6, 8, 10, 12] {
        let r = oscillating_plate(n, 0.01, svk(), undamped(), 3.0, 100)?;
        println!(
            "  n = {n}: {:+.2}%",
            100.0 * (r.period / r.theory_period - 1.0)
        );
        rows.push(period_row("plate V_f=0.01", "alpha=5 beta=0".into(), &r));
        period_runs.push(r);
    }
    // 2. Hourglass coefficient.
    println!("hourglass sweep ...");
    let mut alpha_runs = Vec::new();
    for n in [6, 10] {
        for alpha in [0.0, 2.5, 10.0] {
            let params = ElasticParams {
                hourglass: alpha,
                ..undamped()
            };
            let r = oscillating_plate(n, 0.01, svk(), params, 3.0, 100)?;
            rows.push(period_row(
                "plate V_f=0.01",
                format!("alpha={alpha} beta=0"),
                &r,
            ));
            alpha_runs.push((alpha, r));
        }
    }
    // 2b. The quadratic gradient without hourglass control, against the linear one.
    println!("gradient order ...");
    let mut gradient_runs = Vec::new();
    for n in [4, 6, 8, 10, 12] {
        let variants = [
            ("linear", GradientOrder::Linear, ClampModel::Particles, 0.0),
            (
                "quadratic",
                GradientOrder::Quadratic,
                ClampModel::Particles,
                0.0,
            ),
            (
                "quadratic, face clamp",
                GradientOrder::Quadratic,
                ClampModel::Face,
                5.0,
            ),
        ];
        for (name, gradient, clamp, hourglass) in variants {
            let params = ElasticParams {
                hourglass,
                gradient,
                clamp,
                ..undamped()
            };
            let r = oscillating_plate(n, 0.01, svk(), params, 3.0, 100)?;
            rows.push(period_row(
                "plate V_f=0.01",
                format!("{name} gradient alpha={hourglass} beta=0"),
                &r,
            ));
            gradient_runs.push((name, hourglass, r));
        }
    }
    // 3. Kelvin–Voigt coefficient: energy left after 5 periods, and the period.
    println!("damping sweep ...");
    let mut beta_runs = Vec::new();
    for beta in [0.0, 0.25, 0.5, 1.0] {
        let params = ElasticParams {
            kelvin_voigt: beta,
            ..ElasticParams::default()
        };
        let r = oscillating_plate(6, 0.01, svk(), params, 5.0, 100)?;
        rows.push(Row {
            case: "plate V_f=0.01, 5 periods",
            resolution: "6 across".into(),
            setting: format!("alpha=5 beta={beta}"),
            measure: "energy ratio",
            value: r.energy_ratio,
            reference: 1.0,
            particles: r.cost.particles,
            substeps: r.cost.substeps,
            wall_seconds: r.cost.wall_seconds,
        });
        beta_runs.push((beta, r));
    }
    // 4. Disorder over 20 periods with the defaults.
    println!("20 periods, default damping ...");
    let long = oscillating_plate(6, 0.01, svk(), ElasticParams::default(), 20.0, 25)?;
    rows.push(Row {
        case: "plate V_f=0.01, 20 periods",
        resolution: "6 across".into(),
        setting: "defaults".into(),
        measure: "min distance / dx",
        value: long.min_distance,
        reference: 0.5,
        particles: long.cost.particles,
        substeps: long.cost.substeps,
        wall_seconds: long.cost.wall_seconds,
    });
    // 5. Large amplitude against SPHinXsys, and 10 Neo-Hookean periods.
    println!("V_f = 0.05 ...");
    let reference = sphinxsys()?;
    let t_end = reference.last().map_or(0.3, |p| p.0);
    let ref_max = reference.iter().map(|p| p.2.abs()).fold(0.0, f64::max);
    let mut traj = Vec::new();
    for (name, r) in [
        (
            "Saint-Venant-Kirchhoff",
            oscillating_plate(
                10,
                0.05,
                svk(),
                ElasticParams::default(),
                t_end / 0.25403 + 0.05,
                200,
            )?,
        ),
        (
            "Neo-Hookean",
            oscillating_plate(
                10,
                0.05,
                NeoHookean::new(plate_material())?,
                ElasticParams::default(),
                t_end / 0.25403 + 0.05,
                200,
            )?,
        ),
    ] {
        let rms_over = |t_max: f64| {
            let pts: Vec<_> = reference.iter().filter(|p| p.0 <= t_max).collect();
            (pts.iter()
                .map(|p| (tip_at(&r, p.0) - p.2).powi(2))
                .sum::<f64>()
                / pts.len() as f64)
                .sqrt()
        };
        let rms = rms_over(t_end);
        let rms1 = rms_over(0.2746);
        rows.push(Row {
            case: "plate V_f=0.05 vs SPHinXsys",
            resolution: "10 across".into(),
            setting: name.into(),
            measure: "tip y RMS difference / max",
            value: rms / ref_max,
            reference: ref_max,
            particles: r.cost.particles,
            substeps: r.cost.substeps,
            wall_seconds: r.cost.wall_seconds,
        });
        rows.push(Row {
            case: "plate V_f=0.05 vs SPHinXsys, first period",
            resolution: "10 across".into(),
            setting: name.into(),
            measure: "tip y RMS difference / max",
            value: rms1 / ref_max,
            reference: ref_max,
            particles: r.cost.particles,
            substeps: r.cost.substeps,
            wall_seconds: r.cost.wall_seconds,
        });
        traj.push((name, r, rms1, rms));
    }
    println!("10 periods Neo-Hookean ...");
    let large = oscillating_plate(
        6,
        0.05,
        NeoHookean::new(plate_material())?,
        ElasticParams::default(),
        10.0,
        25,
    )?;
    rows.push(Row {
        case: "plate V_f=0.05, 10 periods",
        resolution: "6 across".into(),
        setting: "Neo-Hookean, defaults".into(),
        measure: "max tip deflection / L",
        value: large.max_deflection / PLATE_LENGTH,
        reference: 0.3,
        particles: large.cost.particles,
        substeps: large.cost.substeps,
        wall_seconds: large.cost.wall_seconds,
    });
    // 6. Static sag.
    println!("sag ...");
    let stiff = Material::new(2e7, 0.3975, 1000.0)?;
    let mut sags = Vec::new();
    for n in [4, 6, 8] {
        let r = cantilever_sag(
            n,
            PLATE_LENGTH,
            PLATE_THICKNESS,
            SaintVenantKirchhoff::new(stiff)?,
            ElasticParams::with_gravity(),
            6.0,
        )?;
        rows.push(Row {
            case: "cantilever sag (E = 20 MPa)",
            resolution: format!("{n} across"),
            setting: "defaults + gamma = omega1".into(),
            measure: "sag error",
            value: r.deflection / r.theory - 1.0,
            reference: r.theory,
            particles: r.cost.particles,
            substeps: r.cost.substeps,
            wall_seconds: r.cost.wall_seconds,
        });
        sags.push(r);
    }
    // 7. Sub-steps per fluid step for the paper's ice.
    let mut substep_table = String::new();
    for dx in [0.01, 0.02, 0.04] {
        let body = ice_floe(10, dx, ElasticParams::default())?;
        let h = 1.3 * dx;
        let dt_solid = body.stable_dt();
        // floe-isph's limits with its defaults: CFL 0.2 h / U (U = 1 m/s), force 0.25 √(h/g).
        let dt_cfl = 0.2 * h / 1.0;
        let dt_force = 0.25 * (h / 9.81).sqrt();
        let dt_fluid = dt_cfl.min(dt_force);
        writeln!(
            substep_table,
            "| {:.0} cm | {:.3e} | {:.0} | {:.3e} | {:.3e} | {} | {} |",
            dx * 100.0,
            dt_solid,
            body.sound_speed(),
            dt_cfl,
            dt_force,
            (dt_fluid / dt_solid).ceil(),
            (dt_force / dt_solid).ceil()
        )?;
    }

    let load_end = load();
    // CSV.
    common::write_csv(
        &out.join("elastic.csv"),
        "case,resolution,setting,measure,value,reference,particles,substeps,wall_s",
        rows.iter().map(|r| {
            format!(
                "\"{}\",\"{}\",\"{}\",\"{}\",{:.6e},{:.6e},{},{},{:.3}",
                r.case,
                r.resolution,
                r.setting,
                r.measure,
                r.value,
                r.reference,
                r.particles,
                r.substeps,
                r.wall_seconds
            )
        }),
    )?;

    // Markdown.
    writeln!(md, "# Elastic solids (floe-elastic): validation\n")?;
    writeln!(
        md,
        "Generated by `cargo run --release --example elastic_validation` (do not edit). \
         Wall times on this machine with {threads} threads (compare within the table only). \
         Plate: Gray, Monaghan & Swift (2001), L = 0.2 m, H = 0.02 m, E = 2 MPa, ν = 0.3975, \
         ρ = 1000 kg/m³, clamped over 0.06 m, M4 kernel with h = 1.3 Δx; plate-formula period \
         {:.5} s (`tests/reference/oscillating_plate_gray2001_theory.csv`).\n",
        period_runs[0].theory_period
    )?;
    writeln!(
        md,
        "Machine load (`/proc/loadavg`) at the start: `{}`, at the end: `{}` — the machine is \
         shared, so wall times carry that noise.\n",
        load_start.trim(),
        load_end.trim()
    )?;
    writeln!(
        md,
        "## Period vs resolution (V_f = 0.01, no damping, α = 5, 3 periods)\n"
    )?;
    writeln!(
        md,
        "| across | Δx (mm) | period (s) | error | max tip deflection (m) | energy drift | particles | sub-steps | wall (s) | ns per particle-sub-step |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|---|")?;
    for r in &period_runs {
        writeln!(
            md,
            "| {} | {:.3} | {:.5} | {:+.2}% | {:.5} | {:.1e} | {} | {} | {:.2} | {:.0} |",
            r.n_across,
            r.dx * 1e3,
            r.period,
            100.0 * (r.period / r.theory_period - 1.0),
            r.max_deflection,
            r.energy_drift,
            r.cost.particles,
            r.cost.substeps,
            r.cost.wall_seconds,
            1e9 * r.cost.wall_seconds / (r.cost.substeps as f64 * r.cost.particles as f64)
        )?;
    }
    writeln!(
        md,
        "\nThe wall time includes sampling (tip, energies, an all-pairs minimum-distance search 100 times per period).\n"
    )?;
    writeln!(
        md,
        "## Hourglass coefficient α (V_f = 0.01, no damping, 3 periods)\n"
    )?;
    writeln!(
        md,
        "| across | α | period error | energy drift | min distance / Δx |"
    )?;
    writeln!(md, "|---|---|---|---|---|")?;
    for (alpha, r) in &alpha_runs {
        writeln!(
            md,
            "| {} | {alpha} | {:+.2}% | {:.1e} | {:.3} |",
            r.n_across,
            100.0 * (r.period / r.theory_period - 1.0),
            r.energy_drift,
            r.min_distance
        )?;
    }
    for r in period_runs
        .iter()
        .filter(|r| r.n_across == 6 || r.n_across == 10)
    {
        writeln!(
            md,
            "| {} | 5 (default) | {:+.2}% | {:.1e} | {:.3} |",
            r.n_across,
            100.0 * (r.period / r.theory_period - 1.0),
            r.energy_drift,
            r.min_distance
        )?;
    }
    writeln!(
        md,
        "\n## Gradient order and clamp (V_f = 0.01, no damping, 3 periods)\n\n\
         The linear gradient `g_ab = V⁰_b L_a ∇⁰_a W_ab` is exact for linear fields only; at the \
         plate's surfaces, where the support is one-sided, it misreads the strain of bending. \
         `GradientOrder::Quadratic` (the linear part of a quadratic MLS fit) is exact for \
         quadratic fields, surfaces included; its weights are larger at surfaces, and with \
         them the body's highest frequency: its critical sub-step is shorter (the sub-step \
         column). Without hourglass control (α = 0) the \
         two gradients compare as they are; the clamp face (`ClampModel::Face`: the particles \
         in front of the clamp fit over fixed samples on its face instead of the clamped \
         particles) needs the quadratic gradient's hourglass control, which penalises the \
         residual of the quadratic prediction and so costs no bending energy.\n"
    )?;
    writeln!(
        md,
        "| across | gradient | α | period error | energy drift | min distance / Δx | sub-steps | wall (s) |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|")?;
    for (name, alpha, r) in &gradient_runs {
        writeln!(
            md,
            "| {} | {name} | {alpha} | {:+.2}% | {:.1e} | {:.3} | {} | {:.2} |",
            r.n_across,
            100.0 * (r.period / r.theory_period - 1.0),
            r.energy_drift,
            r.min_distance,
            r.cost.substeps,
            r.cost.wall_seconds
        )?;
    }
    writeln!(
        md,
        "\n## Kelvin–Voigt coefficient β (6 across, V_f = 0.01, α = 5, 5 periods)\n"
    )?;
    writeln!(
        md,
        "| β | energy after 5 periods / initial | period error | min distance / Δx | wall (s) |"
    )?;
    writeln!(md, "|---|---|---|---|---|")?;
    for (beta, r) in &beta_runs {
        writeln!(
            md,
            "| {beta} | {:.4} | {:+.2}% | {:.3} | {:.2} |",
            r.energy_ratio,
            100.0 * (r.period / r.theory_period - 1.0),
            r.min_distance,
            r.cost.wall_seconds
        )?;
    }
    writeln!(
        md,
        "\n## Long run with the defaults (6 across, V_f = 0.01, 20 periods)\n\n\
         Minimum particle distance {:.3} Δx (acceptance ≥ 0.5), energy after 20 periods {:.4} of \
         the initial, period {:.5} s ({:+.2}%), {} sub-steps in {:.1} s.\n",
        long.min_distance,
        long.energy_ratio,
        long.period,
        100.0 * (long.period / long.theory_period - 1.0),
        long.cost.substeps,
        long.cost.wall_seconds
    )?;
    writeln!(md, "## Large amplitude (V_f = 0.05)\n")?;
    writeln!(
        md,
        "Against the SPHinXsys TLSPH regression series (10 across; its period 0.2746 s, peak \
         {ref_max:.4} m), tip deflection over t ≤ {t_end:.2} s:\n"
    )?;
    writeln!(
        md,
        "| model | period (s) | peak deflection (m) | RMS difference, first period (m) | / peak | \
         RMS difference, t ≤ {t_end:.2} s (m) | / peak |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    for (name, r, rms1, rms) in &traj {
        writeln!(
            md,
            "| {name} | {:.4} | {:.4} | {:.4} | {:.3} | {:.4} | {:.3} |",
            r.period,
            r.max_deflection,
            rms1,
            rms1 / ref_max,
            rms,
            rms / ref_max
        )?;
    }
    writeln!(
        md,
        "\nThe two codes differ mostly in period (ours is {:.1}% shorter), so the difference grows \
         with time as the phase drifts; the SPHinXsys period is near the plane-stress beam \
         formula (0.2768 s), ours near the plate formula (0.2540 s).",
        100.0 * (1.0 - traj[0].1.period / 0.2746)
    )?;
    writeln!(
        md,
        "\nNeo-Hookean, 6 across, 10 periods with the defaults: peak tip deflection {:.4} m = \
         {:.2} L, min det F {:.3}, min distance {:.3} Δx, period {:.4} s, {:.1} s wall.\n",
        large.max_deflection,
        large.max_deflection / PLATE_LENGTH,
        large.min_det_f,
        large.min_distance,
        large.period,
        large.cost.wall_seconds
    )?;
    writeln!(
        md,
        "## Static sag (E = 20 MPa, settled by background damping γ = ω₁ over 6 periods)\n"
    )?;
    writeln!(
        md,
        "Euler–Bernoulli `q L⁴/(8 E' I)`, `E' = E/(1 − ν²)` (plane strain) = {:.4e} m.\n",
        sags[0].theory
    )?;
    writeln!(
        md,
        "| across | sag (m) | error | residual speed (m/s) | particles | sub-steps | wall (s) |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    for r in &sags {
        writeln!(
            md,
            "| {} | {:.4e} | {:+.2}% | {:.1e} | {} | {} | {:.2} |",
            r.n_across,
            r.deflection,
            100.0 * (r.deflection / r.theory - 1.0),
            r.residual_speed,
            r.cost.particles,
            r.cost.substeps,
            r.cost.wall_seconds
        )?;
    }
    writeln!(
        md,
        "\n## Sub-steps per fluid step, the paper's ice (E = 1e8 Pa, ν = 0.3, ρ = 917 kg/m³)\n"
    )?;
    writeln!(
        md,
        "Solid: 0.9 of the body's critical step (`ElasticBody::critical_step`, the damped kick–drift–kick bound at the largest eigenvalue of `M⁻¹K`; it was `0.3 h / c_s` until session 31), h = 1.3 Δx. Fluid: floe-isph's limits with its defaults, CFL `0.2 h / U` at U = 1 m/s and body force `0.25 √(h/g)`.\n"
    )?;
    writeln!(
        md,
        "| Δx | solid step (s) | c_s (m/s) | fluid CFL step (s) | fluid force step (s) | \
         sub-steps per fluid step, U = 1 m/s | sub-steps per fluid step, water at rest \
         (force limit) |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|")?;
    md.push_str(&substep_table);
    std::fs::write(out.join("elastic.md"), md)?;
    println!("wrote {}", out.display());
    Ok(())
}
