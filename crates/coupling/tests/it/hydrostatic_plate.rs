//! The hydrostatic plate (O'Connor & Rogers 2021; issue 6): a 2 m water column on an elastic
//! aluminium plate (`E = 67.5 GPa`, `ρ_s = 2700 kg/m³`, 1 m × 0.05 m) clamped at both ends.
//! The mid-span deflection averaged over t ∈ [0.25, 0.5] s is compared with plate theory,
//! `−q L⁴/(384 D)` = −7.06·10⁻⁵ m, and with the same plate relaxed dry under the same load.

use floe_coupling::cases::{
    HydrostaticPlate, dry_plate_deflection, fixed_floor_load, hydrostatic_plate,
};
use floe_coupling::{CouplingIterations, InterfacePressure, InterfaceUpdate, InterfaceVelocity};
use floe_elastic::ElasticParams;

/// CI resolution: 3 particles through the plate (Δx = 16.7 mm; 7200 fluid particles),
/// ≈ 8900 solid sub-steps per fluid step. The explicit coupling is **not** stable for this
/// plate without relaxation, heavy as it is (ρ_s/ρ_f = 2.7): the 2 m column's added mass on
/// the plate's modes is several times the plate's own 135 kg/m². Measured: `ω = 1` blows up
/// at t = 0.405 s (a fluid particle at 124 m/s); `ω = 0.5` runs but the interface force
/// swings between −4.3 and +1.2 column weights and the mean deflection misses by +17%.
/// With `ω = 0.2` it runs, but the plate keeps ringing: each fluid step (10 ms) spans
/// 2.7 periods of the plate's first mode (`T₁` = 3.7 ms), over which the plate integrates
/// its dry dynamics under a constant force, and whether that ringing decays, persists or
/// grows depends on the step's phase against `T₁` (docs/ARCHITECTURE.md, "Coupling a stiff
/// plate"). A background damping of 1% of critical on the first mode (`γ = 0.02 ω₁`,
/// 34 /s; it leaves the static deflection alone) settles it: this test's configuration.
/// The mean is the time mean over the solid's sub-steps (the end-of-step samples alias any
/// ringing).
///
/// Two checks:
/// - against plate theory, the 5%: measured +3.27%. Plate theory leaves out the
///   shear deflection, which Timoshenko's beam puts at `4 E'/(κ G) (t/L)²` ≈ +3.4% of it
///   here (`κ = 5/6`, plane strain) and plane-strain elasticity with fixed end faces at
///   +2.90% (`tests/reference/hydrostatic_plate_plane_strain_fem.csv`); the solid's own
///   error is the dry plate's +3.20%;
/// - against the same plate without water under the column's hydrostatic load,
///   [`dry_plate_deflection`]: the coupling's own error, the solid's discretisation error
///   taken out. Measured +0.06% with the renormalised interface pressure (+0.23% damped at
///   4 across); with the symmetric sum −0.22% (−1.83% without the damping; −0.51% damped at
///   4 across), whose dependence on the water–plate gap the ringing plate's lift of the
///   water turned into a lost load.
///   The tolerance, 1%, allows the load's place (the dry load acts on the top particles,
///   the water's pressure on the particles within the kernel's reach of the interface) and
///   what is left of the ringing in the window; a coupling that gets the load wrong by more
///   fails it, and so does the undamped run.
#[test]
fn hydrostatic_plate_mid_span_deflection_matches_plate_theory_and_the_dry_plate() {
    let case = HydrostaticPlate {
        n_thick: 3,
        t_end: 0.5,
        relaxation: 0.2,
        coupling: CouplingIterations::default(),
        max_dt: f64::INFINITY,
        solid: ElasticParams {
            background_damping: 0.02 * HydrostaticPlate::first_mode(),
            ..ElasticParams::default()
        },
    };
    let run = hydrostatic_plate(&case).unwrap();
    let mean = run.mean_deflection(0.25, 0.5);
    let theory = HydrostaticPlate::theory();
    let dry = dry_plate_deflection(&case).unwrap();
    let (error, coupling) = (mean / theory - 1.0, mean / dry - 1.0);
    println!(
        "{} fluid, {} plate particles, Δx = {:.4} m, {} steps, {:.1} s: mean mid-span \
         deflection over [0.25, 0.5] s {mean:.4e} m vs theory {theory:.4e} m ({:+.2}%), vs \
         the dry plate {dry:.4e} m ({:+.2}%; dry vs theory {:+.2}%)",
        run.particles.0,
        run.particles.1,
        run.dx,
        run.samples.len(),
        run.wall_seconds,
        100.0 * error,
        100.0 * coupling,
        100.0 * (dry / theory - 1.0)
    );
    assert!((theory - (-7.06e-5)).abs() < 0.005e-5, "theory {theory}");
    assert!(error.abs() <= 0.05, "error against plate theory {error}");
    assert!(
        coupling.abs() <= 0.01,
        "error against the dry plate {coupling}"
    );
}

