//! The solver's state between steps, for checkpoints: [`IsphState`], [`Isph::state`] and
//! [`Isph::restore`].

use super::Isph;
use floe_kernel::{Kernel, Vector};

/// What an [`Isph`] carries from one step to the next besides the [`Fluid`](crate::Fluid)
/// itself: its clock and the accelerations of the last step. With the fluid's particles,
/// pressures (the PPE's warm start) and these, the next steps are the same bit for bit; the
/// neighbour lists, the PPE system and the other buffers are rebuilt at every step from the
/// particles.
#[derive(Debug, Clone, PartialEq)]
pub struct IsphState<const D: usize> {
    /// Steps taken.
    pub steps: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Each fluid particle's acceleration over the last step, `(uⁿ⁺¹ − uⁿ)/Δt` (the force
    /// limit of [`Isph::stable_dt`] reads it); empty before the first step.
    pub acceleration: Vec<Vector<D>>,
    /// The fluid's mass-mean acceleration `ā` of the last step (the PPE's consistency
    /// correction, `m_i·ρ₀(g − ā)`).
    pub mean_acceleration: Vector<D>,
}

impl<K: Kernel<D>, const D: usize> Isph<K, D> {
    /// A copy of the state the next step depends on (see [`IsphState`]).
    pub fn state(&self) -> IsphState<D> {
        IsphState {
            steps: self.steps,
            time: self.time,
            acceleration: self.accel.clone(),
            mean_acceleration: self.mean_accel,
        }
    }

    /// Puts the solver back into `state` (taken by [`state`](Self::state) from a solver with
    /// the same parameters): with the same fluid, the next steps repeat those after the
    /// state was taken bit for bit.
    ///
    /// ```
    /// use floe_isph::{Boundary, ConjugateGradient, cases::tank_at_rest};
    ///
    /// let (mut isph, mut fluid, walls) =
    ///     tank_at_rest::<2>(0.1, 0.05, 5, Box::new(ConjugateGradient::default())).unwrap();
    /// let mut wall_pressure = vec![0.0; walls.len()];
    /// let mut step = |isph: &mut floe_isph::Isph<_, 2>, fluid: &mut floe_isph::Fluid<2>| {
    ///     let dt = isph.stable_dt(fluid);
    ///     let mut b = [Boundary { particles: &walls, acceleration: None, pressure: &mut wall_pressure }];
    ///     isph.step(fluid, &mut b, dt).unwrap();
    /// };
    /// step(&mut isph, &mut fluid);
    /// let (saved, saved_fluid) = (isph.state(), fluid.clone());
    /// step(&mut isph, &mut fluid);
    /// let once = fluid.clone();
    /// // Back to the saved state: the same step again, bit for bit.
    /// isph.restore(&saved);
    /// fluid = saved_fluid;
    /// step(&mut isph, &mut fluid);
    /// assert_eq!(fluid.particles.position, once.particles.position);
    /// assert_eq!(fluid.pressure, once.pressure);
    /// assert_eq!(isph.steps(), 2);
    /// ```
    pub fn restore(&mut self, state: &IsphState<D>) {
        self.steps = state.steps;
        self.time = state.time;
        self.accel.clone_from(&state.acceleration);
        self.mean_accel = state.mean_acceleration;
    }
}
