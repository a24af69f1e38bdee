//! The time mean of a solid's deflection over its own sub-steps, for a measurement that the
//! end-of-step samples alias: a heavy plate under water rings at a frequency of the order of
//! the fluid's step rate, so one sample per fluid step draws the ringing's phase at random.

use floe_elastic::{Structure, StructureState};
use floe_kernel::{Matrix, Vector};
use std::sync::{Arc, Mutex};

/// Time integral `∫ w dt` (m s) of the mean vertical displacement `w` of chosen particles,
/// and the time it covers (s), accumulated since it was last taken.
#[derive(Debug, Default, Clone, Copy)]
pub(super) struct DeflectionIntegral {
    pub integral: f64,
    pub duration: f64,
}

/// A [`Structure`] that advances the body it wraps one sub-step at a time (the same
/// `⌈Δt / stable_dt⌉` equal sub-steps the body takes itself) and integrates, by the
/// trapezoidal rule over those sub-steps, the mean vertical displacement of the particles
/// `mid` from their reference positions.
pub(super) struct TimeMeanDeflection {
    pub body: Box<dyn Structure<2>>,
    pub mid: Vec<usize>,
    pub reference: Vec<Vector<2>>,
    pub integral: Arc<Mutex<DeflectionIntegral>>,
}

/// Mean vertical displacement `Σ (y_i − Y_i) / n` of the particles `particles` at positions
/// `x` from their reference positions `reference` (m).
pub(super) fn mean_vertical_displacement(
    x: &[Vector<2>],
    particles: &[usize],
    reference: &[Vector<2>],
) -> f64 {
    particles
        .iter()
        .map(|&i| x[i][1] - reference[i][1])
        .sum::<f64>()
        / particles.len() as f64
}

impl TimeMeanDeflection {
    fn deflection(&self) -> f64 {
        mean_vertical_displacement(self.body.positions(), &self.mid, &self.reference)
    }
}

impl Structure<2> for TimeMeanDeflection {
    fn len(&self) -> usize {
        self.body.len()
    }
    fn positions(&self) -> &[Vector<2>] {
        self.body.positions()
    }
    fn velocities(&self) -> &[Vector<2>] {
        self.body.velocities()
    }
    fn volumes(&self) -> &[f64] {
        self.body.volumes()
    }
    fn masses(&self) -> &[f64] {
        self.body.masses()
    }
    fn external_forces_mut(&mut self) -> &mut [Vector<2>] {
        self.body.external_forces_mut()
    }
    fn advance(&mut self, dt: f64) -> floe_elastic::Result<usize> {
        if !(dt.is_finite() && dt > 0.0) {
            return self.body.advance(dt);
        }
        let n = (dt / self.body.stable_dt() * (1.0 - 1e-12)).ceil().max(1.0) as usize;
        let h = dt / n as f64;
        let mut sum = 0.0;
        let mut before = self.deflection();
        for _ in 0..n {
            self.body.advance(h)?;
            let after = self.deflection();
            sum += 0.5 * (before + after) * h;
            before = after;
        }
        let mut acc = self.integral.lock().unwrap_or_else(|e| e.into_inner());
        acc.integral += sum;
        acc.duration += dt;
        Ok(n)
    }
    fn stable_dt(&self) -> f64 {
        self.body.stable_dt()
    }
    fn time(&self) -> f64 {
        self.body.time()
    }
    fn remove_particles(&mut self, indices: &[usize]) -> floe_elastic::Result<()> {
        self.body.remove_particles(indices)
    }
    fn state(&self) -> StructureState<2> {
        self.body.state()
    }
    /// Restores the body and drops the integral gathered since: a coupling iteration that
    /// rewinds the step takes it again, and only the last take counts.
    fn restore(&mut self, state: &StructureState<2>) -> floe_elastic::Result<()> {
        self.body.restore(state)?;
        *self.integral.lock().unwrap_or_else(|e| e.into_inner()) = DeflectionIntegral::default();
        Ok(())
    }
    fn cauchy_stress(&self, out: &mut Vec<Matrix<2>>) -> bool {
        self.body.cauchy_stress(out)
    }
}
