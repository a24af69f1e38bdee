//! Fluid particles against boundary particles: the boundaries' normals, a fluid particle's
//! nearest boundary particle, the no-penetration safeguard
//! ([`FluidParams::no_penetration`](crate::FluidParams::no_penetration)) and the wall
//! condition of particle shifting.

use super::{Boundary, BoundaryLists, Fluid, Isph};
use crate::{Error, Result};
use floe_kernel::operators::Pairs;
use floe_kernel::{Kernel, Periodicity, Vector};
use rayon::prelude::*;

/// The most passes of the no-penetration safeguard in one call
/// ([`Isph::keep_out_of_boundaries`]): a second pass pushes water that the first pushed out
/// of one body out of another beside it. More passes help no squeeze for certain: water
/// between a plate and a wall less than a spacing apart has no position half a spacing
/// from both, and eight passes and two met such squeezes at different steps of the
/// (chaotic) sloshing tank (`crates/coupling/tests/it/sloshing.rs`); [`out_of_a_squeeze`]
/// moves such water out of the gap after the passes.
const SAFEGUARD_PASSES: usize = 2;

/// Particle shifting moves no fluid particle closer than this many spacings to a boundary
/// particle towards it, along the boundary's normal (0.5: the closest the no-penetration
/// safeguard lets fluid come; 1: the spacing of a lattice at rest). So close, the shift's
/// `∇C` is unreliable: the boundary particle's pull on it weakens as the fluid particle comes
/// within the kernel gradient's peak (`2h/3` for the cubic spline), so that water pressed
/// against a wall was shifted further in, held there at half a spacing by the safeguard,
/// and given an extrapolated velocity by the shift's velocity correction at every step (see
/// `Shifting`).
const WALL_SHIFT_DISTANCE: f64 = 0.75;

/// A fluid particle closer to a boundary particle than that particle's spacing
/// `Δx = V^(1/D)`, with the nearest such particle over all boundaries.
#[derive(Debug, Clone, Copy)]
struct Contact<const D: usize> {
    /// The boundary particle's unit normal, out of the boundary (never zero).
    pub normal: Vector<D>,
    /// How far the fluid particle is in front of the boundary particle along `normal`.
    pub depth: f64,
    /// The boundary particle's spacing `Δx`.
    pub spacing: f64,
    /// The boundary particle's velocity.
    pub velocity: Vector<D>,
}

