//! Stability on a hard case (issue 6): a closed tank swayed at the resonance of its first
//! sloshing mode, a rigid plate floating in it ([`sloshing_tank`]). The sloshing grows from
//! rest until its waves break against the lid within three periods; the plate rides them
//! and strikes the walls. The test runs it for ten periods, over three times that build-up
//! and four times as long as the explicit coupling lasts (it blows up at 2.4 s with the
//! relaxation 0.5, at 0.4 s without).

use floe_coupling::cases::{floating_box, sloshing_tank};

/// Δx = 1.5 cm (10 particles over the 0.15 m depth), forcing amplitude 2.5 cm at the first
/// mode's frequency (period 1.08 s), 10 periods: the water first reaches the lid 2.2 periods
/// after the start, and breaks against it from the third period on. Over every step:
/// - the run goes on to its end (no step error: the fluid's speed and NaN checks hold, the
///   pressure solve and the coupling iterations converge);
/// - no speed exceeds that of a fall from the lid to the floor, `√(2 g h_lid)`, plus twice
///   the tank's speed amplitude `A ω` (the fastest the walls can throw a particle back):
///   3.1 m/s. A blow-up passes it by orders of magnitude; the flow measured 3.10 m/s
///   (2.60 m/s before shifting stopped moving water towards boundary particles within
///   0.75 Δx: the flow is chaotic, and that changed its course);
/// - Newton's third law holds for the interface forces to round-off.
///
/// And the case is as hard as it claims: the water reaches the lid (its highest particle
/// centre within a spacing of the lid).
///
/// And issue 6's penetration criterion: no fluid particle closer than half a spacing to the
/// centre of a wall or plate particle at any step's end. The fluid step's safeguard sees the
/// plate where it is at the step's start; the plate then advances into the water, and the
/// coupled step moves the particles it overran back out
/// ([`push_out_of_moved_boundaries`](floe_isph::Isph::push_out_of_moved_boundaries)).
/// Without that pass the closest approach measured 0.29 Δx fluid–wall and 0.26 Δx
/// fluid–plate (the same over 10, 30 and 50 periods); with it 0.5000 Δx over these 10
/// periods, the push's own half spacing. The tolerance, 1e-9 Δx, is round-off: the push puts
/// a particle exactly half a spacing in front of its nearest boundary particle, which makes
/// its distance from every boundary particle at least that; a particle it missed (not in
/// the step's lists) fails it. Water squeezed between two bodies less than a spacing apart
/// (the plate within a spacing of a wall), which no position along either normal keeps
/// half a spacing from both, is moved after the pushes to the nearest place that is
/// (`StepReport::squeezed`); before that move the criterion failed beyond these 10 periods
/// — over 50 (example `sloshing_tank -- 0.025 10 50`) 2 of 8 800 steps, down to
/// 0.345 Δx, over 100 periods 19 of 17 339 steps, down to 0.348 Δx fluid–plate and
/// 0.303 Δx fluid–wall, 16 of them with the plate within a spacing of a wall — and with it
/// over 100 periods no step comes closer than 0.5000 Δx (38 particles moved at 33 of 17 203
/// steps, the first at 9.56 s, within this test; docs/validation/README.md). Other
/// trajectories of this chaotic flow (more safeguard passes, or a shifting rule on the
/// nearest boundary particle only) met a squeeze within the 10 periods: 0.41–0.49 Δx.
#[test]
fn a_resonantly_sloshing_tank_with_a_floating_plate_stays_stable_for_ten_periods() {
    let (amplitude, periods) = (0.025, 10.0);
    let case = sloshing_tank(10, amplitude, periods);
    let dx = case.depth / case.n_depth as f64;
    let lid = case.lid.expect("a closed tank");
    let sway = case.sway.expect("a swaying tank");
    let run = floating_box(&case).expect("the run reaches its end");
    let last = run.samples.last().expect("samples");
    assert!(
        (last.t - case.t_end).abs() < 1e-9,
        "stopped at {} s",
        last.t
    );
    let worst = |f: fn(&floe_coupling::cases::BoxSample) -> f64| {
        run.samples.iter().map(f).fold(f64::NEG_INFINITY, f64::max)
    };
    let closest = |f: fn(&floe_coupling::cases::Gaps) -> f64| {
        run.samples.iter().map(|s| f(&s.gaps)).fold(1.0, f64::min)
    };
    let (fluid_wall, fluid_plate, plate_wall) = (
        closest(|g| g.fluid_wall),
        closest(|g| g.fluid_solid),
        closest(|g| g.solid_wall),
    );
    let (crest, speed, plate_speed, newton) = (
        worst(|s| s.crest),
        worst(|s| s.max_speed),
        worst(|s| s.box_speed),
        worst(|s| s.newton_residual),
    );
    let bound = (2.0 * 9.81 * lid).sqrt() + 2.0 * sway.amplitude * sway.omega;
    println!(
        "{periods} periods ({:.1} s, {} steps, {:?} particles, {:.1} s): closest approach \
         fluid–wall {fluid_wall:.6} Δx, fluid–plate {fluid_plate:.6} Δx, plate–wall \
         {plate_wall:.4} Δx; highest water {crest:.3} m (lid {lid:.3} m); largest speed {speed:.3} \
         m/s (bound {bound:.2}), plate {plate_speed:.3} m/s; Newton residual {newton:.1e}",
        case.t_end,
        run.samples.len(),
        run.particles,
        run.wall_seconds
    );
    let tolerance = floe_coupling::CouplingIterations::default().tolerance;
    let unconverged = run
        .samples
        .iter()
        .filter(|s| s.coupling.1 > tolerance)
        .count();
    let iterations =
        run.samples.iter().map(|s| s.coupling.0).sum::<usize>() as f64 / run.samples.len() as f64;
    println!("coupling: {iterations:.2} iterations per step, {unconverged} steps unconverged");
    assert_eq!(
        unconverged, 0,
        "steps whose coupling iterations did not converge"
    );
    assert!(speed <= bound, "largest speed {speed} m/s");
    assert!(plate_speed <= bound, "plate speed {plate_speed} m/s");
    assert!(newton <= 1e-12, "Newton residual {newton}");
    assert!(crest >= lid - dx, "the water only reached {crest} m");
    assert!(
        fluid_wall >= 0.5 - 1e-9 && fluid_plate >= 0.5 - 1e-9,
        "fluid within {fluid_wall} Δx of a wall, {fluid_plate} Δx of the plate"
    );
}
