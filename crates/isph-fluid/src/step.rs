//! The projection step (PHYSICS.md §2, the paper's eqs. 3–7).

use crate::ppe::{DIRICHLET, PpeSystem};
use crate::{Divergence, Error, FluidParams, PressureGradient, PressureSolver, Result};
use floe_kernel::operators::{self, Pairs};
use floe_kernel::{
    CellGrid, Kernel, Matrix, NeighbourList, ParticleSet, Periodicity, Permutation, Vector,
};
use rayon::prelude::*;
use std::time::Instant;

/// The fluid's state: its particles with the fields the projection produces.
#[derive(Debug, Clone)]
pub struct Fluid<const D: usize> {
    /// Positions, velocities, masses, densities (kept at `ρ₀`: the fluid is incompressible).
    pub particles: ParticleSet<D>,
    /// Pressure `P` (Pa) of the last step.
    pub pressure: Vec<f64>,
    /// Whether each particle was on the free surface (Dirichlet `P = 0`) in the last step.
    pub free_surface: Vec<bool>,
}

impl<const D: usize> Fluid<D> {
    /// A fluid at rest pressure 0 from its particles.
    ///
    /// # Errors
    /// The particle set's validation errors.
    pub fn new(particles: ParticleSet<D>) -> Result<Self> {
        particles.validate()?;
        let n = particles.len();
        Ok(Self {
            particles,
            pressure: vec![0.0; n],
            free_surface: vec![false; n],
        })
    }

    /// Reorders the particles, their pressures and free-surface flags by `order` (new
    /// particle `k` is old particle `order[k]`), e.g. along the cells of a [`CellGrid`] for
    /// memory locality ([`CellGrid::cell_order_into`]). [`Isph`] keeps no per-particle state
    /// between steps that depends on the order, so the reordered fluid steps on as before (to
    /// round-off: the pair sums run in another order).
    ///
    /// # Errors
    /// [`Error::Kernel`] if `order` does not have one entry per particle.
    pub fn reorder(&mut self, order: &mut Permutation) -> Result<()> {
        self.particles.reorder(order)?;
        order.apply(&mut self.pressure)?;
        order.apply(&mut self.free_surface)?;
        Ok(())
    }
}

/// What the fluid sees of a wall or a solid: particles it treats as boundary (positions and
/// velocities at the end of the step, masses and densities for their volumes), their
/// acceleration if they move, and where their pressure is written.
#[derive(Debug)]
pub struct Boundary<'a, const D: usize> {
    /// The boundary particles.
    pub particles: &'a ParticleSet<D>,
    /// Acceleration of each particle (`None`: at rest or uniform motion).
    pub acceleration: Option<&'a [Vector<D>]>,
    /// Output: pressure of each boundary particle, extrapolated from the fluid (Adami et
    /// al. 2012), for forces on solids and for output.
    pub pressure: &'a mut [f64],
}

/// What one step did and cost.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Time step taken (s).
    pub dt: f64,
    /// Pressure unknowns.
    pub unknowns: usize,
    /// Free-surface (Dirichlet) particles.
    pub free_surface: usize,
    /// Solver iterations.
    pub iterations: usize,
    /// True relative residual of the pressure solve.
    pub residual: f64,
    /// Fluid particles whose pressure the cavitation limit raised
    /// ([`FluidParams::cavitation_pressure`]).
    pub cavitating: usize,
    /// Fluid particles the no-penetration safeguard found squeezed between two boundaries
    /// less than a spacing apart (closer than half a spacing to a boundary particle after
    /// its pushes along the normals) and moved out of the gap to the nearest free place
    /// ([`FluidParams::no_penetration`]); 0 with the safeguard off.
    pub squeezed: usize,
    /// Wall time of the PPE assembly (s).
    pub assemble_seconds: f64,
    /// Wall time of the PPE solve (s).
    pub solve_seconds: f64,
    /// Wall time of the whole step (s).
    pub step_seconds: f64,
}

/// Neighbour lists from the fluid to one boundary, and from the boundary to the fluid.
#[derive(Debug, Clone)]
struct BoundaryLists<const D: usize> {
    grid: CellGrid<D>,
    fluid_to_wall: NeighbourList,
    wall_to_fluid: NeighbourList,
    /// The boundary's own neighbour lists, for its normals.
    within: NeighbourList,
    /// Unit normal of each boundary particle, pointing out of the boundary.
    normal: Vec<Vector<D>>,
    /// The positions `grid` was built for: a boundary that has not moved (a fixed wall) is
    /// not binned again.
    binned_at: Vec<Vector<D>>,
    /// The positions and volumes `normal` was computed for (cleared when `grid` is rebuilt):
    /// a boundary that has not moved keeps its normals.
    normal_at: (Vec<Vector<D>>, Vec<f64>),
    /// Each boundary particle's spacing `V^(1/D)`, computed with `normal`.
    spacing: Vec<f64>,
}

/// Neighbour lists of the fluid within itself that another module found, with the positions
/// they were found at ([`Isph::offer_neighbours`]).
#[derive(Debug, Default)]
struct OfferedLists<const D: usize> {
    at: Vec<Vector<D>>,
    list: NeighbourList,
    /// How many searches took these lists instead of searching.
    taken: u64,
}