/// The [`Contact`] of fluid particle `i`, now at `x`, with the nearest boundary particle
/// among its neighbour lists of the step, if that one is closer than its spacing and has a
/// normal (see [`Isph::boundary_normals`], which also caches the spacings used here).
fn contact<const D: usize>(
    walls: &[BoundaryLists<D>],
    boundaries: &[Boundary<'_, D>],
    periodicity: &Periodicity<D>,
    i: usize,
    x: &Vector<D>,
) -> Option<Contact<D>> {
    let mut best: Option<(usize, usize, Vector<D>)> = None;
    for (s, (b, w)) in boundaries.iter().zip(walls).enumerate() {
        let p = b.particles;
        for &j in w.fluid_to_wall.neighbours(i) {
            let j = j as usize;
            let d = periodicity.displacement(x, &p.position[j]);
            if best.is_none_or(|(_, _, e)| d.norm_squared() < e.norm_squared()) {
                best = Some((s, j, d));
            }
        }
    }
    let (s, j, d) = best?;
    let p = boundaries[s].particles;
    let spacing = walls[s].spacing[j];
    let normal = walls[s].normal[j];
    if d.norm() >= spacing || normal == Vector::<D>::zeros() {
        return None;
    }
    Some(Contact {
        normal,
        depth: d.dot(&normal),
        spacing,
        velocity: p.velocity[j],
    })
}

/// Takes out of a shift `dr` of fluid particle `i`, now at `x`, each component towards a
/// boundary particle closer than [`WALL_SHIFT_DISTANCE`] of its spacings (among the
/// particle's neighbour lists of the step), along that boundary particle's normal: squeezed
/// between two bodies, it can only be shifted out along the gap.
pub(super) fn no_shift_towards<const D: usize>(
    walls: &[BoundaryLists<D>],
    boundaries: &[Boundary<'_, D>],
    periodicity: &Periodicity<D>,
    i: usize,
    x: &Vector<D>,
    dr: &mut Vector<D>,
) {
    let reach = WALL_SHIFT_DISTANCE;
    for (b, w) in boundaries.iter().zip(walls) {
        let p = b.particles;
        for &j in w.fluid_to_wall.neighbours(i) {
            let j = j as usize;
            let d = periodicity.displacement(x, &p.position[j]);
            let normal = w.normal[j];
            if d.norm_squared() >= (reach * reach) * p.volume(j).powf(2.0 / D as f64) {
                continue;
            }
            let towards = dr.dot(&normal);
            if towards < 0.0 {
                *dr -= normal * towards;
            }
        }
    }
}

/// Fluid particle `i`, placed at `x`, against the boundary particles in its lists.
#[derive(Debug, Clone, Copy)]
struct Clearance {
    /// The smallest distance to a boundary particle over half that particle's spacing
    /// (below 1: closer than the safeguard allows).
    distance: f64,
    /// The spacing of the boundary particle that sets `distance`.
    spacing: f64,
    /// Whether `x` is in front of (or level with) every boundary particle closer than its
    /// spacing, along that particle's normal: outside every body, not between its particles.
    outside: bool,
}

/// The [`Clearance`] of fluid particle `i` placed at `x`.
fn clearance<const D: usize>(
    walls: &[BoundaryLists<D>],
    boundaries: &[Boundary<'_, D>],
    periodicity: &Periodicity<D>,
    i: usize,
    x: &Vector<D>,
) -> Clearance {
    let mut c = Clearance {
        distance: f64::INFINITY,
        spacing: 0.0,
        outside: true,
    };
    for (b, w) in boundaries.iter().zip(walls) {
        let p = b.particles;
        for &j in w.fluid_to_wall.neighbours(i) {
            let j = j as usize;
            let spacing = w.spacing[j];
            let d = periodicity.displacement(x, &p.position[j]);
            let r = d.norm();
            if r < spacing && d.dot(&w.normal[j]) < 0.0 {
                c.outside = false;
            }
            if r / (0.5 * spacing) < c.distance {
                c.distance = r / (0.5 * spacing);
                c.spacing = spacing;
            }
        }
    }
    c
}

/// The offsets `k Δx/4` (`k` an integer vector, not zero) with `|k| Δx/4 + Δx/2 ≤ reach`,
/// nearest first.
fn squeeze_offsets<const D: usize>(spacing: f64, reach: f64) -> Vec<Vector<D>> {
    let quarter = 0.25 * spacing;
    let m = ((reach - 0.5 * spacing) / quarter).floor().max(0.0) as i64;
    let side = (2 * m + 1) as usize;
    let mut offsets: Vec<Vector<D>> = (0..side.pow(D as u32))
        .map(|mut index| {
            let mut k = Vector::<D>::zeros();
            for a in 0..D {
                k[a] = (index % side) as f64 - m as f64;
                index /= side;
            }
            k
        })
        .filter(|k| *k != Vector::<D>::zeros() && k.norm() <= m as f64)
        .collect();
    offsets.sort_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()));
    offsets.into_iter().map(|k| k * quarter).collect()
}

/// Moves fluid particle `i`, at `x`, that the safeguard's passes left closer than half a
/// spacing to a boundary particle — water squeezed between two bodies less than a spacing
/// apart, which no position along either normal keeps half a spacing from both — to the
/// nearest of `x + k Δx/4` ([`squeeze_offsets`]) that is half a spacing from every boundary
/// particle in its lists and outside every body ([`Clearance::outside`]); if none is (a gap
/// longer than the search), to the one of them outside every body farthest from its
/// nearest boundary particle, where that is farther than `x`. With `reach` the lists'
/// radius (the kernel's support) every boundary particle within half a spacing of a
/// candidate is in the lists. True if it moved.
fn out_of_a_squeeze<const D: usize>(
    walls: &[BoundaryLists<D>],
    boundaries: &[Boundary<'_, D>],
    periodicity: &Periodicity<D>,
    reach: f64,
    i: usize,
    x: &mut Vector<D>,
) -> bool {
    let here = clearance(walls, boundaries, periodicity, i, x);
    if here.distance >= 1.0 - 1e-9 {
        return false;
    }
    let mut best: Option<(f64, Vector<D>)> = None;
    for offset in squeeze_offsets::<D>(here.spacing, reach) {
        let y = *x + offset;
        let c = clearance(walls, boundaries, periodicity, i, &y);
        if !c.outside {
            continue;
        }
        if c.distance >= 1.0 {
            *x = y;
            return true;
        }
        if c.distance > best.map_or(here.distance, |b| b.0) {
            best = Some((c.distance, y));
        }
    }
    best.map(|(_, y)| *x = y).is_some()
}

impl<K: Kernel<D>, const D: usize> Isph<K, D> {
    /// Each boundary particle's unit normal `n_w = -Σ V ∇W / |…|` over the boundary's own
    /// particles, at its current position (zero where the sum vanishes); kept while the
    /// boundary has neither moved nor changed its volumes.
    pub(super) fn boundary_normals(&mut self, boundaries: &[Boundary<'_, D>]) -> Result<()> {
        let k = &self.kernel;
        let periodicity = self.periodicity;
        for (b, w) in boundaries.iter().zip(self.walls.iter_mut()) {
            let p = b.particles;
            let (at, volumes) = &w.normal_at;
            if *at == p.position
                && volumes.len() == p.len()
                && volumes.iter().enumerate().all(|(j, &v)| v == p.volume(j))
            {
                continue;
            }
            w.grid.neighbours_within(&mut w.within);
            w.normal.clear();
            w.normal.resize(p.len(), Vector::zeros());
            let pairs = Pairs::new(&p.position, &p.position, &w.within, &periodicity)?;
            pairs.gather(&mut w.normal, |_, j, rij, r| {
                rij * (-p.volume(j) * k.grad_factor(r))
            })?;
            for n in w.normal.iter_mut() {
                let len = n.norm();
                *n = if len > 0.0 { *n / len } else { Vector::zeros() };
            }
            w.normal_at.0.clone_from(&p.position);
            p.volumes_into(&mut w.normal_at.1);
            w.spacing.clear();
            w.spacing
                .extend(w.normal_at.1.iter().map(|v| v.powf(1.0 / D as f64)));
        }
        Ok(())
    }

    /// Keeps fluid particles out of boundaries: a fluid particle in [`Contact`] with a
    /// boundary particle (closer than its spacing `Δx`; the nearest one over all boundaries
    /// decides) loses the velocity component with which it approaches it along the
    /// boundary's normal, and is moved back to half a spacing in front of the boundary
    /// particle if it has passed that plane (the boundary's surface). Passes until none
    /// moves, at most [`SAFEGUARD_PASSES`]: a particle pushed out of one boundary towards
    /// another (water between a floe and a wall) is pushed out of that one too where the gap
    /// leaves room; a particle still closer than half a spacing to a boundary particle after
    /// them is squeezed between two and moved out of the gap ([`out_of_a_squeeze`]). A
    /// safeguard for particles the pressure cannot hold back — free-surface (Dirichlet)
    /// particles sliding along a floor at a surge front; inactive for fluid at rest.
    /// Returns how many particles were moved out of a gap.
    ///
    /// With `velocities` false only positions are corrected (see
    /// [`push_out_of_moved_boundaries`](Self::push_out_of_moved_boundaries)).
    pub(super) fn keep_out_of_boundaries(
        &mut self,
        fluid: &mut Fluid<D>,
        boundaries: &[Boundary<'_, D>],
        velocities: bool,
    ) -> Result<usize> {
        self.boundary_normals(boundaries)?;
        let (walls, periodicity) = (&self.walls, &self.periodicity);
        let reach = self.kernel.support_radius();
        for _pass in 0..SAFEGUARD_PASSES {
            let moved = fluid
                .particles
                .position
                .par_iter_mut()
                .zip(fluid.particles.velocity.par_iter_mut())
                .enumerate()
                .map(|(i, (x, u))| {
                    let Some(c) = contact(walls, boundaries, periodicity, i, x) else {
                        return 0_usize;
                    };
                    let vn = (*u - c.velocity).dot(&c.normal);
                    if velocities && vn < 0.0 {
                        *u -= c.normal * vn;
                    }
                    if c.depth < 0.5 * c.spacing {
                        *x += c.normal * (0.5 * c.spacing - c.depth);
                        return 1;
                    }
                    0
                })
                .sum::<usize>();
            if moved == 0 {
                break;
            }
        }
        let squeezed = fluid
            .particles
            .position
            .par_iter_mut()
            .enumerate()
            .map(|(i, x)| {
                usize::from(out_of_a_squeeze(
                    walls,
                    boundaries,
                    periodicity,
                    reach,
                    i,
                    x,
                ))
            })
            .sum::<usize>();
        Ok(squeezed)
    }

    /// Moves fluid particles back out of boundaries that moved after the last
    /// [`step`](Self::step): a fluid particle within `Δx` of its nearest boundary particle
    /// (over all boundaries, among the last step's neighbour lists) and less than half a
    /// spacing in front of it along the boundary's normal is moved back to half a spacing,
    /// in two passes; velocities are left to the next pressure solve. For structures that
    /// advance after the fluid (the coupling's step 4), called with them at their
    /// end-of-step positions: the step's own no-penetration safeguard
    /// ([`FluidParams::no_penetration`](crate::FluidParams::no_penetration)) saw them where
    /// they were at its start. The last step's lists reach the kernel's support, so they hold
    /// every boundary particle within `Δx` while fluid and boundary moved less than the
    /// support less `Δx` relative to each other over the step (the step's Courant limit keeps
    /// them far below).
    ///
    /// ```
    /// use floe_isph::{Boundary, ConjugateGradient, cases::tank_at_rest};
    ///
    /// let (mut isph, mut fluid, mut walls) =
    ///     tank_at_rest::<2>(0.1, 0.05, 5, Box::new(ConjugateGradient::default())).unwrap();
    /// let dx = 0.01;
    /// let mut pressure = vec![0.0; walls.len()];
    /// let dt = isph.stable_dt(&fluid);
    /// let mut b = [Boundary { particles: &walls, acceleration: None, pressure: &mut pressure }];
    /// isph.step(&mut fluid, &mut b, dt).unwrap();
    /// // The tank rises by 0.6 Δx after the step: its floor overruns the lowest water.
    /// for x in &mut walls.position {
    ///     x[1] += 0.6 * dx;
    /// }
    /// let closest = |fluid: &floe_isph::Fluid<2>| {
    ///     fluid.particles.position.iter()
    ///         .flat_map(|x| walls.position.iter().map(move |w| (x - w).norm()))
    ///         .fold(f64::INFINITY, f64::min)
    /// };
    /// assert!(closest(&fluid) < 0.45 * dx);
    /// let b = [Boundary { particles: &walls, acceleration: None, pressure: &mut pressure }];
    /// // Pushed up along the floor's normal: none squeezed between two boundaries.
    /// assert_eq!(isph.push_out_of_moved_boundaries(&mut fluid, &b).unwrap(), 0);
    /// assert!(closest(&fluid) >= 0.5 * dx * (1.0 - 1e-12), "{}", closest(&fluid));
    /// // Sets other than the last step's are refused.
    /// assert!(isph.push_out_of_moved_boundaries(&mut fluid, &[]).is_err());
    /// ```
    ///
    /// Returns how many fluid particles were squeezed between two boundaries less than a
    /// spacing apart and moved out of the gap between them instead (see
    /// [`StepReport::squeezed`](crate::StepReport::squeezed)).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] if `boundaries` or `fluid` are not the sets of the last
    /// step (another number of sets or of particles); a neighbour-search error.
    pub fn push_out_of_moved_boundaries(
        &mut self,
        fluid: &mut Fluid<D>,
        boundaries: &[Boundary<'_, D>],
    ) -> Result<usize> {
        let n = fluid.particles.len();
        let same = boundaries.len() == self.walls.len()
            && boundaries.iter().zip(&self.walls).all(|(b, w)| {
                w.fluid_to_wall.len() == n && w.wall_to_fluid.len() == b.particles.len()
            });
        if !same {
            return Err(Error::InvalidParameter {
                name: "boundaries",
                value: boundaries.len() as f64,
                rule: "must be the fluid and boundary sets of the last step, with as many particles",
            });
        }
        self.keep_out_of_boundaries(fluid, boundaries, false)
    }
}
