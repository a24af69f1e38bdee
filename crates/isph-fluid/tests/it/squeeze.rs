//! Water squeezed between two bodies less than a spacing apart
//! ([`Isph::push_out_of_moved_boundaries`]).

use floe_isph::cases::tank_at_rest;
use floe_isph::{Boundary, ConjugateGradient, Fluid};
use floe_kernel::{ParticleSet, Vector, lattice};

/// The walls and the block as boundaries at rest, with their pressure outputs.
fn views<'a>(sets: [&'a ParticleSet<2>; 2], pressure: [&'a mut [f64]; 2]) -> [Boundary<'a, 2>; 2] {
    let [w, b] = sets;
    let [pw, pb] = pressure;
    [(w, pw), (b, pb)].map(|(particles, pressure)| Boundary {
        particles,
        acceleration: None,
        pressure,
    })
}

/// The smallest distance from a fluid particle to a particle of `sets`, over `dx`.
fn closest(fluid: &Fluid<2>, sets: &[&ParticleSet<2>], dx: f64) -> f64 {
    fluid
        .particles
        .position
        .iter()
        .flat_map(|x| {
            sets.iter()
                .flat_map(move |s| s.position.iter().map(move |w| (x - w).norm()))
        })
        .fold(f64::INFINITY, f64::min)
        / dx
}

/// One row of water (Δx = 1 cm) on a tank's floor under a block three rows thick and
/// three particles wide, a spacing above it; after one step the block is lowered by 1.1 Δx,
/// overrunning the row, its bottom row 0.9 Δx above the floor's top row: the water there is
/// then closer than half a spacing to the block, and no position along either normal is
/// half a spacing from both. Pushed out of the moved block, every fluid particle ends at
/// least half a spacing from every wall and block particle (to round-off) and outside both
/// bodies: the squeezed ones have left the gap, and the push counts them (at least one, at
/// most the water within half a spacing of the block and a spacing of the floor).
#[test]
fn water_squeezed_under_a_lowered_block_leaves_the_gap_along_it() {
    let dx = 0.01;
    let (mut isph, mut fluid, walls) =
        tank_at_rest::<2>(0.1, dx, 1, Box::new(ConjugateGradient::default())).unwrap();
    let block_lattice = lattice::fill_box(
        Vector::<2>::new(0.03, 0.01),
        Vector::<2>::new(0.06, 0.04),
        dx,
    )
    .unwrap();
    let mut block = ParticleSet::from_lattice(block_lattice, dx, 1000.0).unwrap();
    let (mut pw, mut pb) = (vec![0.0; walls.len()], vec![0.0; block.len()]);
    let dt = isph.stable_dt(&fluid);
    isph.step(
        &mut fluid,
        &mut views([&walls, &block], [&mut pw, &mut pb]),
        dt,
    )
    .unwrap();
    let bottom = block
        .position
        .iter()
        .map(|x| x[1])
        .fold(f64::INFINITY, f64::min);
    let floor_top = -0.5 * dx;
    for x in &mut block.position {
        x[1] -= bottom - (floor_top + 0.9 * dx);
    }
    let before = closest(&fluid, &[&walls, &block], dx);
    assert!(before < 0.45, "closest before the push {before} Δx");
    let b = views([&walls, &block], [&mut pw, &mut pb]);
    let trapped = fluid
        .particles
        .position
        .iter()
        .filter(|x| {
            let near = |s: &ParticleSet<2>, r: f64| s.position.iter().any(|w| (*x - w).norm() < r);
            near(&block, 0.5 * dx) && near(&walls, 1.0 * dx)
        })
        .count();
    let squeezed = isph.push_out_of_moved_boundaries(&mut fluid, &b).unwrap();
    let after = closest(&fluid, &[&walls, &block], dx);
    println!(
        "closest approach {before:.3} Δx before the push, {after:.4} Δx after; \
         {squeezed} moved out of the gap, {trapped} trapped"
    );
    // The pushes along the normals free the trapped ones under the block's corners (their
    // nearest block particle's normal is slanted); the one under the middle, below a
    // downward normal, is left to the move out of the gap.
    assert!(
        (1..=trapped).contains(&squeezed),
        "{squeezed} moved out of the gap of {trapped} trapped"
    );
    assert!(
        after >= 0.5 * (1.0 - 1e-12),
        "closest after the push {after} Δx"
    );
    // None was put inside a body, between its particles: not within the block's particle
    // centres, not below the floor's top row (level with it, between two of its particles,
    // is half a spacing from both).
    let (lo, hi) = block.position.iter().fold(
        (
            Vector::<2>::repeat(f64::INFINITY),
            Vector::<2>::repeat(f64::NEG_INFINITY),
        ),
        |(lo, hi), x| (lo.inf(x), hi.sup(x)),
    );
    for x in &fluid.particles.position {
        let in_block = (0..2).all(|a| x[a] > lo[a] && x[a] < hi[a]);
        assert!(
            !in_block && x[1] >= floor_top - 1e-12,
            "a fluid particle inside a body at {x:?}"
        );
    }
}