/// The incompressible SPH solver: parameters, kernel, pressure solver and the buffers of one
/// step, reused from step to step.
#[derive(Debug)]
pub struct Isph<K: Kernel<D>, const D: usize> {
    kernel: K,
    params: FluidParams<D>,
    periodicity: Periodicity<D>,
    solver: Box<dyn PressureSolver>,
    steps: u64,
    time: f64,
    grid: CellGrid<D>,
    list: NeighbourList,
    /// Lists of the fluid within itself found by another module ([`Isph::offer_neighbours`]).
    offered: OfferedLists<D>,
    walls: Vec<BoundaryLists<D>>,
    u_star: Vec<Vector<D>>,
    r_star: Vec<Vector<D>>,
    accel: Vec<Vector<D>>,
    volume: Vec<f64>,
    /// Position divergence `∇·r` at `r*`.
    div_r: Vec<f64>,
    /// Outward unit normal `-Σ_j V_j ∇_i W_ij / |…|` at `r*` (fluid and boundaries).
    normal: Vec<Vector<D>>,
    scalar: Vec<f64>,
    correction: Vec<Matrix<D>>,
    grad: Vec<Vector<D>>,
    /// Mass-mean acceleration of the fluid in the last step, for the consistency correction.
    mean_accel: Vector<D>,
    /// Unit normal of the boundaries seen from each fluid particle (zero away from them).
    wall_normal: Vec<Vector<D>>,
    ppe: PpeSystem,
}

impl<K: Kernel<D>, const D: usize> Isph<K, D> {
    /// A solver for `kernel` and `params`, with the given periodic axes and pressure solver.
    ///
    /// # Errors
    /// Invalid parameters; an invalid periodic box for the kernel's support.
    pub fn new(
        kernel: K,
        params: FluidParams<D>,
        periodicity: Periodicity<D>,
        solver: Box<dyn PressureSolver>,
    ) -> Result<Self> {
        params.validate()?;
        let grid = CellGrid::new(kernel.support_radius(), periodicity)?;
        Ok(Self {
            kernel,
            params,
            periodicity,
            solver,
            steps: 0,
            time: 0.0,
            grid,
            list: NeighbourList::new(),
            offered: OfferedLists::default(),
            walls: Vec::new(),
            u_star: Vec::new(),
            r_star: Vec::new(),
            accel: Vec::new(),
            volume: Vec::new(),
            div_r: Vec::new(),
            normal: Vec::new(),
            scalar: Vec::new(),
            correction: Vec::new(),
            grad: Vec::new(),
            wall_normal: Vec::new(),
            mean_accel: Vector::zeros(),
            ppe: PpeSystem::default(),
        })
    }

    /// Offers the fluid's neighbour lists within itself at `positions`, found by another
    /// module with [`CellGrid::neighbours_within`] of radius `radius` over `periodicity` (the
    /// coupled simulation offers the heat solver's, found where the fluid ends each step). A
    /// later search of this solver at exactly these positions — the next step's predictor —
    /// copies them instead of searching again. They are the lists its own search would find,
    /// pair for pair in the same order, so the step is bit for bit the same, one search
    /// cheaper. Returns whether the lists were kept: not for another radius than the
    /// kernel's support or another periodicity than this solver's, nor where `list` is not
    /// one list per position over the same set.
    pub fn offer_neighbours(
        &mut self,
        positions: &[Vector<D>],
        radius: f64,
        periodicity: &Periodicity<D>,
        list: &NeighbourList,
    ) -> bool {
        let fits = radius == self.grid.radius()
            && *periodicity == self.periodicity
            && list.len() == positions.len()
            && list.n_sources() == positions.len();
        if fits {
            self.offered.at.clear();
            self.offered.at.extend_from_slice(positions);
            self.offered.list.clone_from(list);
        }
        fits
    }

    /// How many neighbour searches took offered lists ([`offer_neighbours`](Self::offer_neighbours))
    /// instead of searching.
    pub fn offered_lists_taken(&self) -> u64 {
        self.offered.taken
    }

    /// The parameters.
    pub fn params(&self) -> &FluidParams<D> {
        &self.params
    }

    /// The kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// The adaptive time step for the current state:
    /// `min(C_u h/|u|max, C_ν h²/ν, C_a √(h/|a|max), Δt_max)`, with `|a|max` the largest of
    /// `|g|` and the accelerations of the last step and `ν` the viscosity plus the
    /// equivalent viscosity of the artificial viscosity, if any.
    pub fn stable_dt(&self, fluid: &Fluid<D>) -> f64 {
        let h = self.kernel.h();
        let ts = &self.params.time_step;
        let umax = fluid
            .particles
            .velocity
            .iter()
            .map(|u| u.norm())
            .fold(0.0, f64::max);
        let amax = self
            .accel
            .iter()
            .map(|a| a.norm())
            .fold(self.params.gravity.norm(), f64::max);
        let mut dt = ts.max;
        if umax > 0.0 {
            dt = dt.min(ts.courant * h / umax);
        }
        let nu = self.params.viscosity
            + self
                .params
                .artificial_viscosity
                .map_or(0.0, |av| av.equivalent_viscosity(h, D));
        if nu > 0.0 {
            dt = dt.min(ts.viscous * h * h / nu);
        }
        if amax > 0.0 {
            dt = dt.min(ts.force * (h / amax).sqrt());
        }
        dt
    }

