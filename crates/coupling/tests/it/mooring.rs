//! The weak horizontal mooring ([`Mooring`]) against the analytic motion of a mass on a
//! spring and dashpot.

use floe_coupling::cases::water_tank;
use floe_coupling::{Mooring, Observer, Simulation, SimulationBuilder, StepReport};
use floe_elastic::{Constraint, RigidBody, Structure};
use floe_kernel::{CubicSpline, Vector, lattice};

/// The centre of mass in `x` of each structure, per step.
struct Surge(Vec<(f64, Vec<f64>)>);

impl Observer<CubicSpline<2>, 2> for Surge {
    fn observe(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        _: &StepReport<2>,
    ) -> Result<(), String> {
        let x = (0..sim.n_structures())
            .map(|i| {
                let b = sim.structure(i).expect("a structure");
                let m: f64 = b.masses().iter().sum();
                b.positions()
                    .iter()
                    .zip(b.masses())
                    .map(|(p, mi)| p[0] * mi)
                    .sum::<f64>()
                    / m
            })
            .collect();
        self.0.push((sim.time(), x));
        Ok(())
    }
}

/// Two weightless boxes held above a tank of water (out of the fluid's reach: no interface
/// force), each moored with the spring that gives its mass the surge period `T₀ = 0.8 s` and
/// started at `u₀ = 0.1 m/s` sideways, follow the analytic motion of a mass on a spring over
/// two periods, at the fluid's step (`Δt ≈ 0.009 s`, `ω₀ Δt ≈ 0.07`), within 1%, the
/// size `(ω₀ Δt)² ≈ 0.5%` of the error of the midpoint force held over a step:
/// - undamped: `x − x₀ = (u₀/ω₀) sin ω₀t`, relative to the amplitude `u₀/ω₀`;
/// - critically damped: `x − x₀ = u₀ t e^{−ω₀t}`, relative to its peak `u₀/(e ω₀)`.
///
/// The spring taken at the step's start instead would grow the undamped oscillation by
/// `e^{ω₀² Δt t/4}`, 25% over the two periods.
///
/// Neither box moves vertically or rotates (the force is horizontal and shared out by mass).
#[test]
fn a_moored_body_moves_as_a_mass_on_a_spring() {
    let (dx, depth, width) = (0.01, 0.2, 1.2);
    let tank = water_tank(width, depth, depth + 0.1, dx, true, |_| false).unwrap();
    let t0 = 0.8;
    let omega = std::f64::consts::TAU / t0;
    let u0 = 0.1;
    let mut builder = SimulationBuilder::new(tank.isph, tank.fluid).wall(tank.walls);
    let mut start = Vec::new();
    for (i, cx) in [0.3, 0.9].into_iter().enumerate() {
        let points = lattice::fill_box(
            Vector::<2>::new(cx - 0.1, depth + 0.2),
            Vector::<2>::new(cx + 0.1, depth + 0.3),
            dx,
        )
        .unwrap();
        let mut body =
            RigidBody::from_lattice(points, dx, 500.0, Constraint::Free, Vector::zeros()).unwrap();
        body.set_centre_velocity(Vector::<2>::new(u0, 0.0));
        let zeta = i as f64; // 0, then 1
        start.push((body.centre(), body.positions().to_vec()));
        builder = builder
            .moor(i, Mooring::with_period(body.mass(), t0, zeta).unwrap())
            .structure(Box::new(body));
    }
    let mut sim = builder.build().unwrap();
    let mut surge = Surge(Vec::new());
    sim.run(2.0 * t0, &mut [&mut surge]).unwrap();
    let amplitude = u0 / omega;
    let peak = u0 / (std::f64::consts::E * omega);
    let (mut worst_free, mut worst_damped) = (0.0_f64, 0.0_f64);
    for (t, x) in &surge.0 {
        let free = x[0] - start[0].0[0] - amplitude * (omega * t).sin();
        let damped = x[1] - start[1].0[0] - u0 * t * (-omega * t).exp();
        worst_free = worst_free.max(free.abs() / amplitude);
        worst_damped = worst_damped.max(damped.abs() / peak);
    }
    println!(
        "{} steps; worst error: undamped {:.3}% of the amplitude, critically damped {:.3}% of \
         the peak",
        surge.0.len(),
        100.0 * worst_free,
        100.0 * worst_damped
    );
    assert!(worst_free < 0.01, "undamped: {worst_free}");
    assert!(worst_damped < 0.01, "critically damped: {worst_damped}");
    for (i, (_, p0)) in start.iter().enumerate() {
        let b = sim.structure(i).unwrap();
        let shift = b.positions()[0] - p0[0];
        for (p, q) in b.positions().iter().zip(p0) {
            assert!(
                ((p - q) - shift).norm() < 1e-12,
                "box {i} deformed or rotated"
            );
        }
        assert!(
            shift[1].abs() < 1e-12,
            "box {i} moved vertically by {}",
            shift[1]
        );
    }
}

/// Bad moorings are errors at construction, not panics in a step.
#[test]
fn bad_moorings_are_rejected() {
    assert!(Mooring::with_period(0.0, 10.0, 1.0).is_err());
    assert!(Mooring::with_period(1.0, f64::NAN, 1.0).is_err());
    assert!(Mooring::with_period(1.0, 10.0, -1.0).is_err());
    let negative = Mooring {
        stiffness: -1.0,
        damping: 0.0,
    };
    assert!(negative.validate().is_err());
    let tank = water_tank(0.2, 0.1, 0.2, 0.02, true, |_| false).unwrap();
    let good = Mooring::with_period(1.0, 10.0, 1.0).unwrap();
    // No structure 0 to moor.
    let built = SimulationBuilder::new(tank.isph, tank.fluid)
        .moor(0, good)
        .build();
    assert!(built.is_err());
}