/// The same plate strongly coupled: no force relaxation (`ω = 1`), no damping, each step
/// iterated (quasi-Newton, at most 30 iterations, tolerance 1e-3) on the plate's mean
/// velocity over the step ([`InterfaceVelocity::StepMean`]). Matched on the end-of-step
/// velocity the iteration finds no fixed point here (the interface force swings by tens of
/// column weights by 0.12 s with Aitken's update, docs/ARCHITECTURE.md): the plate's first
/// mode (3.7 ms) is far faster than the fluid's 10 ms step, and its end-of-step velocity
/// swings with it. Three checks after 0.25 s:
/// - every step's interface force within 5% of the column's weight (measured 0.994–1.017):
///   the load is carried at each step, not only on average;
/// - the mean deflection against plate theory within the 5% (measured +3.76%);
/// - against the dry plate within 1% as above (measured +0.54%: the mean interface force is
///   1.006 weights, the load the water's lattice puts on a fixed floor,
///   [`a_fixed_floor_carries_the_water_column_whatever_the_gap`]'s +0.71%).
#[test]
fn strongly_coupled_plate_carries_the_column_at_every_step() {
    let case = HydrostaticPlate {
        n_thick: 3,
        t_end: 0.5,
        relaxation: 1.0,
        coupling: CouplingIterations {
            update: InterfaceUpdate::QuasiNewton,
            velocity: InterfaceVelocity::StepMean,
            ..CouplingIterations::up_to(30)
        },
        max_dt: f64::INFINITY,
        solid: ElasticParams::default(),
    };
    let run = hydrostatic_plate(&case).unwrap();
    let late: Vec<f64> = run
        .samples
        .iter()
        .filter(|s| s.t >= 0.25)
        .map(|s| -s.force_over_weight)
        .collect();
    let (low, high) = late
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &f| {
            (l.min(f), h.max(f))
        });
    let mean = run.mean_deflection(0.25, 0.5);
    let (theory, dry) = (
        HydrostaticPlate::theory(),
        dry_plate_deflection(&case).unwrap(),
    );
    println!(
        "strongly coupled: {} steps, {:.1} s; interface force {low:.4} … {high:.4} weights \
         after 0.25 s; mean deflection {mean:.4e} m, {:+.2}% of theory, {:+.2}% of the dry \
         plate",
        run.samples.len(),
        run.wall_seconds,
        100.0 * (mean / theory - 1.0),
        100.0 * (mean / dry - 1.0)
    );
    assert!(!late.is_empty());
    assert!(low >= 0.95 && high <= 1.05, "force {low} … {high} weights");
    assert!((mean / theory - 1.0).abs() <= 0.05, "against theory {mean}");
    assert!(
        (mean / dry - 1.0).abs() <= 0.01,
        "against the dry plate {mean}"
    );
}

/// The plate's water column at rest on a fixed floor (the plate's lattice at 4 across as a
/// fixed rigid body; `fixed_floor_load`), on the water's lattice and lowered by 5% of a
/// spacing — in the coupled plate runs the water's first row drifts 2–4% of a spacing off
/// the plate (docs/ARCHITECTURE.md, "The water–plate gap"); the water stays at rest either
/// way. The floor's load over the column's weight, after 0.1 s:
/// - renormalised (the default): the gap moves it by at most 0.5%, a tenth of what it does
///   to eq. 13's symmetric sum (measured 1.00714 → 1.00602, −0.11%);
/// - on the lattice, within 1% of the weight (measured +0.71%: the symmetric form's lattice
///   error next to the clamps, +0.10% between them, where the scale is 1);
/// - the symmetric sum, as a check that the case sees the gap: at least 3% less load
///   (measured 1.00714 → 0.94252, −6.4%).
#[test]
fn a_fixed_floor_carries_the_water_column_whatever_the_gap() {
    let load = |drop: f64, form: InterfacePressure| fixed_floor_load(4, drop, 0.1, form).unwrap();
    let (on, off) = (
        load(0.0, InterfacePressure::Renormalised),
        load(0.05, InterfacePressure::Renormalised),
    );
    let (sym_on, sym_off) = (
        load(0.0, InterfacePressure::Symmetric),
        load(0.05, InterfacePressure::Symmetric),
    );
    println!(
        "fixed floor, 4 across: load / weight on the lattice {:.5}, lowered 5% of a spacing \
         {:.5} (symmetric sum {:.5}, {:.5}); {} fluid particles",
        on.whole, off.whole, sym_on.whole, sym_off.whole, on.fluid_particles
    );
    assert!(
        (off.whole / on.whole - 1.0).abs() <= 0.005,
        "{} → {}",
        on.whole,
        off.whole
    );
    assert!((on.whole - 1.0).abs() <= 0.01, "load {}", on.whole);
    assert!(
        sym_off.whole / sym_on.whole - 1.0 <= -0.03,
        "{} → {}",
        sym_on.whole,
        sym_off.whole
    );
}
