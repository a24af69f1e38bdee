//! Contact of the structures with the walls: a penalty force that keeps a structure's
//! particles out of the wall sets (the beach, the floor, the paddle), which the fluid alone
//! does not do once the water between them is gone — a floe that waves push onto a beach
//! would otherwise sink through it.

use super::Simulation;
use floe_kernel::{Kernel, Pairs, Periodicity, Vector};

/// Stiffness of the contact as `ω_c Δt` for the fluid's step `Δt`: the force is computed once
/// per step and held over the structure's sub-steps, an explicit spring that is stable for
/// `ω Δt < 2` with the few wall particles a structure particle touches at once.
pub const CONTACT_OMEGA_DT: f64 = 0.7;

/// The penalty contact force on a structure particle `a` from a wall particle `w` at distance
/// `r < d₀`, `d₀ = ½ (V_a^{1/D} + V_w^{1/D})` (the two particles' spacings: touching surfaces
/// put their centres `d₀` apart), a critically damped spring along `n = r_aw / r` that only
/// pushes:
///
/// `F_aw = μ max(0, ω_c² (d₀ − r) − 2 ω_c (u_a − u_w)·n) n`,  `ω_c = 0.7 / Δt`,
///
/// and zero for `r ≥ d₀` (all particles on one lattice never touch). The simulation takes
/// `μ = M / n_c`, the structure's mass `M` over the number `n_c` of its particles touching a
/// wall in this step, so that the structure as a whole meets the wall as a mass on a spring
/// of frequency `ω_c`, however many of its particles touch: it rests on a wall sunk in by
/// `g_eff / ω_c²` (a quarter of a spacing for a box twice as dense as water at
/// `Δt = 0.009 s`, `Δx = 1 cm`). The walls are prescribed, so nothing acts back on them;
/// the damping takes the energy of an impact (an inelastic contact, as of ice on a beach).
///
/// ```
/// use floe_coupling::wall_contact_force;
/// use floe_kernel::Vector;
/// let (mu, d0, omega) = (1.0, 0.01, 100.0);
/// // Half a millimetre deep, at rest: the spring alone, μ ω² δ along n.
/// let (r_aw, rest) = (Vector::<2>::new(0.0, 0.0095), Vector::<2>::zeros());
/// let f = wall_contact_force(&r_aw, 0.0095, d0, &rest, mu, omega);
/// assert!((f[1] - mu * omega * omega * 0.0005).abs() < 1e-9 && f[0] == 0.0);
/// // Separating fast: no pull.
/// let away = Vector::<2>::new(0.0, 10.0);
/// assert_eq!(wall_contact_force(&r_aw, 0.0095, d0, &away, mu, omega), rest);
/// ```
pub fn wall_contact_force<const D: usize>(
    r_aw: &Vector<D>,
    r: f64,
    d0: f64,
    u_aw: &Vector<D>,
    mu: f64,
    omega: f64,
) -> Vector<D> {
    if r >= d0 || r <= 0.0 {
        return Vector::zeros();
    }
    let n = r_aw / r;
    let push = omega * omega * (d0 - r) - 2.0 * omega * u_aw.dot(&n);
    n * (mu * push.max(0.0))
}

impl<K: Kernel<D>, const D: usize> Simulation<K, D> {
    /// Fills each structure's contact forces from every wall set ([`wall_contact_force`]) at
    /// the structures' current positions and velocities and the walls' (moved to the end of
    /// the step); returns their total.
    pub(super) fn wall_contacts(&mut self, dt: f64) -> floe_kernel::Result<Vector<D>> {
        let omega = CONTACT_OMEGA_DT / dt;
        let periodicity = Periodicity::<D>::none();
        let mut total = Vector::<D>::zeros();
        let spacing = |v: f64| v.powf(1.0 / D as f64);
        for (grid, w) in self.wall_grids.iter_mut().zip(&self.walls) {
            if w.is_moving() || grid.is_empty() {
                grid.build(&w.particles.position)?;
            }
        }
        for s in &mut self.solids {
            let (xs, us, vs) = (s.body.positions(), s.body.velocities(), s.body.volumes());
            s.contact.clear();
            s.contact.resize(xs.len(), Vector::zeros());
            for (grid, w) in self.wall_grids.iter().zip(&self.walls) {
                let p = &w.particles;
                grid.neighbours_of(xs, &mut s.to_wall)?;
                let pairs = Pairs::new(xs, &p.position, &s.to_wall, &periodicity)?;
                pairs.gather(&mut s.contact, |a, j, r_aw, r| {
                    let d0 = 0.5 * (spacing(vs[a]) + spacing(p.mass[j] / p.density[j]));
                    let u = us[a] - p.velocity[j];
                    wall_contact_force(r_aw, r, d0, &u, 1.0, omega)
                })?;
            }
            // μ = M / n_c (see wall_contact_force).
            let touching = s
                .contact
                .iter()
                .filter(|f| **f != Vector::<D>::zeros())
                .count();
            if touching > 0 {
                let mu = s.body.masses().iter().sum::<f64>() / touching as f64;
                s.contact.iter_mut().for_each(|f| *f *= mu);
            }
            total = s.contact.iter().fold(total, |acc, f| acc + f);
        }
        Ok(total)
    }
}
