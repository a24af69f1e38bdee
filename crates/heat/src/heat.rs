//! The heat solver: conduction across several particle sets, explicit and implicit
//! enthalpy updates, melting reports.

use crate::set::Neumaier;
use crate::{
    ConductivityMean, Error, HeatParams, ImplicitParams, ImplicitSolver, Integrator, Laplacian,
    Result, ThermalBoundary, ThermalSet,
};
use faer::linalg::solvers::Solve;
use faer::sparse::linalg::solvers::{Llt, SymbolicLlt};
use faer::sparse::{SparseColMatRef, SymbolicSparseColMatRef};
use faer::{MatMut, Side};
use floe_kernel::sparse::{Pcg, SymmetricCsr};
use floe_kernel::{CellGrid, Kernel, NeighbourList, Periodicity};
use rayon::prelude::*;
use std::ops::AddAssign;
use std::time::Instant;

/// A particle of one of the sets handed to the solver.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ParticleRef {
    /// Index of the set in the slice of [`ThermalSet`]s.
    pub set: usize,
    /// Index of the particle in its set.
    pub particle: usize,
}

/// What one [`Heat::step`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The explicit stability limit `C ρ c h²/k` over the conducting particles (s), reported
    /// for both integrators (`f64::INFINITY` without conducting neighbours).
    pub dt_limit: f64,
    /// The particle that sets `dt_limit`, if any.
    pub limiting_particle: Option<ParticleRef>,
    /// Explicit sub-steps taken (1 for the implicit integrator).
    pub substeps: usize,
    /// Implicit: Newton iterations of the backward-Euler step; explicit: 0.
    pub iterations: usize,
    /// Implicit: linear-solver iterations summed over the Newton iterations (1 per direct
    /// solve).
    pub solver_iterations: usize,
    /// Implicit: `max_i |T(e_i) - T*_i|` (K) after the last Newton iteration; explicit: 0.
    pub temperature_mismatch: f64,
    /// Heat from the prescribed heat inputs over the step (J).
    pub heat_input: f64,
    /// Change of `Σ m e` over the conducting sets (J): the prescribed input plus the heat
    /// through fixed-temperature sets.
    pub energy_change: f64,
    /// Particles of melting materials with `φ ≥ 1` after the step (listed by [`Heat::melted`]).
    pub melted_particles: usize,
    /// Melted mass so far (kg): the mass recorded by [`Heat::record_converted_mass`] plus
    /// `Σ m_a min(φ_a, 1)` over the particles of melting materials still in the sets.
    pub melted_mass: f64,
    /// Wall time of the step (s).
    pub step_seconds: f64,
}

/// Per-set fields of the solver.
#[derive(Debug, Clone, Default)]
struct SetState {
    /// Temperature used by the conduction sum (°C).
    temperature: Vec<f64>,
    /// Enthalpy at the start of the step (J/kg).
    e_old: Vec<f64>,
    /// Conductivity (W/m/K).
    conductivity: Vec<f64>,
    /// Volume `m/ρ`.
    volume: Vec<f64>,
    /// Renormalisation scale `s_i` (1 for the plain Laplacian).
    scale: Vec<f64>,
    /// Slope `dT/de` of the implicit step's linearisation (0 inside a melting range).
    beta: Vec<f64>,
    /// Temperature `T(e_k)` of the implicit step's linearisation point.
    t_lin: Vec<f64>,
    /// Unknown of the implicit system.
    unknown: Vec<usize>,
}

/// Buffers of the implicit system.
#[derive(Default)]
struct Implicit {
    col_ptr: Vec<usize>,
    row_idx: Vec<usize>,
    values: Vec<f64>,
    rhs: Vec<f64>,
    solution: Vec<f64>,
    row: Vec<(usize, f64)>,
    /// Sparsity pattern of the cached symbolic factorisation.
    pattern: (Vec<usize>, Vec<usize>),
    symbolic: Option<SymbolicLlt<usize>>,
    /// The iterative solver ([`ImplicitSolver::ConjugateGradient`]) and its buffers.
    pcg: Pcg,
}

impl std::fmt::Debug for Implicit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Implicit")
            .field("unknowns", &self.rhs.len())
            .field("nonzeros", &self.values.len())
            .finish()
    }
}

/// `a += b` as `a = max(a, b)`, for gathers of a maximum.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Max(f64);

impl AddAssign for Max {
    fn add_assign(&mut self, rhs: Self) {
        self.0 = self.0.max(rhs.0);
    }
}

