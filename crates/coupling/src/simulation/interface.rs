//! The fluid–solid interface forces (PHYSICS.md eqs. 13–14): the pair forces, and their sum
//! over each structure with the pressure part renormalised so that it does not depend on the
//! water–solid gap (docs/ARCHITECTURE.md, "The water–plate gap").

use super::Simulation;
use floe_kernel::{Kernel, NeighbourList, Pairs, Periodicity, Vector};

/// How the pressure part of the interface force (eq. 13) is summed over a fluid particle's
/// solid neighbours ([`SimulationBuilder::interface_pressure`](super::SimulationBuilder::interface_pressure)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum InterfacePressure {
    /// Eq. 13 as printed, [`interface_pressure_force`] for every pair. The total depends at
    /// first order on the gap between the water's first row and the solid's surface row:
    /// under a 2 m column at rest a fixed floor lowered by 5% of a spacing takes 6.4% less
    /// load at 4 and at 8 particles across the plate (example `floor_load`), and the water
    /// does not see the gap.
    Symmetric,
    /// Each fluid particle's pairs scaled by [`uniform_pressure_scale`] of its kernel sums,
    /// so that a uniform pressure exerts no net force on it along its boundary's normal: the
    /// solid takes the share of the particle's pressure force that its own fluid neighbours
    /// leave, whatever the gap (the fixed floor lowered by 5% of a spacing: 0.11% less load
    /// at 4 across, 0.06% at 8).
    /// On a lattice that continues into the solid the scale is 1 and this is eq. 13.
    #[default]
    Renormalised,
}

/// Bounds of [`uniform_pressure_scale`]. Outside them the kernel sums describe no surface
/// the particle presses on (a corner, a splash, a penetration), and the scale must not
/// amplify a small pair force. On a flat boundary the water's second row, whose share of the
/// solid's kernel is small and changes fastest, reaches them when the gap is 0.2 spacing
/// off the lattice's, the first row at about half a spacing: a fixed floor lowered by 0.2
/// spacing under a 2 m column takes 0.975 of the weight (0.750 with
/// [`InterfacePressure::Symmetric`]; example `floor_load`).
pub const SCALE_BOUNDS: (f64, f64) = (0.5, 2.0);

/// The scale of a fluid particle's interface pressure pairs that makes a uniform pressure
/// exert no net force on it along its boundaries' kernel-gradient sum:
///
/// `s_f = −(G_f · G_b) / |G_b|²`,  `G_f = Σ_{j ∈ fluid} V_j ∇_f W_fj`,  `G_b = Σ_{b ∈ walls, solids} V_b ∇_f W_fb`,
///
/// clamped to [`SCALE_BOUNDS`]; 1 where `G_b = 0`. For a uniform `P` the pressure forces on
/// `f` are `−2P V_f (G_f + s_f G_b)`, zero along `G_b` (the first-order consistency
/// `∇1 = 0` of the particle's kernel sum, completed by the boundary as the wall
/// renormalisation of Ferrand et al. 2013 does): the interface force of eq. 13 then carries
/// the pressure `P` over the particle's share of the surface however far the solid's
/// particles sit from it.
///
/// ```
/// use floe_coupling::uniform_pressure_scale;
/// use floe_kernel::{CubicSpline, Kernel, Vector};
///
/// // Water on a lattice above y = 0, a floor of four rows below it lowered by `gap`;
/// // the sums seen by a particle of the water's first row.
/// let dx = 0.01;
/// let k = CubicSpline::<2>::new(1.3 * dx).unwrap();
/// let sums = |gap: f64| {
///     let (mut g_f, mut g_b) = (Vector::<2>::zeros(), Vector::<2>::zeros());
///     let x_f = Vector::<2>::new(0.0, 0.5 * dx);
///     for i in -5..=5 {
///         for j in -4..6 {
///             let y = (j as f64 + 0.5) * dx - if j < 0 { gap } else { 0.0 };
///             let r = x_f - Vector::<2>::new(i as f64 * dx, y);
///             let g = r * (dx * dx * k.grad_factor(r.norm()));
///             if j < 0 { g_b += g } else { g_f += g }
///         }
///     }
///     (g_f, g_b)
/// };
/// let (g_f, g_b) = sums(0.0);
/// assert!((uniform_pressure_scale(&g_f, &g_b) - 1.0).abs() < 1e-12);
/// // Lowered by 5% of a spacing, the floor's raw share falls by 5%; the scale restores it.
/// let (g_f, g_b) = sums(0.05 * dx);
/// let s = uniform_pressure_scale(&g_f, &g_b);
/// assert!(s > 1.04 && s < 1.07, "{s}");
/// assert!((g_f + g_b * s)[1].abs() < 1e-12 * g_f.norm());
/// ```
pub fn uniform_pressure_scale<const D: usize>(g_f: &Vector<D>, g_b: &Vector<D>) -> f64 {
    let b2 = g_b.norm_squared();
    if b2 > 0.0 {
        (-g_f.dot(g_b) / b2).clamp(SCALE_BOUNDS.0, SCALE_BOUNDS.1)
    } else {
        1.0
    }
}

