//! Geometry facts: particle counts of tanks, paddles and plates, areas of polygon and beach
//! fills, spacing between bodies, the floating plate's draft (Archimedes).

use approx::assert_relative_eq;
use floe_kernel::Vector;
use floe_scenario::geometry::{
    Beach, FloatingPlate, Paddle, Polygon, Tank, check_gap, closest_within, fill_box, remove_inside,
};
use proptest::prelude::*;

/// Exact wall counts: floor `N (L/Δx + 2N)` plus `N H/Δx` per side wall, and no two wall
/// particles closer than the spacing (same lattice).
#[test]
fn tank_wall_counts_are_exact() {
    for &(l, h, n, dx) in &[
        (1.0f64, 0.5f64, 3usize, 0.1f64),
        (16.0, 4.0, 3, 0.05),
        (2.0, 1.0, 4, 0.02),
    ] {
        let (cl, ch) = ((l / dx).round() as usize, (h / dx).round() as usize);
        let with = Tank {
            length: l,
            height: h,
            layers: n,
            left_wall: true,
        }
        .walls(dx)
        .unwrap();
        assert_eq!(
            with.len(),
            n * (cl + 2 * n) + 2 * n * ch,
            "L = {l}, dx = {dx}"
        );
        let without = Tank {
            length: l,
            height: h,
            layers: n,
            left_wall: false,
        }
        .walls(dx)
        .unwrap();
        assert_eq!(without.len(), n * (cl + 2 * n) + n * ch);
        // The smallest distance within the set is the spacing (round-off slack 1e-9).
        let first = &with[..1];
        let rest = &with[1..];
        assert!(
            closest_within(first, rest, dx * (1.0 - 1e-9))
                .unwrap()
                .is_none()
        );
    }
}

/// Paddle: `layers × height/Δx` particles, all behind its face.
#[test]
fn paddle_count_and_face() {
    let p = Paddle {
        face: 0.0,
        height: 1.6,
        layers: 3,
    }
    .particles(0.04)
    .unwrap();
    assert_eq!(p.len(), 3 * 40);
    assert!(
        p.iter()
            .all(|x| x[0] < 0.0 && x[0] > -0.12 && x[1] > 0.0 && x[1] < 1.6)
    );
}