/// The heat solver over any mix of particle sets (fluid, ice, walls): the Cleary & Monaghan
/// (1999) conduction sum of PHYSICS.md §3 — the paper's eq. 12 (Meylan, Tran-Duc &
/// Thamwattana) with its missing `1/r` restored —
///
/// ```text
/// m_i de_i/dt = Σ_j K_ij (T_j - T_i) + Q_i,
/// K_ij = V_i V_j k̄_ij c_ij (-(1/r) dW/dr) r² / (r² + ε²)  =  K_ji ≥ 0,
/// ```
///
/// which is `ρ_i de_i/dt = Σ_j V_j k̄_ij (T_i - T_j)(r_ij·∇_i W_ij)/(r² + ε²)` multiplied by
/// `V_i`; `k̄_ij` is the [`ConductivityMean`], `c_ij = 1` for the plain [`Laplacian`] and
/// `(s_i + s_j)/2` for the renormalised one, `Q_i` the prescribed heat input. `K_ij` is
/// computed bit for bit symmetrically, so `Σ_i m_i e_i` changes only by round-off and by the
/// heat through fixed-temperature sets and prescribed inputs.
///
/// Use: [`update_neighbours`](Self::update_neighbours) whenever particles have moved, then
/// [`step`](Self::step). The solver keeps its grids, lists and buffers between steps.
#[derive(Debug)]
pub struct Heat<K: Kernel<D>, const D: usize> {
    kernel: K,
    params: HeatParams,
    periodicity: Periodicity<D>,
    grids: Vec<Option<CellGrid<D>>>,
    /// `lists[a * n + b]`: targets of set `a` to sources of set `b`.
    lists: Vec<NeighbourList>,
    /// Per pair of `lists[a * n + b]`, in list order: `(w_ij, r²)` with
    /// `w_ij = -(1/r)(dW/dr) r²/(r² + ε²)`, computed once per neighbour update.
    weights: Vec<Vec<(f64, f64)>>,
    sizes: Vec<usize>,
    roles: Vec<ThermalBoundary>,
    state: Vec<SetState>,
    rates: Vec<Vec<f64>>,
    implicit: Implicit,
    /// Scratch of the scale and limit sums (kept: no allocation once warm).
    scratch: Vec<f64>,
    scratch_max: Vec<Max>,
    melted: Vec<ParticleRef>,
    converted_mass: f64,
}

/// Pairs per parallel work item of the pair weights.
const PAIR_CHUNK: usize = 4096;

fn participates(b: ThermalBoundary) -> bool {
    b != ThermalBoundary::Adiabatic
}

/// Whether a particle with slope `beta = dT/de` is held at its temperature in the implicit
/// step (inside a melting range: `T` does not change with `e`).
fn held(beta: f64) -> bool {
    !(beta > 0.0 && beta.is_finite())
}

fn conducting(b: ThermalBoundary) -> bool {
    b == ThermalBoundary::Conducting
}

/// The pair conductance `K_ij` (W/K) from target and source values and the pair weight;
/// symmetric bit for bit under the exchange of `i` and `j`.
#[inline]
#[allow(clippy::too_many_arguments)]
fn conductance(
    mean: ConductivityMean,
    ki: f64,
    kj: f64,
    vi: f64,
    vj: f64,
    si: f64,
    sj: f64,
    w: f64,
) -> f64 {
    mean.combine(ki, kj) * (vi * vj) * (0.5 * (si + sj)) * w
}

/// The pair weight `w_ij = -(1/r)(dW/dr) r²/(r² + ε²) ≥ 0` and `r²`.
#[inline]
fn pair_weight<K: Kernel<D>, const D: usize>(kernel: &K, r: f64, eps2: f64) -> (f64, f64) {
    let r2 = r * r;
    (-kernel.grad_factor(r) * r2 / (r2 + eps2), r2)
}

impl<K: Kernel<D>, const D: usize> Heat<K, D> {
    /// A solver with `kernel`, `params` and periodic axes `periodicity`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] from [`HeatParams::validate`].
    pub fn new(kernel: K, params: HeatParams, periodicity: Periodicity<D>) -> Result<Self> {
        params.validate()?;
        Ok(Self {
            kernel,
            params,
            periodicity,
            grids: Vec::new(),
            lists: Vec::new(),
            weights: Vec::new(),
            sizes: Vec::new(),
            roles: Vec::new(),
            state: Vec::new(),
            rates: Vec::new(),
            implicit: Implicit::default(),
            scratch: Vec::new(),
            scratch_max: Vec::new(),
            melted: Vec::new(),
            converted_mass: 0.0,
        })
    }

    /// The neighbour lists of the last [`update_neighbours`](Self::update_neighbours) from
    /// the targets of set `target` to the sources of set `source` (within set `target` where
    /// the two are the same, by [`CellGrid::neighbours_within`]), of radius the kernel's
    /// support over [`periodicity`](Self::periodicity); `None` where one of the sets is
    /// adiabatic (no list) or there is no such pair of sets.
    pub fn neighbour_list(&self, target: usize, source: usize) -> Option<&NeighbourList> {
        let n = self.sizes.len();
        let listed = target < n
            && source < n
            && participates(self.roles[target])
            && participates(self.roles[source]);
        listed.then(|| &self.lists[target * n + source])
    }

    /// The periodic axes.
    pub fn periodicity(&self) -> &Periodicity<D> {
        &self.periodicity
    }

    /// The parameters.
    pub fn params(&self) -> &HeatParams {
        &self.params
    }

    /// The kernel.
    pub fn kernel(&self) -> &K {
        &self.kernel
    }

    /// Particles of melting materials that had `φ ≥ 1` after the last step, in set and
    /// index order. The heat module does not move them: the coupling does, and then reports
    /// their mass with [`record_converted_mass`](Self::record_converted_mass).
    pub fn melted(&self) -> &[ParticleRef] {
        &self.melted
    }

    /// Adds `mass` (kg) of melted particles that have left the sets to the melted-mass total.
    pub fn record_converted_mass(&mut self, mass: f64) {
        self.converted_mass += mass;
    }

