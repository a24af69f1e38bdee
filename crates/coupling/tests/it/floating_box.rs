//! Floating rigid box at rest (issue 6): draft after settling against Archimedes, Newton's
//! third law of the interface forces at every step, and the heave period against linear
//! potential flow in the same tank.

use floe_coupling::CouplingIterations;
use floe_coupling::cases::{FloatingBox, FloatingBoxRun, floating_box, heave_period, tank_heave};
use floe_isph::PpeSource;

/// A 0.2 m × 0.1 m box in a 0.6 m wide tank of 0.2 m of water, 20 particles over the
/// depth, free to heave, sway and roll, for `t_end` with the PPE `source` and the step
/// capped at `max_dt`. The box is placed on the fluid's lattice with its bottom at
/// `depth − initial_draft`; the fluid's `P = 0` level is the free-surface
/// particle centres, half a spacing below, so the box starts half a spacing (10% of the
/// draft at ratio 0.5) shallower than it floats and has to sink to its equilibrium.
fn case(ratio: f64, initial_draft: f64, t_end: f64, source: PpeSource, max_dt: f64) -> FloatingBox {
    FloatingBox {
        tank_width: 0.6,
        depth: 0.2,
        size: (0.2, 0.1),
        density_ratio: ratio,
        initial_draft,
        n_depth: 20,
        t_end,
        free: true,
        relaxation: 1.0,
        coupling: CouplingIterations::default(),
        sway: None,
        lid: None,
        cavitation_pressure: f64::NEG_INFINITY,
        source,
        max_dt,
    }
}

fn run(ratio: f64, initial_draft: f64) -> FloatingBoxRun {
    floating_box(&case(
        ratio,
        initial_draft,
        3.0,
        PpeSource::DivergenceFree,
        f64::INFINITY,
    ))
    .unwrap()
}

/// Mean of `f` over the samples with `t ∈ [a, b]`.
fn mean(
    r: &FloatingBoxRun,
    a: f64,
    b: f64,
    f: impl Fn(&floe_coupling::cases::BoxSample) -> f64,
) -> f64 {
    let v: Vec<f64> = r
        .samples
        .iter()
        .filter(|s| s.t >= a && s.t <= b)
        .map(f)
        .collect();
    v.iter().sum::<f64>() / v.len() as f64
}

fn check(ratio: f64, initial_draft: f64) {
    let r = run(ratio, initial_draft);
    let draft = mean(&r, 2.0, 3.0, |s| s.draft);
    let force = mean(&r, 2.0, 3.0, |s| s.force_over_weight);
    let first = r.samples[0].draft;
    // Largest departure of the draft from its settled mean over `t ∈ [a, b]`.
    let swing = |a: f64, b: f64| {
        r.samples
            .iter()
            .filter(|s| s.t >= a && s.t <= b)
            .map(|s| (s.draft - draft).abs())
            .fold(0.0, f64::max)
    };
    let (early, late) = (swing(0.0, 1.0), swing(2.0, 3.0));
    let newton = r
        .samples
        .iter()
        .map(|s| s.newton_residual)
        .fold(0.0, f64::max);
    let error = draft / r.archimedes - 1.0;
    println!(
        "floating box ratio {ratio}: draft {draft:.5} m over t in [2, 3] s (first step \
         {first:.5} m) vs Archimedes {:.5} m: error {:.2}%; mean F/W {force:.4}; heave \
         swing {:.2} mm over t in [0, 1] s, {:.2} mm over [2, 3] s; Newton residual <= \
         {newton:.1e}; {} steps, particles {:?}, {:.1} s",
        r.archimedes,
        100.0 * error,
        1e3 * early,
        1e3 * late,
        r.samples.len(),
        r.particles,
        r.wall_seconds
    );
    // Pairwise opposite forces: the two totals cancel to round-off at every step
    // (≈ 1e4 pair terms of relative round-off 1e-16 each).
    assert!(newton <= 1e-12, "Newton residual {newton}");
    // Issue 6 acceptance: within 2% of Archimedes after settling.
    assert!(error.abs() <= 0.02, "draft error {error}");
    // Settled: the box floats (vertical force balances its weight on average, 1%) and its
    // heave about the mean decays: after 2 s it swings less than half as far as in the
    // first second (the release half a spacing high). The heave goes on at the natural
    // period in the closed tank, whose only damping is viscous and whose radiated waves
    // come back off the walls (ratio 0.5: ±1.3 mm at T ≈ 0.65 s after 2 s, ±0.8 mm after
    // 5 s; the symmetric interface sum instead creeps back without crossing the
    // equilibrium, held by its dependence on the water–box gap).
    assert!((force - 1.0).abs() <= 0.01, "mean F/W {force}");
    assert!(late <= 0.5 * early, "heave swing {late} after {early}");
}

