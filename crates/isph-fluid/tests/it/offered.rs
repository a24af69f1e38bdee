//! Neighbour lists offered by another module ([`Isph::offer_neighbours`]): taken where the
//! fluid is at exactly their positions, with the step bit for bit the step of a solver that
//! searched itself; refused for another radius or another set; not taken elsewhere.

use floe_isph::cases::tank_at_rest;
use floe_isph::{Boundary, ConjugateGradient, Fluid, Isph};
use floe_kernel::{CellGrid, CubicSpline, Kernel, NeighbourList, ParticleSet, Periodicity};

type Solver = Isph<CubicSpline<2>, 2>;

/// A tank of water (0.3 m wide, 0.2 m deep, Δx = 2 cm) stirred by a velocity field, so that the step
/// moves it: the solver, the water and the walls.
fn stirred_tank() -> (Solver, Fluid<2>, ParticleSet<2>) {
    let (isph, mut fluid, walls) =
        tank_at_rest::<2>(0.3, 0.2, 10, Box::new(ConjugateGradient::default())).unwrap();
    for (u, x) in fluid
        .particles
        .velocity
        .iter_mut()
        .zip(&fluid.particles.position)
    {
        *u = [0.3 * (7.0 * x[1]).sin(), 0.2 * (9.0 * x[0]).cos()].into();
    }
    (isph, fluid, walls)
}

fn step(isph: &mut Solver, fluid: &mut Fluid<2>, walls: &ParticleSet<2>, dt: f64) {
    let mut pressure = vec![0.0; walls.len()];
    let mut boundaries = [Boundary {
        particles: walls,
        acceleration: None,
        pressure: &mut pressure,
    }];
    isph.step(fluid, &mut boundaries, dt).unwrap();
}

/// The lists within `positions` of `isph`'s kernel support, as the heat solver finds them.
fn lists_at(isph: &Solver, positions: &[floe_kernel::Vector<2>]) -> NeighbourList {
    let mut grid = CellGrid::new(isph.kernel().support_radius(), Periodicity::none()).unwrap();
    grid.build(positions).unwrap();
    let mut list = NeighbourList::new();
    grid.neighbours_within(&mut list);
    list
}

#[test]
fn offered_lists_are_taken_at_their_positions_and_change_no_bit() {
    let (mut own, mut own_fluid, walls) = stirred_tank();
    let (mut fed, mut fed_fluid, _) = stirred_tank();
    let dt = 0.5 * own.stable_dt(&own_fluid);
    for _ in 0..3 {
        let x = fed_fluid.particles.position.clone();
        let list = lists_at(&fed, &x);
        assert!(fed.offer_neighbours(
            &x,
            fed.kernel().support_radius(),
            &Periodicity::none(),
            &list
        ));
        step(&mut own, &mut own_fluid, &walls, dt);
        step(&mut fed, &mut fed_fluid, &walls, dt);
    }
    assert_eq!(fed.offered_lists_taken(), 3);
    assert_eq!(own.offered_lists_taken(), 0);
    assert_eq!(fed_fluid.particles.position, own_fluid.particles.position);
    assert_eq!(fed_fluid.particles.velocity, own_fluid.particles.velocity);
    assert_eq!(fed_fluid.pressure, own_fluid.pressure);
    // The step moved the water: the lists were those of changing positions.
    let (_, rest, _) = stirred_tank();
    assert_ne!(own_fluid.particles.position, rest.particles.position);
}

#[test]
fn lists_of_another_radius_set_or_position_are_not_taken() {
    let (mut isph, mut fluid, walls) = stirred_tank();
    let x = fluid.particles.position.clone();
    let list = lists_at(&isph, &x);
    let r = isph.kernel().support_radius();
    let none = Periodicity::none();
    assert!(!isph.offer_neighbours(&x, 0.9 * r, &none, &list));
    let periodic = Periodicity::none().with_axis(0, -1.0, 2.0).unwrap();
    assert!(!isph.offer_neighbours(&x, r, &periodic, &list));
    assert!(!isph.offer_neighbours(&x[1..], r, &none, &list));
    // Lists for positions one particle away from the fluid's are kept but not taken.
    let mut moved = x.clone();
    moved[0][0] += 1e-9;
    assert!(isph.offer_neighbours(&moved, r, &none, &lists_at(&isph, &moved)));
    let dt = 0.5 * isph.stable_dt(&fluid);
    step(&mut isph, &mut fluid, &walls, dt);
    assert_eq!(isph.offered_lists_taken(), 0);
}