    /// Rebuilds the neighbour lists between every pair of non-adiabatic sets for the
    /// current positions.
    ///
    /// # Errors
    /// Errors of the neighbour search ([`Error::Kernel`]: non-finite positions, ...).
    pub fn update_neighbours(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<()> {
        let n = sets.len();
        self.grids.resize_with(n, || None);
        self.lists.resize_with(n * n, NeighbourList::new);
        self.sizes.clear();
        self.roles.clear();
        for (b, set) in sets.iter().enumerate() {
            self.sizes.push(set.len());
            self.roles.push(set.boundary);
            if participates(set.boundary) {
                if self.grids[b].is_none() {
                    self.grids[b] = Some(CellGrid::new(
                        self.kernel.support_radius(),
                        self.periodicity,
                    )?);
                }
                if let Some(grid) = self.grids[b].as_mut() {
                    grid.build(set.position)?;
                }
            }
        }
        for a in 0..n {
            for b in a..n {
                if !(participates(sets[a].boundary) && participates(sets[b].boundary)) {
                    continue;
                }
                if a == b {
                    if let Some(grid) = self.grids[a].as_ref() {
                        grid.neighbours_within(&mut self.lists[a * n + a]);
                    }
                    continue;
                }
                // The smaller set's particles query the other's grid; the other direction is
                // the transpose (the same pairs, without a query per particle of the larger).
                let (small, large) = if sets[a].len() <= sets[b].len() {
                    (a, b)
                } else {
                    (b, a)
                };
                let Some(grid) = self.grids[large].as_ref() else {
                    continue;
                };
                let mut searched = std::mem::take(&mut self.lists[small * n + large]);
                grid.neighbours_of(sets[small].position, &mut searched)?;
                searched.transpose_into(&mut self.lists[large * n + small]);
                self.lists[small * n + large] = searched;
            }
        }
        let eps2 = (self.params.eta * self.kernel.h()).powi(2);
        self.weights.resize_with(n * n, Vec::new);
        for (a, target) in sets.iter().enumerate() {
            for (b, source) in sets.iter().enumerate() {
                let weights = &mut self.weights[a * n + b];
                weights.clear();
                if !(participates(target.boundary) && participates(source.boundary)) {
                    continue;
                }
                let list = &self.lists[a * n + b];
                let (kernel, periodicity) = (&self.kernel, &self.periodicity);
                let (offsets, indices) = (list.offsets(), list.indices());
                weights.resize(list.n_pairs(), (0.0, 0.0));
                // In parallel over fixed chunks of pairs, each starting at the target that
                // holds its first pair.
                weights
                    .par_chunks_mut(PAIR_CHUNK)
                    .enumerate()
                    .for_each(|(c, out)| {
                        let first = c * PAIR_CHUNK;
                        let mut i = offsets.partition_point(|&o| o <= first) - 1;
                        for (p, w) in (first..).zip(out.iter_mut()) {
                            while offsets[i + 1] <= p {
                                i += 1;
                            }
                            let j = indices[p] as usize;
                            let r = periodicity
                                .displacement(&target.position[i], &source.position[j])
                                .norm();
                            *w = pair_weight(kernel, r, eps2);
                        }
                    });
            }
        }
        self.state.resize_with(n, SetState::default);
        self.rates.resize_with(n, Vec::new);
        Ok(())
    }

    /// Checks the sets (sizes, masses, densities, enthalpies, heat inputs) and rebuilds the
    /// neighbour lists if the sets' sizes or roles changed since the last update.
    fn check(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<()> {
        for (s, set) in sets.iter().enumerate() {
            let n = set.len();
            let len = |what, found| {
                if found == n {
                    Ok(())
                } else {
                    Err(Error::LengthMismatch {
                        set: s,
                        what,
                        expected: n,
                        found,
                    })
                }
            };
            len("masses", set.mass.len())?;
            len("densities", set.density.len())?;
            len("enthalpies", set.enthalpy.len())?;
            if let Some(q) = set.heat_input {
                len("heat inputs", q.len())?;
            }
            if !participates(set.boundary) {
                continue;
            }
            for (what, field) in [("mass", set.mass), ("density", set.density)] {
                if let Some(i) = field.iter().position(|v| !(v.is_finite() && *v > 0.0)) {
                    return Err(Error::NonPositive {
                        set: s,
                        particle: i,
                        what,
                        value: field[i],
                    });
                }
            }
            if let Some(i) = set.enthalpy.iter().position(|e| !e.is_finite()) {
                return Err(Error::NonFinite {
                    set: s,
                    particle: i,
                    what: "enthalpy",
                    value: set.enthalpy[i],
                });
            }
            if let Some(q) = set.heat_input {
                if let Some(i) = q.iter().position(|v| !v.is_finite()) {
                    return Err(Error::NonFinite {
                        set: s,
                        particle: i,
                        what: "heat input",
                        value: q[i],
                    });
                }
            }
        }
        let stale = self.sizes.len() != sets.len()
            || sets
                .iter()
                .zip(self.sizes.iter().zip(&self.roles))
                .any(|(s, (&n, &r))| s.len() != n || s.boundary != r);
        if stale {
            self.update_neighbours(sets)?;
        }
        Ok(())
    }

    /// Temperatures and conductivities from the enthalpies of the participating sets.
    fn refresh_temperatures(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<()> {
        for (s, set) in sets.iter().enumerate() {
            if !participates(set.boundary) {
                continue;
            }
            let st = &mut self.state[s];
            st.temperature.clear();
            st.temperature
                .extend(set.enthalpy.iter().map(|&e| set.material.temperature(e)));
            st.conductivity.clear();
            st.conductivity
                .extend(set.enthalpy.iter().map(|&e| set.material.conductivity(e)));
            if let Some(i) = st.temperature.iter().position(|t| !t.is_finite()) {
                return Err(Error::NonFinite {
                    set: s,
                    particle: i,
                    what: "temperature",
                    value: st.temperature[i],
                });
            }
            if let Some(i) = st
                .conductivity
                .iter()
                .position(|k| !(k.is_finite() && *k >= 0.0))
            {
                return Err(Error::InvalidMaterial {
                    material: set.material.name().to_string(),
                    property: "conductivity",
                    value: st.conductivity[i],
                    rule: "it must be finite and >= 0",
                });
            }
        }
        Ok(())
    }

    /// Volumes, renormalisation scales, temperatures and conductivities.
    fn refresh(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<()> {
        self.refresh_temperatures(sets)?;
        for (s, set) in sets.iter().enumerate() {
            if !participates(set.boundary) {
                continue;
            }
            let st = &mut self.state[s];
            st.volume.clear();
            st.volume
                .extend(set.mass.iter().zip(set.density).map(|(m, r)| m / r));
            st.scale.clear();
            st.scale.resize(set.len(), 1.0);
        }
        if let Laplacian::Renormalised { max_scale } = self.params.laplacian {
            let n = sets.len();
            for a in 0..n {
                if !participates(sets[a].boundary) {
                    continue;
                }
                let mut trace = std::mem::take(&mut self.scratch);
                trace.clear();
                trace.resize(sets[a].len(), 0.0);
                for b in 0..n {
                    if !participates(sets[b].boundary) {
                        continue;
                    }
                    let pairs = Link::new(
                        a,
                        sets[a].len(),
                        sets[b].len(),
                        &self.lists[a * n + b],
                        &self.weights[a * n + b],
                    )?;
                    let vb = &self.state[b].volume;
                    gather(&pairs, &mut trace, |_, j, w, r2| vb[j] * w * r2);
                }
                for (s, t) in self.state[a].scale.iter_mut().zip(&trace) {
                    *s = if *t > 0.0 {
                        (D as f64 / t).clamp(1.0 / max_scale, max_scale)
                    } else {
                        1.0
                    };
                }
                self.scratch = trace;
            }
        }
        Ok(())
    }

    /// `rates[a]_i = Σ_b Σ_j K_ij (T_j - T_i)` (W) for every conducting set `a`, from the
    /// current temperatures, conductivities, volumes and scales.
    fn compute_rates(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<()> {
        let n = sets.len();
        let mean = self.params.mean;
        for a in 0..n {
            let rate = &mut self.rates[a];
            rate.clear();
            if !conducting(sets[a].boundary) {
                continue;
            }
            rate.resize(sets[a].len(), 0.0);
            let sa = &self.state[a];
            for b in 0..n {
                if !participates(sets[b].boundary) {
                    continue;
                }
                let sb = &self.state[b];
                let pairs = Link::new(
                    a,
                    sets[a].len(),
                    sets[b].len(),
                    &self.lists[a * n + b],
                    &self.weights[a * n + b],
                )?;
                gather(&pairs, rate, |i, j, w, _| {
                    let kij = conductance(
                        mean,
                        sa.conductivity[i],
                        sb.conductivity[j],
                        sa.volume[i],
                        sb.volume[j],
                        sa.scale[i],
                        sb.scale[j],
                        w,
                    );
                    kij * (sb.temperature[j] - sa.temperature[i])
                });
            }
        }
        Ok(())
    }

    /// The explicit stability limit `Δt = C ρ_i c_i h² / k*_i` minimised over the conducting
    /// particles, with `c_i` the material's smallest heat capacity and
    /// `k*_i = max(k_i, max_j k̄_ij c_ij / 2)` from the materials' largest conductivities
    /// (so the limit holds whatever phase the particles are in, and for pairs of different
    /// materials or renormalised pairs). Needs current scales ([`Self::refresh`]).
    fn limit(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<(f64, Option<ParticleRef>)> {
        let n = sets.len();
        let h2 = self.kernel.h().powi(2);
        let mean = self.params.mean;
        let mut best = (f64::INFINITY, None);
        for a in 0..n {
            if !conducting(sets[a].boundary) {
                continue;
            }
            let ka = sets[a].material.max_conductivity();
            let ca = sets[a].material.min_heat_capacity();
            let mut kstar = std::mem::take(&mut self.scratch_max);
            kstar.clear();
            kstar.resize(sets[a].len(), Max(ka));
            let sa = &self.state[a].scale;
            for b in 0..n {
                if !participates(sets[b].boundary) {
                    continue;
                }
                let kb = sets[b].material.max_conductivity();
                let sb = &self.state[b].scale;
                let pairs = Link::new(
                    a,
                    sets[a].len(),
                    sets[b].len(),
                    &self.lists[a * n + b],
                    &self.weights[a * n + b],
                )?;
                let kbar = mean.combine(ka, kb);
                gather(&pairs, &mut kstar, |i, j, _, _| {
                    Max(0.5 * kbar * 0.5 * (sa[i] + sb[j]))
                });
            }
            for (i, k) in kstar.iter().enumerate() {
                if k.0 > 0.0 {
                    let dt = self.params.stability * sets[a].density[i] * ca * h2 / k.0;
                    if dt < best.0 {
                        best = (
                            dt,
                            Some(ParticleRef {
                                set: a,
                                particle: i,
                            }),
                        );
                    }
                }
            }
            self.scratch_max = kstar;
        }
        Ok(best)
    }

    /// The explicit stability limit `C ρ c h²/k` (s) for the sets as they are, and the
    /// particle that sets it (see [`StepReport::dt_limit`]).
    ///
    /// # Errors
    /// As [`step`](Self::step).
    pub fn stable_dt(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<(f64, Option<ParticleRef>)> {
        self.check(sets)?;
        self.refresh(sets)?;
        self.limit(sets)
    }

    /// Heating rates `m_i de_i/dt` (W) of the particles of every conducting set, from the
    /// conduction sum and the prescribed inputs: `out[a][i]`. Non-conducting sets get an
    /// empty vector.
    ///
    /// # Errors
    /// As [`step`](Self::step).
    pub fn heating_rates(&mut self, sets: &[ThermalSet<'_, D>]) -> Result<Vec<Vec<f64>>> {
        self.check(sets)?;
        self.refresh(sets)?;
        self.compute_rates(sets)?;
        let mut out = self.rates.clone();
        for (a, set) in sets.iter().enumerate() {
            if let (Some(q), true) = (set.heat_input, conducting(set.boundary)) {
                out[a].iter_mut().zip(q).for_each(|(r, q)| *r += q);
            }
        }
        Ok(out)
    }

    /// The pair conductances `(i, j, K_ij)` from set `a` to set `b` (W/K), for inspection
    /// and tests of the operator's symmetry.
    ///
    /// # Errors
    /// As [`step`](Self::step); [`Error::LengthMismatch`] if `a` or `b` is out of range.
    pub fn conductances(
        &mut self,
        sets: &[ThermalSet<'_, D>],
        a: usize,
        b: usize,
    ) -> Result<Vec<(usize, usize, f64)>> {
        self.check(sets)?;
        self.refresh(sets)?;
        let n = sets.len();
        if a >= n || b >= n {
            return Err(Error::LengthMismatch {
                set: a.max(b),
                what: "set index",
                expected: n,
                found: a.max(b) + 1,
            });
        }
        let mut out = Vec::new();
        if !(participates(sets[a].boundary) && participates(sets[b].boundary)) {
            return Ok(out);
        }
        let (sa, sb) = (&self.state[a], &self.state[b]);
        let list = &self.lists[a * n + b];
        let weights = &self.weights[a * n + b];
        for i in 0..sets[a].len() {
            let offset = list.offsets()[i];
            for (k, &j) in list.neighbours(i).iter().enumerate() {
                let j = j as usize;
                let kij = conductance(
                    self.params.mean,
                    sa.conductivity[i],
                    sb.conductivity[j],
                    sa.volume[i],
                    sb.volume[j],
                    sa.scale[i],
                    sb.scale[j],
                    weights[offset + k].0,
                );
                out.push((i, j, kij));
            }
        }
        Ok(out)
    }

    /// Advances the enthalpy of every conducting set by `dt` (s) with the configured
    /// integrator, then lists the melted particles ([`melted`](Self::melted)).
    ///
    /// Explicit: forward Euler `e_i += Δt (Σ_j K_ij (T_j - T_i) + Q_i)/m_i`, in
    /// `⌈dt / limit⌉` equal sub-steps when `dt` exceeds the stability limit. Implicit:
    /// backward Euler, see [`Integrator::Implicit`].
    ///
    /// Call [`update_neighbours`](Self::update_neighbours) after particles move; the lists
    /// are rebuilt automatically only when the sets' sizes or boundary conditions change.
    ///
    /// # Errors
    /// [`Error::InvalidStep`] for a non-positive `dt`; [`Error::LengthMismatch`],
    /// [`Error::NonPositive`] (`m ≤ 0`, `ρ ≤ 0`), [`Error::NonFinite`] (NaN enthalpy,
    /// temperature or input, before or after the update) naming set and particle;
    /// [`Error::StepAboveLimit`] for an explicit step above the limit with sub-stepping off;
    /// [`Error::SolverFailed`] or [`Error::NotConverged`] from the implicit solve. On an
    /// error after the update has begun the enthalpies are partly updated.
    pub fn step(&mut self, sets: &mut [ThermalSet<'_, D>], dt: f64) -> Result<StepReport> {
        let start = Instant::now();
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::InvalidStep { dt });
        }
        self.check(sets)?;
        self.refresh(sets)?;
        let (dt_limit, limiting_particle) = self.limit(sets)?;
        let before = conducting_enthalpy(sets);
        let mut heat_input = Neumaier::default();
        for set in sets.iter() {
            if let (Some(q), true) = (set.heat_input, conducting(set.boundary)) {
                q.iter().for_each(|q| heat_input.add(q * dt));
            }
        }
        let mut report = StepReport {
            dt_limit,
            limiting_particle,
            substeps: 1,
            iterations: 0,
            solver_iterations: 0,
            temperature_mismatch: 0.0,
            heat_input: heat_input.value(),
            energy_change: 0.0,
            melted_particles: 0,
            melted_mass: 0.0,
            step_seconds: 0.0,
        };
        match self.params.integrator {
            Integrator::Explicit => {
                let substeps = if dt <= dt_limit {
                    1
                } else if self.params.substep {
                    (dt / dt_limit).ceil() as usize
                } else {
                    let p = limiting_particle.unwrap_or(ParticleRef {
                        set: 0,
                        particle: 0,
                    });
                    return Err(Error::StepAboveLimit {
                        dt,
                        limit: dt_limit,
                        set: p.set,
                        particle: p.particle,
                    });
                };
                let h = dt / substeps as f64;
                for k in 0..substeps {
                    if k > 0 {
                        self.refresh_temperatures(sets)?;
                    }
                    self.compute_rates(sets)?;
                    self.apply_rates(sets, h, false)?;
                }
                report.substeps = substeps;
            }
            Integrator::Implicit(p) => {
                let (iterations, solver_iterations, mismatch) = self.implicit_step(sets, dt, p)?;
                report.iterations = iterations;
                report.solver_iterations = solver_iterations;
                report.temperature_mismatch = mismatch;
            }
        }
        report.energy_change = conducting_enthalpy(sets) - before;
        self.melt_scan(sets, &mut report);
        report.step_seconds = start.elapsed().as_secs_f64();
        Ok(report)
    }

    /// `e_i = base_i + h (rate_i + Q_i)/m_i` over the conducting sets, `base` the current
    /// enthalpy or (`from_old`) the enthalpy at the start of the step; checks the result.
    fn apply_rates(
        &mut self,
        sets: &mut [ThermalSet<'_, D>],
        h: f64,
        from_old: bool,
    ) -> Result<()> {
        for (s, set) in sets.iter_mut().enumerate() {
            if !conducting(set.boundary) {
                continue;
            }
            let rate = &self.rates[s];
            let old = &self.state[s].e_old;
            for i in 0..set.enthalpy.len() {
                let q = set.heat_input.map_or(0.0, |q| q[i]);
                let base = if from_old { old[i] } else { set.enthalpy[i] };
                let e = base + h * (rate[i] + q) / set.mass[i];
                set.enthalpy[i] = e;
                let t = set.material.temperature(e);
                if !(e.is_finite() && t.is_finite()) {
                    return Err(Error::NonFinite {
                        set: s,
                        particle: i,
                        what: "temperature",
                        value: t,
                    });
                }
            }
        }
        Ok(())
    }

    /// Backward Euler by Newton iterations on `T(e)` (semismooth at the phase boundaries):
    /// linearise `T(e) ≈ T(e_k) + β_i (e - e_k)` at the latest iterate, `β_i = dT/de`, and
    /// solve
    /// `C_i (T_i - T(e_k)_i) + m_i (e_k,i - e_iⁿ)/Δt + Σ_j K_ij (T_i - T_j) = Q_i`,
    /// `C_i = m_i/(Δt β_i)` (particles with `β_i = 0`, inside a melting range, and
    /// fixed-temperature sets are Dirichlet values); then
    /// `e_i = e_iⁿ + Δt (Σ_j K_ij (T*_j - T*_i) + Q_i)/m_i` from the solved `T*` — exactly
    /// conservative whatever the solve's accuracy — until `T(e) = T*` within the tolerance.
    fn implicit_step(
        &mut self,
        sets: &mut [ThermalSet<'_, D>],
        dt: f64,
        p: ImplicitParams,
    ) -> Result<(usize, usize, f64)> {
        for (s, set) in sets.iter().enumerate() {
            if !conducting(set.boundary) {
                continue;
            }
            let st = &mut self.state[s];
            st.e_old.clear();
            st.e_old.extend_from_slice(set.enthalpy);
            st.t_lin.clone_from(&st.temperature);
            st.beta.clear();
            st.beta.extend(
                set.enthalpy
                    .iter()
                    .map(|&e| 1.0 / set.material.heat_capacity(e)),
            );
        }
        let mut solver_iterations = 0;
        let mut mismatch = f64::INFINITY;
        let mut iterations = 0;
        while iterations < p.max_iterations {
            iterations += 1;
            self.assemble(sets, dt)?;
            solver_iterations += self.solve(p.solver)?;
            // T* into the temperatures of the conducting sets.
            for (s, set) in sets.iter().enumerate() {
                if !conducting(set.boundary) {
                    continue;
                }
                let st = &mut self.state[s];
                for i in 0..set.len() {
                    st.temperature[i] = if held(st.beta[i]) {
                        st.t_lin[i]
                    } else {
                        self.implicit.solution[st.unknown[i]]
                    };
                }
            }
            self.compute_rates(sets)?;
            self.apply_rates(sets, dt, true)?;
            mismatch = 0.0;
            for (s, set) in sets.iter().enumerate() {
                if !conducting(set.boundary) {
                    continue;
                }
                let st = &mut self.state[s];
                for i in 0..set.len() {
                    let e = set.enthalpy[i];
                    let t = set.material.temperature(e);
                    mismatch = f64::max(mismatch, (t - st.temperature[i]).abs());
                    st.t_lin[i] = t;
                    st.beta[i] = 1.0 / set.material.heat_capacity(e);
                    st.conductivity[i] = set.material.conductivity(e);
                }
            }
            // An iterative solve leaves `T*` inexact by about its tolerance times the
            // temperature scale; the Newton iteration cannot do better than that.
            let solve_floor = match p.solver {
                ImplicitSolver::Cholesky => 0.0,
                ImplicitSolver::ConjugateGradient { tolerance, .. } => {
                    10.0 * tolerance * (1.0 + max_abs_temperature(&self.state, sets))
                }
            };
            if mismatch <= p.temperature_tolerance + solve_floor {
                break;
            }
        }
        Ok((iterations, solver_iterations, mismatch))
    }

    /// Numbers the unknowns (every particle of the conducting sets) and assembles the
    /// symmetric positive definite matrix (both triangles, CSC = CSR) and right-hand side of
    /// the implicit system. A particle held at its temperature (`β_i = 0`, inside a melting
    /// range) gets the row `T_i = T(e_k)_i` with explicit zeros where its couplings would be, so
    /// the sparsity pattern — and the symbolic factorisation — does not change when particles
    /// enter or leave a melting range.
    fn assemble(&mut self, sets: &[ThermalSet<'_, D>], dt: f64) -> Result<()> {
        let n = sets.len();
        let mut count = 0;
        for (s, set) in sets.iter().enumerate() {
            let st = &mut self.state[s];
            st.unknown.clear();
            if conducting(set.boundary) {
                st.unknown.extend(count..count + set.len());
                count += set.len();
            }
        }
        let mean = self.params.mean;
        let m = &mut self.implicit;
        m.col_ptr.clear();
        m.row_idx.clear();
        m.values.clear();
        m.rhs.clear();
        m.col_ptr.push(0);
        for a in 0..n {
            if !conducting(sets[a].boundary) {
                continue;
            }
            let sa = &self.state[a];
            for i in 0..sets[a].len() {
                let u = sa.unknown[i];
                let held_i = held(sa.beta[i]);
                let (mut diagonal, mut rhs) = if held_i {
                    (1.0, sa.t_lin[i])
                } else {
                    let m = sets[a].mass[i];
                    let c = m / (dt * sa.beta[i]);
                    let lag = m / dt * (sets[a].enthalpy[i] - sa.e_old[i]);
                    (
                        c,
                        c * sa.t_lin[i] - lag + sets[a].heat_input.map_or(0.0, |q| q[i]),
                    )
                };
                m.row.clear();
                for (b, source) in sets.iter().enumerate() {
                    if !participates(source.boundary) {
                        continue;
                    }
                    let sb = &self.state[b];
                    let b_conducts = conducting(source.boundary);
                    let list = &self.lists[a * n + b];
                    let weights = &self.weights[a * n + b][list.offsets()[i]..];
                    for (&j, &(w, _)) in list.neighbours(i).iter().zip(weights) {
                        let j = j as usize;
                        if held_i {
                            if b_conducts {
                                m.row.push((sb.unknown[j], 0.0));
                            }
                            continue;
                        }
                        let kij = conductance(
                            mean,
                            sa.conductivity[i],
                            sb.conductivity[j],
                            sa.volume[i],
                            sb.volume[j],
                            sa.scale[i],
                            sb.scale[j],
                            w,
                        );
                        diagonal += kij;
                        if !b_conducts {
                            rhs += kij * sb.temperature[j];
                        } else if held(sb.beta[j]) {
                            rhs += kij * sb.t_lin[j];
                            m.row.push((sb.unknown[j], 0.0));
                        } else {
                            m.row.push((sb.unknown[j], -kij));
                        }
                    }
                }
                m.row.push((u, diagonal));
                m.row.sort_unstable_by_key(|e| e.0);
                for &(col, v) in &m.row {
                    m.row_idx.push(col);
                    m.values.push(v);
                }
                m.col_ptr.push(m.row_idx.len());
                m.rhs.push(rhs);
            }
        }
        debug_assert_eq!(m.rhs.len(), count);
        // Warm start: the temperatures of the linearisation point.
        m.solution.clear();
        for (s, set) in sets.iter().enumerate() {
            if conducting(set.boundary) {
                m.solution.extend_from_slice(&self.state[s].t_lin);
            }
        }
        Ok(())
    }

    /// Solves the assembled system into `implicit.solution`; returns the iterations.
    fn solve(&mut self, solver: ImplicitSolver) -> Result<usize> {
        let m = &mut self.implicit;
        let n = m.rhs.len();
        if n == 0 {
            return Ok(0);
        }
        let symbolic = SymbolicSparseColMatRef::new_checked(n, n, &m.col_ptr, None, &m.row_idx);
        let a = SparseColMatRef::new(symbolic, &m.values);
        match solver {
            ImplicitSolver::Cholesky => {
                let fail = |e: &dyn std::fmt::Debug| Error::SolverFailed {
                    solver: "sparse Cholesky",
                    reason: format!("{e:?}"),
                };
                let same =
                    m.symbolic.is_some() && m.pattern.0 == m.col_ptr && m.pattern.1 == m.row_idx;
                if !same {
                    let s =
                        SymbolicLlt::try_new(a.symbolic(), Side::Lower).map_err(|e| fail(&e))?;
                    m.symbolic = Some(s);
                    m.pattern.0.clone_from(&m.col_ptr);
                    m.pattern.1.clone_from(&m.row_idx);
                }
                let Some(s) = m.symbolic.clone() else {
                    unreachable!("symbolic factorisation set above")
                };
                let llt = Llt::try_new_with_symbolic(s, a, Side::Lower).map_err(|e| fail(&e))?;
                m.solution.copy_from_slice(&m.rhs);
                llt.solve_in_place(MatMut::from_column_major_slice_mut(&mut m.solution, n, 1));
                Ok(1)
            }
            ImplicitSolver::ConjugateGradient {
                tolerance,
                max_iterations,
            } => {
                let csr = SymmetricCsr {
                    ptr: &m.col_ptr,
                    idx: &m.row_idx,
                    values: &m.values,
                };
                let iterations = m
                    .pcg
                    .solve(csr, &m.rhs, &mut m.solution, tolerance, max_iterations)
                    .map_err(|reason| Error::SolverFailed {
                        solver: "CG + IC(0)",
                        reason,
                    })?;
                let residual = relative_residual(m);
                if residual > tolerance * 10.0 {
                    return Err(Error::NotConverged {
                        iterations,
                        residual,
                        tolerance,
                    });
                }
                Ok(iterations)
            }
        }
    }

    /// Lists the melted particles and the melted mass into `self.melted` and `report`.
    fn melt_scan(&mut self, sets: &[ThermalSet<'_, D>], report: &mut StepReport) {
        self.melted.clear();
        let mut mass = Neumaier::default();
        mass.add(self.converted_mass);
        for (s, set) in sets.iter().enumerate() {
            if !set.material.melts() {
                continue;
            }
            for (i, &e) in set.enthalpy.iter().enumerate() {
                let phi = set.material.liquid_fraction(e);
                if phi >= 1.0 {
                    self.melted.push(ParticleRef {
                        set: s,
                        particle: i,
                    });
                }
                mass.add(set.mass[i] * phi.clamp(0.0, 1.0));
            }
        }
        report.melted_particles = self.melted.len();
        report.melted_mass = mass.value();
    }
}

/// The interactions of one target set with one source set: the list and its pair weights.
#[derive(Clone, Copy)]
struct Link<'a> {
    list: &'a NeighbourList,
    weights: &'a [(f64, f64)],
}

impl<'a> Link<'a> {
    /// Checks that `list` and `weights` were built for `targets` targets and `sources`
    /// sources (of target set `set`).
    fn new(
        set: usize,
        targets: usize,
        sources: usize,
        list: &'a NeighbourList,
        weights: &'a [(f64, f64)],
    ) -> Result<Self> {
        for (what, expected, found) in [
            ("neighbour list targets", targets, list.len()),
            ("neighbour list sources", sources, list.n_sources()),
            ("pair weights", list.n_pairs(), weights.len()),
        ] {
            if expected != found {
                return Err(Error::LengthMismatch {
                    set,
                    what,
                    expected,
                    found,
                });
            }
        }
        Ok(Self { list, weights })
    }
}

/// Targets per rayon task in [`gather`]; below [`SEQUENTIAL_BELOW`] targets the loop runs
/// on the calling thread (a parallel loop over a 1-D row of 10³ particles cost more in
/// thread hand-offs than its arithmetic).
const CHUNK: usize = 512;
/// Sets smaller than this are summed sequentially.
const SEQUENTIAL_BELOW: usize = 4096;

/// `out_i += Σ_j f(i, j, w_ij, r²_ij)` over the neighbours of every target of `link`, in
/// parallel chunks for large sets; each target writes only its own output, so the result is
/// the same for any thread count.
fn gather<T, F>(link: &Link<'_>, out: &mut [T], f: F)
where
    T: Send + AddAssign,
    F: Fn(usize, usize, f64, f64) -> T + Sync,
{
    let Link { list, weights } = *link;
    debug_assert_eq!(out.len(), list.len());
    let row = |i: usize, acc: &mut T| {
        let offset = list.offsets()[i];
        for (&j, &(w, r2)) in list.neighbours(i).iter().zip(&weights[offset..]) {
            *acc += f(i, j as usize, w, r2);
        }
    };
    if out.len() < SEQUENTIAL_BELOW {
        out.iter_mut().enumerate().for_each(|(i, acc)| row(i, acc));
    } else {
        out.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, chunk)| {
                for (l, acc) in chunk.iter_mut().enumerate() {
                    row(c * CHUNK + l, acc);
                }
            });
    }
}

/// `max |T|` over the conducting sets' current temperatures.
fn max_abs_temperature<const D: usize>(state: &[SetState], sets: &[ThermalSet<'_, D>]) -> f64 {
    sets.iter()
        .zip(state)
        .filter(|(s, _)| conducting(s.boundary))
        .flat_map(|(_, st)| st.temperature.iter())
        .fold(0.0, |m, t| m.max(t.abs()))
}

/// `Σ m e` over the conducting sets.
fn conducting_enthalpy<const D: usize>(sets: &[ThermalSet<'_, D>]) -> f64 {
    let mut sum = Neumaier::default();
    for set in sets.iter().filter(|s| conducting(s.boundary)) {
        for (m, e) in set.mass.iter().zip(set.enthalpy.iter()) {
            sum.add(m * e);
        }
    }
    sum.value()
}

/// True relative residual `|b - A x|/|b|` of the implicit system.
fn relative_residual(m: &Implicit) -> f64 {
    let (mut r2, mut b2) = (0.0, 0.0);
    for u in 0..m.rhs.len() {
        let mut ax = 0.0;
        for k in m.col_ptr[u]..m.col_ptr[u + 1] {
            ax += m.values[k] * m.solution[m.row_idx[k]];
        }
        r2 += (m.rhs[u] - ax).powi(2);
        b2 += m.rhs[u].powi(2);
    }
    if b2 == 0.0 {
        r2.sqrt()
    } else {
        (r2 / b2).sqrt()
    }
}