    /// Advances the fluid by `dt` with the boundaries at their end-of-step positions:
    ///
    /// 1. predictor (eqs. 3–5): `u* = uⁿ + Δt (ν∇²uⁿ + g)` (Morris viscosity, walls no-slip
    ///    at their velocity; plus the optional [`ArtificialViscosity`](crate::ArtificialViscosity)),
    ///    `r* = rⁿ + Δt u*`;
    /// 2. neighbours at `r*`; free surface where `∇·r < threshold` (walls included);
    /// 3. PPE (eq. 7) at `r*` with the chosen source, solved by the pressure solver, warm
    ///    started from the last pressure, the solution limited from below to the cavitation
    ///    pressure ([`FluidParams::cavitation_pressure`]);
    /// 4. corrector `uⁿ⁺¹ = u* - Δt ∇P/ρ₀`, `rⁿ⁺¹ = rⁿ + Δt (uⁿ + uⁿ⁺¹)/2`;
    /// 5. the no-penetration safeguard, then particle shifting; boundary pressures
    ///    extrapolated from the fluid; checks for NaN and escapes.
    ///
    /// # Errors
    /// [`Error::PressureNotConverged`], [`Error::SolverFailed`], [`Error::NonFinite`],
    /// [`Error::Unstable`], [`Error::Escaped`], or a neighbour-search error. A failed
    /// pressure solve leaves positions, velocities and pressures as they were (the
    /// free-surface flags are those of the failed step).
    pub fn step(
        &mut self,
        fluid: &mut Fluid<D>,
        boundaries: &mut [Boundary<'_, D>],
        dt: f64,
    ) -> Result<StepReport> {
        floe_kernel::in_pool(|| self.step_on_pool(fluid, boundaries, dt))
    }

    /// [`step`](Self::step)'s work, on a thread of rayon's pool ([`floe_kernel::in_pool`]).
    fn step_on_pool(
        &mut self,
        fluid: &mut Fluid<D>,
        boundaries: &mut [Boundary<'_, D>],
        dt: f64,
    ) -> Result<StepReport> {
        let start = Instant::now();
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidParameter {
                name: "dt",
                value: dt,
                rule: "must be finite and > 0",
            });
        }
        let n = fluid.particles.len();
        let rho0 = self.params.rest_density;
        let eps2 = (self.params.epsilon * self.kernel.h()).powi(2);
        let g = self.params.gravity;
        self.walls.resize_with(boundaries.len(), || BoundaryLists {
            grid: self.grid.clone(),
            fluid_to_wall: NeighbourList::new(),
            wall_to_fluid: NeighbourList::new(),
            within: NeighbourList::new(),
            normal: Vec::new(),
            binned_at: Vec::new(),
            normal_at: (Vec::new(), Vec::new()),
            spacing: Vec::new(),
        });
        self.volume.clear();
        self.volume
            .extend(fluid.particles.mass.iter().map(|m| m / rho0));

        // 1. Predictor at rⁿ.
        self.bin_boundaries(boundaries)?;
        self.neighbours(&fluid.particles.position, boundaries)?;
        let x = &fluid.particles.position;
        let u = &fluid.particles.velocity;
        let nu = self.params.viscosity;
        self.accel.clear();
        self.accel.resize(n, g);
        if nu > 0.0 {
            let k = &self.kernel;
            let morris = |vj: f64, uij: Vector<D>, r: f64| {
                uij * (vj * 2.0 * nu * k.grad_factor(r) * r * r / (r * r + eps2))
            };
            let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
            let vol = &self.volume;
            pairs.gather(&mut self.accel, |i, j, _, r| morris(vol[j], u[i] - u[j], r))?;
            for (b, w) in boundaries.iter().zip(&self.walls) {
                let wp = b.particles;
                // No-slip at the wall surface (Adami et al. 2012): the boundary particle
                // carries 2 u_w - ũ, with ũ the Shepard interpolation of the fluid velocity
                // at the boundary particle (u_w where no fluid is near).
                let periodicity = &self.periodicity;
                let ghost: Vec<Vector<D>> = (0..wp.len())
                    .into_par_iter()
                    .map(|j| {
                        let (mut num, mut den) = (Vector::<D>::zeros(), 0.0);
                        for &f in w.wall_to_fluid.neighbours(j) {
                            let f = f as usize;
                            let wgt = k.w(periodicity.displacement(&wp.position[j], &x[f]).norm());
                            num += u[f] * wgt;
                            den += wgt;
                        }
                        let uw = wp.velocity[j];
                        if den > 0.0 { uw * 2.0 - num / den } else { uw }
                    })
                    .collect();
                let pairs = Pairs::new(x, &wp.position, &w.fluid_to_wall, &self.periodicity)?;
                pairs.gather(&mut self.accel, |i, j, _, r| {
                    morris(wp.volume(j), u[i] - ghost[j], r)
                })?;
            }
        }
        if let Some(av) = self.params.artificial_viscosity {
            let (k, h) = (&self.kernel, self.kernel.h());
            let alpha_c = av.alpha * av.velocity_scale / rho0;
            let mass = &fluid.particles.mass;
            let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
            pairs.gather(&mut self.accel, |i, j, rij, r| {
                let approach = (u[i] - u[j]).dot(rij);
                if approach >= 0.0 {
                    return Vector::zeros();
                }
                // -m_j Π_ij ∇_i W_ij with Π_ij = -α c h μ_ij / ρ₀, μ_ij = h u_ij·r_ij/(r² + 0.01h²).
                let mu = h * approach / (r * r + 0.01 * h * h);
                rij * (mass[j] * alpha_c * mu * k.grad_factor(r))
            })?;
        }
        self.u_star.clear();
        self.u_star
            .extend(u.iter().zip(&self.accel).map(|(u, a)| u + a * dt));
        self.r_star.clear();
        self.r_star
            .extend(x.iter().zip(&self.u_star).map(|(x, u)| x + u * dt));

        // 2. Neighbours and free surface at r*.
        let r_star = std::mem::take(&mut self.r_star);
        self.neighbours(&r_star, boundaries)?;
        let fs = self.free_surface(&r_star, boundaries)?;
        self.correction_matrices(&r_star, boundaries)?;
        fluid.free_surface.clone_from(&fs);
        let n_free = fs.iter().filter(|&&f| f).count();

        // 3. PPE and the pressure gradient.
        let t_assemble = Instant::now();
        self.assemble(&r_star, boundaries, &fs, dt, &fluid.particles.mass)?;
        let assemble_seconds = t_assemble.elapsed().as_secs_f64();
        let t_solve = Instant::now();
        let (iterations, residual, cavitating) = match self.solve_pressure(&mut fluid.pressure) {
            Ok(r) => r,
            Err(e) => {
                self.r_star = r_star;
                return Err(e);
            }
        };
        let solve_seconds = t_solve.elapsed().as_secs_f64();
        self.pressure_gradient(&r_star, boundaries, &fluid.pressure, &fluid.particles.mass)?;

        // 4. Corrector.
        let u_old = &mut fluid.particles.velocity;
        let x = &mut fluid.particles.position;
        for i in 0..n {
            let u_new = self.u_star[i] - self.grad[i] * (dt / rho0);
            self.accel[i] = (u_new - u_old[i]) / dt;
            x[i] = self
                .periodicity
                .wrap(&(x[i] + (u_old[i] + u_new) * (0.5 * dt)));
            u_old[i] = u_new;
        }

        let total: f64 = fluid.particles.mass.iter().sum();
        self.mean_accel = if total > 0.0 {
            fluid
                .particles
                .mass
                .iter()
                .zip(&self.accel)
                .map(|(m, a)| a * *m)
                .sum::<Vector<D>>()
                / total
        } else {
            Vector::zeros()
        };

        // 5. No-penetration safeguard, particle shifting, boundary pressures and checks.
        let squeezed = if self.params.no_penetration {
            self.keep_out_of_boundaries(fluid, boundaries, true)?
        } else {
            0
        };
        if let Some(shifting) = self.params.shifting {
            self.shift(fluid, boundaries, dt, shifting)?;
        }
        self.boundary_pressures(&r_star, boundaries, &fluid.pressure)?;
        self.r_star = r_star;
        self.check(fluid)?;
        self.steps += 1;
        self.time += dt;
        Ok(StepReport {
            dt,
            unknowns: self.ppe.len(),
            free_surface: n_free,
            iterations,
            residual,
            cavitating,
            squeezed,
            assemble_seconds,
            solve_seconds,
            step_seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// Solves the assembled PPE warm-started from `pressure` and writes the result back (0 on
    /// Dirichlet particles, no lower than the cavitation limit
    /// [`FluidParams::cavitation_pressure`]); returns iterations, true relative residual (of
    /// the unlimited solution) and the number of particles held at the limit.
    fn solve_pressure(&mut self, pressure: &mut [f64]) -> Result<(usize, f64, usize)> {
        let mut solution = std::mem::take(&mut self.ppe.solution);
        solution.clear();
        solution.extend(self.ppe.particle.iter().map(|&i| pressure[i]));
        let solved = if self.ppe.is_empty() {
            Ok(0)
        } else {
            let a = self.ppe.matrix();
            let (tol, max_it) = (self.params.tolerance, self.params.max_iterations);
            self.solver
                .solve(a, &self.ppe.rhs, &mut solution, tol, max_it)
        };
        self.ppe.solution = solution;
        let iterations = solved.map_err(|reason| Error::SolverFailed {
            step: self.steps,
            time: self.time,
            solver: self.solver.name(),
            reason,
        })?;
        let residual = self.ppe.relative_residual();
        // NaN residuals fail too.
        if residual.is_nan() || residual > 10.0 * self.params.tolerance {
            return Err(Error::PressureNotConverged {
                step: self.steps,
                time: self.time,
                solver: self.solver.name(),
                iterations,
                residual,
                tolerance: self.params.tolerance,
            });
        }
        let limit = self.params.cavitation_pressure;
        let mut cavitating = 0;
        for (i, p) in pressure.iter_mut().enumerate() {
            let u = self.ppe.unknown[i];
            *p = if u == DIRICHLET {
                0.0
            } else if self.ppe.solution[u] < limit {
                cavitating += 1;
                limit
            } else {
                self.ppe.solution[u]
            };
        }
        Ok((iterations, residual, cavitating))
    }

    /// Bins every boundary's particles (once per step: boundaries are at their end-of-step
    /// positions for the whole step), unless they are where they were binned last.
    fn bin_boundaries(&mut self, boundaries: &[Boundary<'_, D>]) -> Result<()> {
        for (b, w) in boundaries.iter().zip(self.walls.iter_mut()) {
            if w.binned_at != b.particles.position {
                w.grid.build(&b.particles.position)?;
                w.binned_at.clone_from(&b.particles.position);
                w.normal_at.0.clear();
            }
        }
        Ok(())
    }

    /// Fluid–fluid, fluid→boundary and boundary→fluid lists at fluid positions `x` (the
    /// boundaries binned by [`bin_boundaries`](Self::bin_boundaries)).
    fn neighbours(&mut self, x: &[Vector<D>], boundaries: &[Boundary<'_, D>]) -> Result<()> {
        self.grid.build(x)?;
        if !x.is_empty() && self.offered.at == x {
            self.list.clone_from(&self.offered.list);
            self.offered.taken += 1;
        } else {
            self.grid.neighbours_within(&mut self.list);
        }
        for (b, w) in boundaries.iter().zip(self.walls.iter_mut()) {
            // The boundary's particles query the fluid grid; the fluid's lists to the
            // boundary are their transpose (a pass over the few pairs, not a query per fluid
            // particle of a grid that is mostly empty around it).
            self.grid
                .neighbours_of(&b.particles.position, &mut w.wall_to_fluid)?;
            w.wall_to_fluid.transpose_into(&mut w.fluid_to_wall);
        }
        Ok(())
    }

    /// Free-surface flags. Primary criterion: `∇·r < threshold` over fluid and boundary
    /// particles. Second criterion, the scan region of Marrone et al. (2010): a particle with
    /// `∇·r < 0.975 D` is on the surface if, with outward normal `n = -Σ_j V_j ∇_i W_ij / |…|`
    /// and `T = r_i + h n`, no fluid or boundary particle `j` lies in the "umbrella"
    /// (`|r_j - T| < h` where `|r_ji| ≥ √2 h`; tangential distance + `|n·(r_j - T)|` `< h`
    /// where `|r_ji| < √2 h`). This catches surface particles next to walls, where the wall
    /// particles raise `∇·r` above the threshold.
    fn free_surface(
        &mut self,
        x: &[Vector<D>],
        boundaries: &[Boundary<'_, D>],
    ) -> Result<Vec<bool>> {
        let n = x.len();
        self.scalar.clear();
        self.scalar.resize(n, 0.0);
        self.grad.clear();
        self.grad.resize(n, Vector::zeros());
        let k = &self.kernel;
        let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
        operators::position_divergence(&pairs, k, &self.volume, &mut self.scalar)?;
        let vol = &self.volume;
        pairs.gather(&mut self.grad, |_, j, rij, r| {
            rij * (-vol[j] * k.grad_factor(r))
        })?;
        for (b, w) in boundaries.iter().zip(&self.walls) {
            let p = b.particles;
            let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
            pairs.gather(&mut self.scalar, |_, j, _, r| {
                -p.volume(j) * k.grad_factor(r) * r * r
            })?;
            pairs.gather(&mut self.grad, |_, j, rij, r| {
                rij * (-p.volume(j) * k.grad_factor(r))
            })?;
        }
        self.div_r.clone_from(&self.scalar);
        self.normal.clear();
        self.normal.extend(self.grad.iter().map(|g| {
            let len = g.norm();
            if len * k.h() > 1e-6 {
                g / len
            } else {
                Vector::zeros()
            }
        }));
        let threshold = self.params.free_surface_threshold;
        let candidate = 0.975 * D as f64;
        let h = k.h();
        let periodicity = &self.periodicity;
        let walls = &self.walls;
        let (div, normal, list) = (&self.scalar, &self.grad, &self.list);
        // Whether a particle at offset d = r_j - r_i lies in the umbrella of unit normal n.
        let in_cone = |n: &Vector<D>, d: Vector<D>| {
            let dn = d.dot(n);
            if d.norm_squared() >= 2.0 * h * h {
                (d - n * h).norm_squared() < h * h
            } else {
                (d - n * dn).norm() + (dn - h).abs() < h
            }
        };
        Ok((0..n)
            .into_par_iter()
            .map(|i| {
                if div[i] < threshold {
                    return true;
                }
                let len = normal[i].norm();
                if div[i] >= candidate || len * h < 1e-6 {
                    return false;
                }
                let nrm = normal[i] / len;
                let fluid_blocks = list
                    .neighbours(i)
                    .iter()
                    .any(|&j| in_cone(&nrm, -periodicity.displacement(&x[i], &x[j as usize])));
                let wall_blocks = || {
                    boundaries.iter().zip(walls).any(|(b, w)| {
                        w.fluid_to_wall.neighbours(i).iter().any(|&j| {
                            in_cone(
                                &nrm,
                                -periodicity.displacement(&x[i], &b.particles.position[j as usize]),
                            )
                        })
                    })
                };
                !(fluid_blocks || wall_blocks())
            })
            .collect())
    }

    /// Kernel-gradient correction matrices `L_i` at `x` over fluid and boundary particles.
    fn correction_matrices(
        &mut self,
        x: &[Vector<D>],
        boundaries: &[Boundary<'_, D>],
    ) -> Result<()> {
        let k = &self.kernel;
        self.correction.clear();
        self.correction.resize(x.len(), Matrix::zeros());
        let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
        operators::correction_moment(&pairs, k, &self.volume, &mut self.correction)?;
        for (b, w) in boundaries.iter().zip(&self.walls) {
            let p = b.particles;
            let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
            let mut vol = Vec::with_capacity(p.len());
            p.volumes_into(&mut vol);
            operators::correction_moment(&pairs, k, &vol, &mut self.correction)?;
        }
        operators::invert_correction(&mut self.correction, self.params.correction_min_eigenvalue);
        Ok(())
    }

    /// Source term, matrix and right-hand side of the PPE at `x` (= r*).
    fn assemble(
        &mut self,
        x: &[Vector<D>],
        boundaries: &[Boundary<'_, D>],
        dirichlet: &[bool],
        dt: f64,
        mass: &[f64],
    ) -> Result<()> {
        let rho0 = self.params.rest_density;
        let g = self.params.gravity;
        let eps2 = (self.params.epsilon * self.kernel.h()).powi(2);
        // Source s_i (PHYSICS.md §2): divergence of u* over the fluid, and/or density deficit.
        let n = x.len();
        let alpha_di = self.params.source.density_weight();
        let alpha_df = 1.0 - alpha_di;
        if alpha_df > 0.0 {
            self.source_divergence(x, boundaries, dt)?;
            for s in self.scalar.iter_mut() {
                *s *= alpha_df / dt;
            }
        } else {
            self.scalar.clear();
            self.scalar.resize(n, 0.0);
        }
        let k = &self.kernel;
        let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
        if alpha_di > 0.0 {
            let mut rho = vec![0.0; n];
            operators::add_self_density(k, mass, &mut rho)?;
            operators::summation_density(&pairs, k, mass, &mut rho)?;
            for (b, w) in boundaries.iter().zip(&self.walls) {
                let p = b.particles;
                let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
                operators::summation_density(&pairs, k, &p.mass, &mut rho)?;
            }
            for (s, r) in self.scalar.iter_mut().zip(&rho) {
                *s += alpha_di * (rho0 - r) / (rho0 * dt * dt);
            }
        }

        // Right-hand side b_i = -s_i minus the Neumann wall terms, for every fluid particle.
        let coefficient = |mi: f64, mj: f64, rhoj: f64, r: f64| {
            4.0 * (mi + mj) / (rho0 + rhoj).powi(2) * (-k.grad_factor(r) * r * r) / (r * r + eps2)
        };
        self.scalar.iter_mut().for_each(|s| *s = -*s);
        for (b, w) in boundaries.iter().zip(&self.walls) {
            let p = b.particles;
            let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
            pairs.gather(&mut self.scalar, |i, j, rij, r| {
                let a = b.acceleration.map_or(Vector::zeros(), |a| a[j]);
                -coefficient(mass[i], p.mass[j], p.density[j], r) * rho0 * (g - a).dot(rij)
            })?;
        }
        // Consistency correction: for a linear field Σ_j c_ij (P_i - P_j) = -m_i·∇P with
        // m_i = Σ_j c_ij (r_j - r_i), non-zero where the support is truncated (free surface).
        // Adding m_i·ρ₀(g - ā), with ā the fluid's mass-mean acceleration of the last step,
        // makes the operator exact there for the hydrostatic pressure of the fluid's mean
        // motion (a heaving tank), without breaking the matrix's symmetry. Wall neighbours
        // count in m_i: their Neumann terms are linear extensions too. (With each particle's
        // last ∇P in place of ρ₀(g - ā) the correction is an explicit feedback of the
        // pressure on itself: it fed energy into the dam break at the surge front, 20 across
        // blew up at T = 2.35.)
        if self.params.laplacian_correction {
            let mut m = vec![Vector::<D>::zeros(); n];
            pairs.gather(&mut m, |i, j, rij, r| {
                -rij * coefficient(mass[i], mass[j], rho0, r)
            })?;
            for (b, w) in boundaries.iter().zip(&self.walls) {
                let p = b.particles;
                let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
                pairs.gather(&mut m, |i, j, rij, r| {
                    -rij * coefficient(mass[i], p.mass[j], p.density[j], r)
                })?;
            }
            let hydrostatic = (g - self.mean_accel) * rho0;
            for (b, m) in self.scalar.iter_mut().zip(&m) {
                *b -= m.dot(&hydrostatic);
            }
        }
        // Groups of particles without Dirichlet contact are pinned with a compatible b.
        let mut dirichlet = dirichlet.to_vec();
        self.ppe
            .pin_floating_groups(&self.list, &mut dirichlet, &mut self.scalar);
        self.ppe.number_unknowns(&dirichlet);
        self.ppe.rhs.clear();
        self.ppe
            .rhs
            .extend(self.ppe.particle.iter().map(|&i| self.scalar[i]));
        let (list, periodicity) = (&self.list, &self.periodicity);
        self.ppe.assemble(list, |i, j| {
            let r = periodicity.displacement(&x[i], &x[j]).norm();
            coefficient(mass[i], mass[j], rho0, r)
        });
        Ok(())
    }

    /// The divergence of `u*` for the PPE source, into `self.scalar`, in the chosen
    /// [`Divergence`] form. Walls enter with `u*_w = u_w + Δt (g - a_w)` (the velocity a fluid
    /// particle moving with the wall has after the predictor: zero divergence for fluid at
    /// rest relative to the wall), normal component only along the wall normal seen from the
    /// fluid particle, `n_i = -Σ_w V_w ∇_i W_iw / |…|`: the wall is impermeable, and fluid
    /// sliding along it has no divergence. (With the full relative velocity the correction
    /// matrix turned the slip into a source that changes as fluid rows pass over wall rows:
    /// a 0.1 m layer sliding at 2 m/s over a floor grew its vertical speeds from 1.1e-2 to
    /// 1.5e-2 m/s within 0.4 s; tests/it/stability.rs.)
    fn source_divergence(
        &mut self,
        x: &[Vector<D>],
        boundaries: &[Boundary<'_, D>],
        dt: f64,
    ) -> Result<()> {
        let n = x.len();
        let k = &self.kernel;
        let g = self.params.gravity;
        let (vol, u, corr) = (&self.volume, &self.u_star, &self.correction);
        let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
        let normal = &mut self.wall_normal;
        normal.clear();
        normal.resize(n, Vector::zeros());
        for (b, w) in boundaries.iter().zip(&self.walls) {
            let p = b.particles;
            let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
            pairs.gather(normal, |_, j, rij, r| {
                rij * (-p.volume(j) * k.grad_factor(r))
            })?;
        }
        normal.iter_mut().for_each(|v| {
            let len = v.norm();
            if len > 0.0 {
                *v /= len;
            }
        });
        let normal = &self.wall_normal;
        // The local mean the stable form takes the divergence of the velocity relative to.
        let mean = match self.params.divergence {
            Divergence::Corrected => None,
            Divergence::Stable => {
                // Shepard mean ū_i = Σ_j V_j W_ij u*_j / Σ_j V_j W_ij, self included.
                let w0 = k.w(0.0);
                let mut weighted = vec![Vector::<D>::zeros(); n];
                let mut weight = vec![0.0; n];
                pairs.gather(&mut weighted, |_, j, _, r| u[j] * (vol[j] * k.w(r)))?;
                pairs.gather(&mut weight, |_, j, _, r| vol[j] * k.w(r))?;
                let mean: Vec<Vector<D>> = (0..n)
                    .map(|i| (weighted[i] + u[i] * (vol[i] * w0)) / (weight[i] + vol[i] * w0))
                    .collect();
                Some(mean)
            }
        };
        let div = &mut self.scalar;
        div.clear();
        div.resize(n, 0.0);
        match &mean {
            // tr(L_i Σ_j V_j (u*_j - u*_i) ⊗ ∇_i W_ij) = Σ_j V_j (u*_j - u*_i)·L_i ∇_i W_ij.
            None => pairs.gather(div, |i, j, rij, r| {
                (corr[i] * (u[j] - u[i])).dot(rij) * (vol[j] * k.grad_factor(r))
            })?,
            // Σ_j V_j [L_j (u*_j - ū_i) + L_i (u*_i - ū_i)]·∇_i W_ij.
            Some(mean) => pairs.gather(div, |i, j, rij, r| {
                let du = corr[j] * (u[j] - mean[i]) + corr[i] * (u[i] - mean[i]);
                du.dot(rij) * (vol[j] * k.grad_factor(r))
            })?,
        }
        for (b, w) in boundaries.iter().zip(&self.walls) {
            let p = b.particles;
            let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
            pairs.gather(div, |i, j, rij, r| {
                let a = b.acceleration.map_or(Vector::zeros(), |a| a[j]);
                let uw = p.velocity[j] + (g - a) * dt;
                let reference = mean.as_ref().map_or(u[i], |m| m[i]);
                let approach = normal[i] * normal[i].dot(&(uw - reference));
                (corr[i] * approach).dot(rij) * (p.volume(j) * k.grad_factor(r))
            })?;
        }
        Ok(())
    }

    /// `∇P` of every fluid particle at `x` into `self.grad`, boundaries through the local
    /// Neumann pressure `P_w = P_i + ρ₀ (g - a_w)·(r_w - r_i)`.
    fn pressure_gradient(
        &mut self,
        x: &[Vector<D>],
        boundaries: &[Boundary<'_, D>],
        p: &[f64],
        mass: &[f64],
    ) -> Result<()> {
        let n = x.len();
        let rho0 = self.params.rest_density;
        let g = self.params.gravity;
        let k = &self.kernel;
        self.grad.clear();
        self.grad.resize(n, Vector::zeros());
        let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
        // Pressure step to a wall particle from the local Neumann condition: P_w - P_i.
        let wall_dp = |b: &Boundary<'_, D>, j: usize, rij: &Vector<D>| {
            let a = b.acceleration.map_or(Vector::zeros(), |a| a[j]);
            -rho0 * (g - a).dot(rij)
        };
        match self.params.gradient {
            PressureGradient::Corrected => {
                operators::gradient(&pairs, k, &self.volume, p, p, &mut self.grad)?;
                for (b, w) in boundaries.iter().zip(&self.walls) {
                    let wp = b.particles;
                    let pairs = Pairs::new(x, &wp.position, &w.fluid_to_wall, &self.periodicity)?;
                    pairs.gather(&mut self.grad, |_, j, rij, r| {
                        rij * (wp.volume(j) * wall_dp(b, j, rij) * k.grad_factor(r))
                    })?;
                }
                operators::correct_gradient(&self.correction, &mut self.grad)?;
            }
            PressureGradient::Symmetric => {
                pairs.gather(&mut self.grad, |i, j, rij, r| {
                    rij * (mass[j] * (p[i] + p[j]) / rho0 * k.grad_factor(r))
                })?;
                for (b, w) in boundaries.iter().zip(&self.walls) {
                    let wp = b.particles;
                    let pairs = Pairs::new(x, &wp.position, &w.fluid_to_wall, &self.periodicity)?;
                    pairs.gather(&mut self.grad, |i, j, rij, r| {
                        let pw = p[i] + wall_dp(b, j, rij);
                        rij * (wp.mass[j] * (p[i] + pw) / rho0 * k.grad_factor(r))
                    })?;
                }
            }
        }
        Ok(())
    }

    /// Fickian particle shifting with free-surface correction and first-order velocity
    /// correction (see [`Shifting`](crate::Shifting)), on the neighbour lists of `r*`.
    fn shift(
        &mut self,
        fluid: &mut Fluid<D>,
        boundaries: &[Boundary<'_, D>],
        dt: f64,
        shifting: crate::Shifting,
    ) -> Result<()> {
        self.boundary_normals(boundaries)?;
        let n = fluid.particles.len();
        let k = &self.kernel;
        let h = k.h();
        let x = &fluid.particles.position;
        let u = &fluid.particles.velocity;
        let dx = self
            .volume
            .first()
            .map_or(h / 1.3, |v| v.powf(1.0 / D as f64));
        let w_dx = k.w(dx);
        let weight = |r: f64| 1.0 + 0.2 * (k.w(r) / w_dx).powi(4);
        // ∇C over fluid and boundaries, and the velocity gradient of the fluid alone for the
        // correction (see `Shifting`).
        let mut grad_c = vec![Vector::<D>::zeros(); n];
        let mut grad_u = vec![Matrix::<D>::zeros(); n];
        let vol = &self.volume;
        let pairs = Pairs::new(x, x, &self.list, &self.periodicity)?;
        pairs.gather(&mut grad_c, |_, j, rij, r| {
            rij * (vol[j] * weight(r) * k.grad_factor(r))
        })?;
        operators::vector_gradient(&pairs, k, vol, u, u, &mut grad_u)?;
        for (b, w) in boundaries.iter().zip(&self.walls) {
            let p = b.particles;
            let pairs = Pairs::new(x, &p.position, &w.fluid_to_wall, &self.periodicity)?;
            pairs.gather(&mut grad_c, |_, j, rij, r| {
                rij * (p.volume(j) * weight(r) * k.grad_factor(r))
            })?;
        }
        operators::correct_vector_gradient(&self.correction, &mut grad_u)?;
        let limit = shifting.max_shift * h;
        let periodicity = self.periodicity;
        let (fs, normal, list) = (&fluid.free_surface, &self.normal, &self.list);
        let walls = &self.walls;
        let shifts: Vec<Vector<D>> = (0..n)
            .into_par_iter()
            .map(|i| {
                // On and next to a free surface, move only along it (Lind et al. 2012), with
                // the weaker surface coefficient (see `Shifting`).
                let near_surface = fs[i] || list.neighbours(i).iter().any(|&j| fs[j as usize]);
                let c = if near_surface {
                    shifting.surface_coefficient
                } else {
                    shifting.coefficient
                };
                let mut dr = grad_c[i] * (-c * h * u[i].norm() * dt);
                if near_surface {
                    let nrm = normal[i];
                    dr -= nrm * nrm.dot(&dr);
                }
                contact::no_shift_towards(walls, boundaries, &periodicity, i, &x[i], &mut dr);
                let len = dr.norm();
                if len > limit {
                    dr *= limit / len;
                }
                dr
            })
            .collect();
        // First-order velocity correction, kept within the neighbours' range.
        let corrected: Vec<Vector<D>> = (0..n)
            .into_par_iter()
            .map(|i| {
                let mut v = u[i] + grad_u[i] * shifts[i];
                for c in 0..D {
                    let (lo, hi) = list
                        .neighbours(i)
                        .iter()
                        .map(|&j| u[j as usize][c])
                        .fold((u[i][c], u[i][c]), |(lo, hi), x| (lo.min(x), hi.max(x)));
                    v[c] = v[c].clamp(lo, hi);
                }
                v
            })
            .collect();
        for i in 0..n {
            let dr = shifts[i];
            fluid.particles.velocity[i] = corrected[i];
            fluid.particles.position[i] = periodicity.wrap(&(fluid.particles.position[i] + dr));
        }
        Ok(())
    }

    /// Boundary pressures extrapolated from the fluid (Adami et al. 2012):
    /// `P_w = (Σ_f P_f W_wf + ρ₀ (g - a_w)·Σ_f r_wf W_wf) / Σ_f W_wf`, 0 without fluid around.
    fn boundary_pressures(
        &self,
        x: &[Vector<D>],
        boundaries: &mut [Boundary<'_, D>],
        p: &[f64],
    ) -> Result<()> {
        let rho0 = self.params.rest_density;
        let g = self.params.gravity;
        let (kernel, periodicity) = (&self.kernel, &self.periodicity);
        for (b, w) in boundaries.iter_mut().zip(&self.walls) {
            let wp = b.particles;
            let accel = b.acceleration;
            let list = &w.wall_to_fluid;
            b.pressure.par_iter_mut().enumerate().for_each(|(j, pw)| {
                let a = accel.map_or(Vector::zeros(), |a| a[j]);
                let (mut num, mut den) = (0.0, 0.0);
                for &f in list.neighbours(j) {
                    let f = f as usize;
                    let rwf = periodicity.displacement(&wp.position[j], &x[f]);
                    let wgt = kernel.w(rwf.norm());
                    num += wgt * (p[f] + rho0 * (g - a).dot(&rwf));
                    den += wgt;
                }
                *pw = if den > 0.0 { num / den } else { 0.0 };
            });
        }
        Ok(())
    }

    /// NaN/Inf and domain checks on the new state.
    fn check(&self, fluid: &Fluid<D>) -> Result<()> {
        let bad = |what: &'static str, v: &[Vector<D>]| {
            v.iter()
                .position(|x| !x.iter().all(|c| c.is_finite()))
                .map(|i| Error::NonFinite {
                    step: self.steps,
                    time: self.time,
                    what,
                    particle: i,
                    value: v[i].iter().copied().collect(),
                })
        };
        if let Some(e) = bad("velocity", &fluid.particles.velocity) {
            return Err(e);
        }
        if let Some(e) = bad("position", &fluid.particles.position) {
            return Err(e);
        }
        let limit = self.params.max_speed;
        if let Some(i) = fluid
            .particles
            .velocity
            .iter()
            .position(|u| u.norm() > limit)
        {
            return Err(Error::Unstable {
                step: self.steps,
                time: self.time,
                particle: i,
                speed: fluid.particles.velocity[i].norm(),
                limit,
            });
        }
        if let Some((lo, hi)) = &self.params.domain {
            if let Some(i) = fluid
                .particles
                .position
                .iter()
                .position(|x| (0..D).any(|k| x[k] < lo[k] || x[k] > hi[k]))
            {
                return Err(Error::Escaped {
                    step: self.steps,
                    time: self.time,
                    particle: i,
                    position: fluid.particles.position[i].iter().copied().collect(),
                });
            }
        }
        Ok(())
    }
}

mod contact;
mod state;
pub use state::IsphState;
