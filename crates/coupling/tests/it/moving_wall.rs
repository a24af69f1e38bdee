//! Prescribed wall motions: a tank whose walls and floor heave together with a harmonic
//! motion carries its water with it rigidly. In the tank's accelerating frame the water is
//! at rest under the effective gravity `g − a(t)`, so (i) the fluid moves with the walls,
//! `u_f = v_w(t)`, and (ii) the pressure is hydrostatic in that frame,
//! `P = ρ (|g| + a_y) (η(t) − y)`, with `η` the model's `P = 0` level (the mean height of
//! the free-surface particle centres, which heave with the tank).

use floe_coupling::cases::water_tank;
use floe_coupling::{Observer, Simulation, SimulationBuilder, StepReport};
use floe_elastic::HarmonicTranslation;
use floe_kernel::{CubicSpline, Vector};

type V2 = Vector<2>;
const G: f64 = 9.81;
const RHO: f64 = 1000.0;
/// Tank width (m).
const WIDTH: f64 = 0.2;
/// Water depth (m).
const DEPTH: f64 = 0.1;
/// Particle spacing (m): 10 particles over the depth.
const DX: f64 = 0.01;
/// Heave frequency (rad/s): a 0.5 s period, far from the parametric (Faraday) resonance of
/// the first sloshing mode at `2 ω₁ = 2 √(g k tanh k d) ≈ 23.8 rad/s` (`k = π/W`).
const OMEGA: f64 = 4.0 * std::f64::consts::PI;

/// Worst deviations from rigid motion over the run.
#[derive(Default)]
struct Deviation {
    /// Heave amplitude (m).
    amplitude: f64,
    /// `max_t |ū − v_w(t)|`, `ū` the mass-mean fluid velocity (m/s).
    mean_speed: f64,
    /// `max_t max_f |u_f − v_w(t)|` over the particles off the free surface (m/s).
    interior_speed: f64,
    /// `max_t RMS_f (P_f − ρ (|g| + a_y) (η − y_f)) / (ρ |g| d)`.
    pressure: f64,
    /// Largest step (s).
    max_dt: f64,
    /// `|ū − v_w|` and the pressure's RMS error after the first step.
    first_step: (f64, f64),
}

impl Observer<CubicSpline<2>, 2> for Deviation {
    fn observe(
        &mut self,
        sim: &Simulation<CubicSpline<2>, 2>,
        report: &StepReport<2>,
    ) -> Result<(), String> {
        // The motion of `tank`: y = Y + A sin(ωt − π/2) + A, v = A ω cos(ωt − π/2).
        let phase = OMEGA * report.time - std::f64::consts::FRAC_PI_2;
        let v_wall = V2::new(0.0, self.amplitude * OMEGA * phase.cos());
        // The walls' mean acceleration over the step is that at its midpoint to O(Δt²): the
        // pressure balances the step's effective gravity `g − a(t − Δt/2)`.
        let a_y = -self.amplitude * OMEGA * OMEGA * (phase - 0.5 * OMEGA * report.dt).sin();
        let f = sim.fluid();
        let (x, u) = (&f.particles.position, &f.particles.velocity);
        let (mut level, mut n) = (0.0, 0);
        for (xi, &fs) in x.iter().zip(&f.free_surface) {
            // The surface away from the side walls' corners.
            if fs && (xi[0] - 0.5 * WIDTH).abs() < 0.5 * WIDTH - 3.0 * DX {
                level += xi[1];
                n += 1;
            }
        }
        let level = level / n as f64;
        let sq: f64 = x
            .iter()
            .zip(&f.pressure)
            .map(|(xi, p)| (p - RHO * (G + a_y) * (level - xi[1])).powi(2))
            .sum();
        let rms = (sq / x.len() as f64).sqrt() / (RHO * G * DEPTH);
        let m = &f.particles.mass;
        let mean =
            u.iter().zip(m).fold(V2::zeros(), |s, (u, m)| s + u * *m) / m.iter().sum::<f64>();
        let interior = u
            .iter()
            .zip(&f.free_surface)
            .filter(|(_, fs)| !**fs)
            .map(|(u, _)| (u - v_wall).norm())
            .fold(0.0, f64::max);
        self.max_dt = self.max_dt.max(report.dt);
        if report.step == 1 {
            // The impulsive start: see the test's tolerances.
            self.first_step = ((mean - v_wall).norm(), rms);
            return Ok(());
        }
        self.pressure = self.pressure.max(rms);
        self.mean_speed = self.mean_speed.max((mean - v_wall).norm());
        self.interior_speed = self.interior_speed.max(interior);
        Ok(())
    }
}