/// The pressure force between a solid particle `a` and a fluid particle `f` (PHYSICS.md
/// eq. 13, pressure part), in the symmetric SPH form
///
/// `F_af = −V_a V_f (P_a + P_f) ∇_a W_af`,  `∇_a W_af = (1/r)(dW/dr) r_af`, `r_af = r_a − r_f`,
///
/// with `P_a` the solid particle's pressure extrapolated by the fluid (Adami et al. 2012).
/// The force on `f` from `a` is `F_fa = −F_af` exactly: the expression is symmetric in the
/// pair except for `r_af = −r_fa`. Summed over a solid whose boundary pressures continue the
/// fluid's pressure field, `Σ_a Σ_f F_af ≈ −∮ P n dS`, the pressure force on its surface.
pub fn interface_pressure_force<K: Kernel<D>, const D: usize>(
    kernel: &K,
    v_a: f64,
    v_f: f64,
    p_a: f64,
    p_f: f64,
    r_af: &Vector<D>,
    r: f64,
) -> Vector<D> {
    r_af * (-(v_a * v_f) * (p_a + p_f) * kernel.grad_factor(r))
}

/// The viscous force between a solid particle `a` and a fluid particle `f` (PHYSICS.md
/// eq. 14's fluid–solid term, in the Morris et al. (1997) form of the fluid's own viscosity,
/// eq. 5, with the solid particle moving at its own velocity):
///
/// `F_af = ρ₀ V_a V_f 2ν u_af (r_af · ∇_a W_af) / (r² + ε²)`,  `u_af = u_a − u_f`,
///
/// (`r_af · ∇_a W_af ≤ 0`: a drag on the solid along its velocity relative to the fluid).
/// Antisymmetric in the pair like [`interface_pressure_force`]: `F_fa = −F_af` exactly.
pub fn interface_viscous_force<K: Kernel<D>, const D: usize>(
    kernel: &K,
    rho0_nu: f64,
    eps2: f64,
    v_a: f64,
    v_f: f64,
    u_af: Vector<D>,
    r: f64,
) -> Vector<D> {
    u_af * (2.0 * rho0_nu * (v_a * v_f) * kernel.grad_factor(r) * (r * r) / (r * r + eps2))
}