#[test]
fn box_of_half_the_water_density_floats_at_archimedes_draft() {
    check(0.5, 0.05);
}

#[test]
fn ice_density_box_floats_at_archimedes_draft() {
    check(0.917, 0.09);
}

/// Draft and heave period with the paper scene's PPE source (`Blend(0.05)`, `scenes/`), the
/// step capped at 4.5 ms (half the fluid's own limit here: the blended source's density
/// term is weighted by `1/Δt²`, and the box's equilibrium depends on the step,
/// `FloatingBox::max_dt`): the box released a spacing (1 cm) above its lattice draft, 6 s,
/// its period over the first five crossings of its settled height (mean over `t ∈ [2, 6]`
/// s) against linear potential flow in the same closed tank (`cases::tank_heave`: 0.711 s
/// at ratio 0.5, 0.826 s at 0.917) within the 10%, and its draft over `t ∈ [2, 6]`
/// s within the 2% of Archimedes (a shorter mean is not settled: over one-second
/// windows the draft swings by ±2–4% at ratio 0.5). Measured (ratios 0.5 / 0.917): draft
/// −0.40% / −0.07%, heave +0.83% / −0.99%. With the fluid's own step (9.1 ms; example
/// `floating_box`, issue 6 notes) the heave is as good (+3.8% / −1.2%) but the draft over
/// `t ≥ 4` s is −0.8% / −1.9%, and −2.2% / −2.1% at 80 over the depth. The divergence-free
/// source alone meets the draft (the test above) but not the heave (0.917: −11.6% at 20
/// over the depth, −12.9% at 40; its box stops heaving after a heavily damped first period
/// and then moves at a period of the particle scale, docs/validation/README.md), and with
/// the step capped at 2.25 ms it blows up (ratio 0.5, t = 0.43 s).
fn check_heave(ratio: f64) {
    let dx = 0.01;
    let c = case(
        ratio,
        ((ratio * 0.1 / dx).round() - 1.0) * dx,
        6.0,
        PpeSource::Blend(0.05),
        4.5e-3,
    );
    let r = floating_box(&c).unwrap();
    let settled = mean(&r, 2.0, 6.0, |s| s.centre);
    let period = heave_period(&r.samples, settled).expect("five crossings in 6 s");
    let theory = tank_heave(&c).expect("a heave mode").period;
    let error = period / theory - 1.0;
    let draft = mean(&r, 2.0, 6.0, |s| s.draft) / r.archimedes - 1.0;
    println!(
        "floating box ratio {ratio}, PPE source blended 5% density-invariant: heave period \
         {period:.4} s vs potential flow in the tank {theory:.4} s: error {:.2}%; draft over \
         t in [2, 6] s {:.2}% from Archimedes; {} steps, {:.1} s",
        100.0 * error,
        100.0 * draft,
        r.samples.len(),
        r.wall_seconds
    );
    // Issue 6 acceptance, both points with this one source.
    assert!(error.abs() <= 0.10, "heave period error {error}");
    assert!(draft.abs() <= 0.02, "draft error {draft}");
}

#[test]
fn half_density_box_heaves_at_the_potential_flow_period() {
    check_heave(0.5);
}

#[test]
fn ice_density_box_heaves_at_the_potential_flow_period() {
    check_heave(0.917);
}