/// An axis-aligned rectangle on the lattice holds exactly `area/Δx²` particles; a rotated
/// square matches its area with an error below perimeter × Δx (only the cells cut by the
/// boundary can be miscounted, and there are at most about perimeter/Δx of them).
#[test]
fn polygon_fill_matches_area() {
    let rect = Polygon::new(vec![
        [0.2, 0.1].into(),
        [1.0, 0.1].into(),
        [1.0, 0.6].into(),
        [0.2, 0.6].into(),
    ])
    .unwrap();
    assert_eq!(rect.fill(0.05).unwrap().len(), 16 * 10);
    let (c, s) = (0.3f64.cos(), 0.3f64.sin());
    let square = Polygon::new(
        [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .iter()
            .map(|&(x, y)| Vector::<2>::new(c * x - s * y, s * x + c * y))
            .collect(),
    )
    .unwrap();
    assert_relative_eq!(square.area(), 1.0, epsilon = 1e-12);
    for dx in [0.04, 0.02, 0.01] {
        let n = square.fill(dx).unwrap().len() as f64;
        let err = (n * dx * dx - 1.0).abs();
        assert!(err < 4.0 * dx, "dx = {dx}: area error {err}");
    }
}

/// The beach band: every particle lies within `layers Δx` below the slope; its area agrees
/// with the band's (a quadrilateral) within perimeter × Δx; and it keeps the spacing from
/// water filled above the slope on the same lattice.
#[test]
fn beach_band_area_and_spacing() {
    let dx = 0.02;
    let beach = Beach {
        toe: 1.0,
        angle_deg: 18.0,
        layers: 3,
    };
    let x_end = 3.0;
    let top = 2.0;
    let band = beach.walls(dx, x_end, top).unwrap();
    let t = 3.0 * dx;
    assert!(band.iter().all(|p| {
        let d = beach.depth_below(p);
        d > 0.0 && d <= t + 1e-12
    }));
    let th = 18f64.to_radians();
    let quad = Polygon::new(vec![
        [1.0, 0.0].into(),
        [1.0 + t / th.sin(), 0.0].into(),
        [x_end, (x_end - 1.0) * th.tan() - t / th.cos()].into(),
        [x_end, (x_end - 1.0) * th.tan()].into(),
    ])
    .unwrap();
    let perimeter = 2.0 * (x_end - 1.0) / th.cos() + 2.0 * t / th.sin();
    let area = band.len() as f64 * dx * dx;
    assert!(
        (area - quad.area()).abs() < perimeter * dx,
        "{area} vs {}",
        quad.area()
    );
    let water = fill_box::<2>(Vector::<2>::zeros(), Vector::<2>::new(x_end, 0.6), dx)
        .unwrap()
        .into_iter()
        .filter(|p| beach.is_above(p))
        .collect::<Vec<_>>();
    check_gap("water", &water, "beach", &band, dx * (1.0 - 1e-9)).unwrap();
}

/// Floating plate at its draft: its mass equals that of the water it displaces below the
/// still-water level (Archimedes), to round-off; removing the water where it is leaves
/// every water particle at least Δx/2 from the plate (its lattice is shifted by the draft),
/// and the removed water volume is the submerged volume to within one row (L Δx).
#[test]
fn floating_plate_at_archimedes_draft() {
    let (dx, depth, rho_w) = (0.04, 1.2, 1000.0);
    let plate = FloatingPlate {
        centre: 7.0,
        length: 2.0,
        thickness: 0.5,
        density: 917.0,
    };
    assert_relative_eq!(plate.draft(rho_w), 0.4585, epsilon = 1e-12);
    let ice = plate.particles(dx, depth, rho_w).unwrap();
    assert_eq!(ice.len(), 50 * 12); // ⌊2/0.04⌋ × ⌊0.5/0.04⌋
    // Mass of the plate as filled vs the water displaced by the filled region.
    let filled_h = 12.0 * dx;
    let plate_filled = FloatingPlate {
        thickness: filled_h,
        ..plate
    };
    let ice = plate_filled.particles(dx, depth, rho_w).unwrap();
    let mass = ice.len() as f64 * dx * dx * plate.density;
    let bottom = ice.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min) - 0.5 * dx;
    let displaced = rho_w * plate.length * (depth - bottom);
    assert_relative_eq!(mass, displaced, max_relative = 1e-12);

    let mut water = fill_box::<2>(Vector::<2>::zeros(), Vector::<2>::new(16.0, depth), dx).unwrap();
    let n0 = water.len();
    let (lo, hi) = plate_filled.region(depth, rho_w);
    let removed = remove_inside(&mut water, |p| {
        (0..2).all(|k| p[k] >= lo[k] && p[k] <= hi[k])
    });
    assert_eq!(n0 - removed, water.len());
    let submerged = plate.length * (depth - lo[1]);
    assert!((removed as f64 * dx * dx - submerged).abs() <= plate.length * dx);
    check_gap("water", &water, "plate", &ice, 0.5 * dx * (1.0 - 1e-9)).unwrap();
    // The removal rule (centres inside the region go) bounds the gap to [Δx/2, 3Δx/2].
    let gap = closest_within(&water, &ice, 2.0 * dx).unwrap().unwrap();
    assert!(
        gap >= 0.5 * dx * (1.0 - 1e-9) && gap <= 1.5 * dx,
        "gap {gap}"
    );
    // And the check fires on a real overlap: the unremoved water.
    let all = fill_box::<2>(Vector::<2>::zeros(), Vector::<2>::new(16.0, depth), dx).unwrap();
    assert!(check_gap("water", &all, "plate", &ice, 0.5 * dx).is_err());
}

proptest! {
    /// Any box fill: every point inside the box, spacing exactly Δx on the global lattice.
    #[test]
    fn box_fill_points_inside(lo in -1.0f64..1.0, w in 0.0f64..1.0, dx in 0.01f64..0.2) {
        let p = fill_box::<2>(Vector::<2>::new(lo, lo), Vector::<2>::new(lo + w, lo + 0.5 * w), dx).unwrap();
        for x in &p {
            prop_assert!(x[0] > lo && x[0] < lo + w && x[1] > lo && x[1] < lo + 0.5 * w);
            let k = x[0] / dx - 0.5;
            prop_assert!((k - k.round()).abs() < 1e-6);
        }
    }
}