/// A 0.2 m × 0.1 m tank (three wall layers) whose walls heave as `A (1 − cos ωt)` (at rest at
/// t = 0) for 1 s (two periods), or stand still for `amplitude = 0` ([`water_tank`]: M4
/// kernel `h = 1.3 Δx`, the artificial viscosity of the floating-box runs), with the
/// corrected divergence in the PPE source (`floe_isph::Divergence::Corrected`), which the
/// tolerances below were set with. With the default stable form the same run gives
/// `|ū − v_w|` 0.44% and interior 12.4% of `A ω` (pressure 2.19e-2 ρ g d): the stable form
/// lets particles off the surface deviate more from a heaving wall — an open point of
/// issue 3, recorded in its notes.
fn tank(amplitude: f64) -> Deviation {
    let mut tank = water_tank(WIDTH, DEPTH, DEPTH + 4.0 * DX, DX, true, |_| false).unwrap();
    let mut params = tank.isph.params().clone();
    params.divergence = floe_isph::Divergence::Corrected;
    tank.isph = floe_isph::Isph::new(
        tank.kernel,
        params,
        floe_kernel::Periodicity::none(),
        Box::new(floe_isph::ConjugateGradient::default()),
    )
    .unwrap();
    let motion = HarmonicTranslation {
        amplitude: V2::new(0.0, amplitude),
        omega: OMEGA,
        phase: -std::f64::consts::FRAC_PI_2,
    };
    let mut sim = SimulationBuilder::new(tank.isph, tank.fluid)
        .moving_wall(tank.walls, Box::new(motion))
        .build()
        .unwrap();
    assert_eq!(sim.modules().moving_walls, 1);
    let mut dev = Deviation {
        amplitude,
        ..Deviation::default()
    };
    sim.run(1.0, &mut [&mut dev]).unwrap();
    // The walls end where the motion puts them.
    let (wall, x0) = (
        &sim.walls()[0],
        sim.walls()[0].reference_positions().unwrap(),
    );
    let expected = floe_elastic::Motion::position(&motion, &x0[0], 1.0);
    assert!((wall.particles.position[0] - expected).norm() <= 1e-12);
    dev
}

/// Tolerances, from the second step on: the mass-mean velocity follows the walls within 1%
/// of their speed amplitude `A ω` (measured 0.35%); the particles off the free surface
/// within 10% (measured 8.2%, growing slowly as the free-surface corners start a slosh;
/// running the fluid's no-penetration safeguard after the shift instead of before raised it
/// to 10.1%; the
/// free-surface corner particles reach 16%); the pressure's RMS deviation from the moving
/// frame's hydrostatics stays below `A ω³ Δt / |g|` (3.4%), the change of the effective
/// gravity over one step, which is the size of the error the fluid's lagged `∇P` in its
/// free-surface consistency correction can make (measured ≤ 2.1%). The first step, in which
/// the tank starts accelerating at 0.3 g from rest while the fluid's lagged `∇P` is the
/// hydrostatic first guess, is reported, not tested (mean 1.44% of `A ω`, pressure 2.3%).
/// The tank at rest is exact to 1e-9. Without the walls' acceleration in the fluid's wall
/// condition the same run misses by 129% (speed) and 73% (pressure).
#[test]
fn a_heaving_tank_carries_its_water_rigidly_with_hydrostatic_pressure_in_its_frame() {
    // Peak acceleration A ω² = 0.3 |g|.
    let amplitude = 0.3 * G / (OMEGA * OMEGA);
    let moving = tank(amplitude);
    let still = tank(0.0);
    let v_amp = amplitude * OMEGA;
    let pressure_bound = amplitude * OMEGA.powi(3) * moving.max_dt / G;
    println!(
        "heave A = {amplitude:.4} m, A ω = {v_amp:.3} m/s, A ω² = {:.3} m/s², Δt ≤ {:.2e} s: \
         |ū − v_w| ≤ {:.2}% of A ω, interior |u − v_w| ≤ {:.2}%, pressure RMS error ≤ {:.2e} \
         ρ g d (bound {pressure_bound:.2e}); first step {:.2}%, {:.2e} ρ g d; tank at rest: \
         {:.1e} m/s, {:.1e} ρ g d",
        amplitude * OMEGA * OMEGA,
        moving.max_dt,
        100.0 * moving.mean_speed / v_amp,
        100.0 * moving.interior_speed / v_amp,
        moving.pressure,
        100.0 * moving.first_step.0 / v_amp,
        moving.first_step.1,
        still.interior_speed,
        still.pressure
    );
    assert!(moving.mean_speed <= 0.01 * v_amp);
    assert!(moving.interior_speed <= 0.1 * v_amp);
    assert!(moving.pressure <= pressure_bound);
    assert!(still.interior_speed <= 1e-6 && still.pressure <= 1e-6);
}