impl<K: Kernel<D>, const D: usize> Simulation<K, D> {
    /// Computes the interface force on every solid particle and the opposite sums on the
    /// fluid particles ([`interface_pressure_force`] scaled per fluid particle as
    /// [`InterfacePressure`] says, plus [`interface_viscous_force`]); returns the two totals,
    /// each summed in a fixed order.
    pub(super) fn interface_forces(&mut self) -> floe_kernel::Result<(Vector<D>, Vector<D>)> {
        let n = self.fluid.particles.len();
        self.fluid_force.clear();
        self.fluid_force.resize(n, Vector::zeros());
        self.interface_scale.clear();
        self.interface_scale.resize(n, 1.0);
        if self.solids.is_empty() {
            return Ok((Vector::zeros(), Vector::zeros()));
        }
        self.fluid_grid.build(&self.fluid.particles.position)?;
        for s in &mut self.solids {
            s.grid.build(s.body.positions())?;
            // The solid's particles query the fluid grid; the fluid's lists to the solid are
            // the transpose (no query per fluid particle of the solid's grid).
            self.fluid_grid
                .neighbours_of(s.body.positions(), &mut s.to_fluid)?;
            s.to_fluid.transpose_into(&mut s.from_fluid);
        }
        if self.interface_pressure == InterfacePressure::Renormalised {
            self.renormalise_interface()?;
        }
        let kernel = self.isph.kernel();
        let periodicity = Periodicity::<D>::none();
        let rho0 = self.isph.params().rest_density;
        let rho0_nu = rho0 * self.isph.params().viscosity;
        let eps2 = (self.isph.params().epsilon * kernel.h()).powi(2);
        let xf = &self.fluid.particles.position;
        let uf = &self.fluid.particles.velocity;
        let mf = &self.fluid.particles.mass;
        let pf = &self.fluid.pressure;
        let scale = &self.interface_scale;
        let mut on_solids = Vector::<D>::zeros();
        for s in &mut self.solids {
            let xs = s.body.positions();
            let vs = s.body.volumes();
            let us = s.body.velocities();
            let ps = &s.pressure;
            s.force.iter_mut().for_each(|f| *f = Vector::zeros());
            let pairs = Pairs::new(xs, xf, &s.to_fluid, &periodicity)?;
            pairs.gather(&mut s.force, |a, f, r_af, r| {
                let vf = mf[f] / rho0;
                interface_pressure_force(kernel, vs[a], vf, ps[a], pf[f], r_af, r) * scale[f]
                    + interface_viscous_force(kernel, rho0_nu, eps2, vs[a], vf, us[a] - uf[f], r)
            })?;
            let pairs = Pairs::new(xf, xs, &s.from_fluid, &periodicity)?;
            pairs.gather(&mut self.fluid_force, |f, a, r_fa, r| {
                let vf = mf[f] / rho0;
                interface_pressure_force(kernel, vf, vs[a], pf[f], ps[a], r_fa, r) * scale[f]
                    + interface_viscous_force(kernel, rho0_nu, eps2, vf, vs[a], uf[f] - us[a], r)
            })?;
            on_solids = s.force.iter().fold(on_solids, |acc, f| acc + f);
        }
        let on_fluid = self
            .fluid_force
            .iter()
            .fold(Vector::<D>::zeros(), |acc, f| acc + f);
        Ok((on_solids, on_fluid))
    }

    /// Fills `interface_scale` with [`uniform_pressure_scale`] for every fluid particle
    /// that has a solid neighbour and is not on the free surface (where the missing part
    /// of its kernel is air, not solid); the others keep 1. `G_b` sums over every wall set
    /// and structure, `G_f` over the fluid, at the fluid's end-of-step positions and the
    /// structures' current ones (those of the pair forces). Needs `fluid_grid` and each
    /// structure's `grid` and `from_fluid` of this step.
    fn renormalise_interface(&mut self) -> floe_kernel::Result<()> {
        let kernel = self.isph.kernel();
        let periodicity = Periodicity::<D>::none();
        let rho0 = self.isph.params().rest_density;
        let (xf, mf) = (&self.fluid.particles.position, &self.fluid.particles.mass);
        let free_surface = &self.fluid.free_surface;
        let touched: Vec<usize> = (0..xf.len())
            .filter(|&f| {
                !free_surface[f]
                    && self
                        .solids
                        .iter()
                        .any(|s| !s.from_fluid.neighbours(f).is_empty())
            })
            .collect();
        if touched.is_empty() {
            return Ok(());
        }
        let xt: Vec<Vector<D>> = touched.iter().map(|&f| xf[f]).collect();
        let mut g_b = vec![Vector::<D>::zeros(); xt.len()];
        let mut g_f = vec![Vector::<D>::zeros(); xt.len()];
        let mut list = NeighbourList::default();
        for s in &self.solids {
            let (xs, vs) = (s.body.positions(), s.body.volumes());
            s.grid.neighbours_of(&xt, &mut list)?;
            Pairs::new(&xt, xs, &list, &periodicity)?
                .gather(&mut g_b, |_, a, r, d| r * (vs[a] * kernel.grad_factor(d)))?;
        }
        for (grid, w) in self.wall_grids.iter_mut().zip(&self.walls) {
            if w.is_moving() || grid.is_empty() {
                grid.build(&w.particles.position)?;
            }
            let p = &w.particles;
            grid.neighbours_of(&xt, &mut list)?;
            Pairs::new(&xt, &p.position, &list, &periodicity)?.gather(&mut g_b, |_, j, r, d| {
                r * (p.volume(j) * kernel.grad_factor(d))
            })?;
        }
        self.fluid_grid.neighbours_of(&xt, &mut list)?;
        Pairs::new(&xt, xf, &list, &periodicity)?.gather(&mut g_f, |_, j, r, d| {
            r * (mf[j] / rho0 * kernel.grad_factor(d))
        })?;
        for ((f, g_f), g_b) in touched.into_iter().zip(&g_f).zip(&g_b) {
            self.interface_scale[f] = uniform_pressure_scale(g_f, g_b);
        }
        Ok(())
    }
}
