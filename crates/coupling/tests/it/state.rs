//! `Simulation::state` and `Simulation::restore` with melting: ice particles leave an
//! elastic and a rigid body at different steps, before and after the state is taken; a
//! simulation built afresh and put into the state continues bit for bit as the one that
//! never stopped (the bodies' removals are replayed at once, the rigid body's incrementally
//! recomputed mass properties come from the state).

use floe_coupling::{Simulation, SimulationBuilder, cases::water_tank};
use floe_elastic::{
    Constraint, ElasticBody, ElasticParams, Material, RigidBody, SaintVenantKirchhoff,
};
use floe_heat::{Heat, HeatParams, MeltingSolid, SinglePhase, ThermalMaterial};
use floe_kernel::{CubicSpline, Periodicity, Vector, lattice};

type V2 = Vector<2>;
type Sim = Simulation<CubicSpline<2>, 2>;

/// 0.1 m of water at 20 °C in a 0.3 m tank (Δx = 1 cm) with two ice blocks at 0 °C
/// reaching above the surface, an elastic one (6 × 4 particles) and a free rigid one
/// (5 × 4). Each ice particle starts short of melting by `δ` between 0.5 and 200 J/kg
/// (graded over the particles), so that those touching the water melt over a few tens of
/// steps (≈ 130 J/kg/s reach a face particle at this spacing, PHYSICS.md §3), at
/// different steps.
fn build() -> Sim {
    let (dx, w, d) = (0.01, 0.3, 0.1);
    let elastic_box = (V2::new(0.05, 0.07), V2::new(0.11, 0.11));
    let rigid_box = (V2::new(0.17, 0.07), V2::new(0.22, 0.11));
    let inside = |b: &(V2, V2), p: &V2| {
        p[0] > b.0[0] - 0.5 * dx
            && p[0] < b.1[0] + 0.5 * dx
            && p[1] > b.0[1] - 0.5 * dx
            && p[1] < b.1[1] + 0.5 * dx
    };
    let tank = water_tank(w, d, 0.2, dx, true, |p| {
        inside(&elastic_box, p) || inside(&rigid_box, p)
    })
    .unwrap();
    let kernel = tank.kernel;
    let model = SaintVenantKirchhoff::new(Material::sea_ice()).unwrap();
    let elastic_points = lattice::fill_box(elastic_box.0, elastic_box.1, dx).unwrap();
    let elastic = ElasticBody::from_lattice(
        elastic_points,
        dx,
        model,
        kernel,
        ElasticParams::with_gravity(),
    )
    .unwrap();
    let rigid_points = lattice::fill_box(rigid_box.0, rigid_box.1, dx).unwrap();
    let rigid = RigidBody::from_lattice(
        rigid_points,
        dx,
        917.0,
        Constraint::Free,
        V2::new(0.0, -9.81),
    )
    .unwrap();
    let fluid = tank.fluid;
    let nf = fluid.particles.len();
    let (h2o, ice) = (SinglePhase::water(), MeltingSolid::ice());
    let latent = ice.enthalpy(0.0, 1.0);
    let short = |n: usize| {
        (0..n)
            .map(|i| latent - 0.5 - 199.5 * ((i * 7) % n) as f64 / n as f64)
            .collect::<Vec<f64>>()
    };
    let heat = Heat::new(kernel, HeatParams::default(), Periodicity::none()).unwrap();
    SimulationBuilder::new(tank.isph, fluid)
        .wall(tank.walls)
        .thermal_structure(Box::new(elastic), Box::new(ice.clone()), short(24))
        .thermal_structure(Box::new(rigid), Box::new(ice), short(20))
        .heat(
            heat,
            Box::new(h2o.clone()),
            vec![h2o.enthalpy(20.0, 1.0); nf],
        )
        .force_relaxation(0.5)
        .build()
        .unwrap()
}

/// Panics, showing where, unless the two simulations' states print alike.
fn assert_same_state(a: &Sim, b: &Sim) {
    let (a, b) = (format!("{:?}", a.state()), format!("{:?}", b.state()));
    if a != b {
        let k = a.bytes().zip(b.bytes()).take_while(|(x, y)| x == y).count();
        let around = |s: &str| {
            s.get(k.saturating_sub(100)..(k + 60).min(s.len()))
                .map(str::to_owned)
        };
        panic!(
            "the states differ at character {k}:\n{:?}\n{:?}",
            around(&a),
            around(&b)
        );
    }
}

fn run(sim: &mut Sim, n: usize) {
    for _ in 0..n {
        sim.step().unwrap();
    }
}

/// Particles left in each structure.
fn sizes(sim: &Sim) -> Vec<usize> {
    (0..sim.n_structures())
        .map(|i| sim.structure(i).unwrap().len())
        .collect()
}

/// 30 steps, the state taken, 30 more: against a fresh simulation restored to the state
/// and run 30 steps. Conversions happen in both halves and in both bodies (asserted), and
/// the two final states are equal bit for bit: compared through their `Debug` text, in
/// which Rust writes every `f64` in the shortest form that reads back to the same bits (so
/// two values print alike only if they are the same; a NaN would have stopped the run).
#[test]
fn restored_melting_run_is_bit_identical() {
    let mut straight = build();
    let before = sizes(&straight);
    run(&mut straight, 30);
    let saved = straight.state();
    let (half, converted_half) = (sizes(&straight), straight.converted().0);
    run(&mut straight, 30);
    let (end, converted_end) = (sizes(&straight), straight.converted().0);
    println!(
        "structure particles {before:?} → {half:?} (30 steps) → {end:?} (60 steps); \
         converted {converted_half} then {converted_end}"
    );
    assert!(
        half.iter().zip(&before).all(|(h, b)| h < b),
        "both melt before the state"
    );
    assert!(
        end.iter().zip(&half).all(|(e, h)| e < h),
        "both melt after it"
    );

    let mut resumed = build();
    resumed.restore(&saved).unwrap();
    assert_eq!(sizes(&resumed), half);
    run(&mut resumed, 30);
    assert_eq!(resumed.converted(), straight.converted());
    assert_same_state(&resumed, &straight);
}

/// A state that does not fit is refused before anything changes: other wall sets, a
/// structure list out of order, particle lists that are not the structure's.
#[test]
fn unfit_states_are_refused() {
    let mut sim = build();
    run(&mut sim, 1);
    let good = sim.state();
    let fresh = build();
    let mut bad = good.clone();
    bad.walls.clear();
    let mut reversed = good.clone();
    reversed.structures.reverse();
    let mut beyond = good.clone();
    beyond.structures[0].particles.push(1000);
    let mut short = good.clone();
    short.pressure.pop();
    for s in [bad, reversed, beyond, short] {
        let mut target = build();
        let e = target.restore(&s).unwrap_err();
        assert!(
            matches!(e, floe_coupling::Error::StateMismatch { .. }),
            "{e}"
        );
        assert_same_state(&target, &fresh);
    }
}
