//! Geometry builders: particles of shapes on one global lattice, tank walls in layers, a
//! sloped beach, a piston paddle, a floating plate at its hydrostatic draft, the hydrostatic
//! initial pressure, and the resolution of overlaps between bodies.
//!
//! Every fill uses the cell-centred lattice of `floe_kernel::lattice` anchored at the origin:
//! points `(k + ½) Δx` on each axis, one per cell of volume `Δxᴰ` whose centre lies inside the
//! shape. Shapes whose edges lie on multiples of `Δx` hold exactly `area / Δx²` particles and
//! bodies built on the same lattice never come closer than `Δx` to each other.

use crate::{Error, Result};
use floe_kernel::{CellGrid, NeighbourList, Periodicity, Vector, lattice};

/// The lattice points of spacing `dx` in the box `[lo, hi]` (any dimension: a rectangle in
/// 2-D, a box in 3-D), on the global lattice: the box is widened outward to multiples of
/// `dx`, then only the points inside `[lo, hi]` are kept.
///
/// # Errors
/// [`Error::Kernel`] for a non-positive `dx`, an inverted or non-finite box, or too many
/// particles.
///
/// ```
/// use floe_scenario::geometry::fill_box;
/// // 0.3 m × 0.2 m at Δx = 0.1 m: 3 × 2 particles of the box's area.
/// let p = fill_box::<2>([0.0, 0.0].into(), [0.3, 0.2].into(), 0.1).unwrap();
/// assert_eq!(p.len(), 6);
/// // A 3-D box.
/// let q = fill_box::<3>([0.0; 3].into(), [0.2, 0.2, 0.1].into(), 0.05).unwrap();
/// assert_eq!(q.len(), 4 * 4 * 2);
/// ```
pub fn fill_box<const D: usize>(lo: Vector<D>, hi: Vector<D>, dx: f64) -> Result<Vec<Vector<D>>> {
    fill_global(lo, hi, dx, |p| (0..D).all(|k| p[k] > lo[k] && p[k] < hi[k]))
}

/// The global-lattice points in the bounding box `[lo, hi]` for which `inside` holds.
fn fill_global<const D: usize>(
    lo: Vector<D>,
    hi: Vector<D>,
    dx: f64,
    inside: impl Fn(&Vector<D>) -> bool,
) -> Result<Vec<Vector<D>>> {
    if !(dx.is_finite() && dx > 0.0) {
        return Err(Error::invalid(
            "dx",
            dx,
            "the particle spacing must be finite and > 0",
        ));
    }
    // Snap outward to the global lattice (the slack absorbs round-off of exact multiples).
    let snap_lo = lo.map(|v| (v / dx + 1e-9).floor() * dx);
    let snap_hi = hi.map(|v| (v / dx - 1e-9).ceil() * dx);
    let snap_hi = snap_hi.zip_map(&snap_lo, f64::max);
    Ok(lattice::fill_region(snap_lo, snap_hi, dx, inside)?)
}

/// A simple polygon in the plane (vertices in order, either orientation, not closed).
#[derive(Debug, Clone, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vector<2>>,
}

impl Polygon {
    /// A polygon from its vertices.
    ///
    /// # Errors
    /// [`Error::Invalid`] (key `polygon`) for fewer than 3 vertices, a non-finite vertex or
    /// zero area.
    pub fn new(vertices: Vec<Vector<2>>) -> Result<Self> {
        if vertices.len() < 3 {
            return Err(Error::invalid(
                "polygon",
                vertices.len(),
                "needs at least 3 vertices",
            ));
        }
        if let Some(v) = vertices
            .iter()
            .find(|v| !(v[0].is_finite() && v[1].is_finite()))
        {
            return Err(Error::invalid(
                "polygon",
                format!("({}, {})", v[0], v[1]),
                "vertices must be finite",
            ));
        }
        let p = Self { vertices };
        if p.area() == 0.0 {
            return Err(Error::invalid("polygon", 0.0, "area must be > 0"));
        }
        Ok(p)
    }

    /// The vertices.
    pub fn vertices(&self) -> &[Vector<2>] {
        &self.vertices
    }

    /// Area by the shoelace formula `½ |Σ (x_k y_{k+1} − x_{k+1} y_k)|` (m²).
    pub fn area(&self) -> f64 {
        let n = self.vertices.len();
        let twice: f64 = (0..n)
            .map(|k| {
                let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
                a[0] * b[1] - b[0] * a[1]
            })
            .sum();
        0.5 * twice.abs()
    }

    /// Whether `p` lies inside (even–odd crossing rule; points on an edge may go either way).
    pub fn contains(&self, p: &Vector<2>) -> bool {
        let n = self.vertices.len();
        let mut inside = false;
        for k in 0..n {
            let (a, b) = (self.vertices[k], self.vertices[(k + 1) % n]);
            if (a[1] > p[1]) != (b[1] > p[1]) {
                let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
                if p[0] < x {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// The bounding box `(lo, hi)`.
    pub fn bounding_box(&self) -> (Vector<2>, Vector<2>) {
        let lo = self
            .vertices
            .iter()
            .fold(Vector::<2>::repeat(f64::INFINITY), |a, v| a.inf(v));
        let hi = self
            .vertices
            .iter()
            .fold(Vector::<2>::repeat(f64::NEG_INFINITY), |a, v| a.sup(v));
        (lo, hi)
    }

    /// The global-lattice points of spacing `dx` inside the polygon; their count times `dx²`
    /// approaches [`area`](Self::area) as `dx → 0` (error of the order of perimeter × `dx`).
    ///
    /// # Errors
    /// As [`fill_box`].
    ///
    /// ```
    /// use floe_scenario::geometry::Polygon;
    /// let tri = Polygon::new(vec![[0.0, 0.0].into(), [1.0, 0.0].into(), [0.0, 1.0].into()]).unwrap();
    /// assert_eq!(tri.area(), 0.5);
    /// let n = tri.fill(0.01).unwrap().len();
    /// assert!((n as f64 * 1e-4 - 0.5).abs() < 0.01);
    /// ```
    pub fn fill(&self, dx: f64) -> Result<Vec<Vector<2>>> {
        let (lo, hi) = self.bounding_box();
        fill_global(lo, hi, dx, |p| self.contains(p))
    }
}

/// A rectangular tank `[0, length] × [0, height]` (inner faces) with walls `layers`
/// particles thick: floor below `y = 0` (extended under the side walls), a right wall beyond
/// `x = length` and, unless the left side is a paddle, a left wall before `x = 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tank {
    /// Inner length (m).
    pub length: f64,
    /// Height of the side walls (m).
    pub height: f64,
    /// Wall thickness in particle layers (at least the kernel support over `Δx`: 3 for the
    /// cubic spline with `h = 1.3 Δx`).
    pub layers: usize,
    /// Whether the tank has a fixed left wall (`false` when a piston paddle closes it).
    pub left_wall: bool,
}

impl Tank {
    /// The wall particles at spacing `dx`. With `length` and `height` multiples of `dx`
    /// there are `N (L/Δx + 2N) + 2 N H/Δx` of them (`N` layers; one side fewer without the
    /// left wall).
    ///
    /// # Errors
    /// As [`fill_box`].
    ///
    /// ```
    /// use floe_scenario::geometry::Tank;
    /// let t = Tank { length: 1.0, height: 0.5, layers: 3, left_wall: true };
    /// assert_eq!(t.walls(0.1).unwrap().len(), 3 * (10 + 6) + 2 * 3 * 5);
    /// ```
    pub fn walls(&self, dx: f64) -> Result<Vec<Vector<2>>> {
        let t = self.layers as f64 * dx;
        let (l, left) = (self.length, self.left_wall);
        fill_global(
            Vector::<2>::new(-t, -t),
            Vector::<2>::new(l + t, self.height),
            dx,
            |p| p[1] < 0.0 || p[0] > l || (left && p[0] < 0.0),
        )
    }
}

/// A plane beach rising at `angle_deg` from its toe on the floor at `x = toe` towards `+x`:
/// a band of wall particles `layers` thick under the line `y = (x − toe) tan θ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Beach {
    /// Where the slope leaves the floor (m).
    pub toe: f64,
    /// Slope angle (degrees, in (0, 90)).
    pub angle_deg: f64,
    /// Thickness in particle layers, measured normal to the slope.
    pub layers: usize,
}

impl Beach {
    /// Signed distance of `p` below the slope (m): positive under it, negative above.
    pub fn depth_below(&self, p: &Vector<2>) -> f64 {
        let (s, c) = self.angle_deg.to_radians().sin_cos();
        (p[0] - self.toe) * s - p[1] * c
    }

    /// Whether `p` lies above the slope (where water may be).
    pub fn is_above(&self, p: &Vector<2>) -> bool {
        self.depth_below(p) <= 0.0
    }

    /// The wall particles at spacing `dx` between the floor (`y > 0`) and `top`, up to the
    /// right end `x_end`: lattice points at most `layers Δx` below the slope. Their count
    /// times `dx²` approaches the band's area `layers Δx · ℓ` (ℓ the slope's length) up to
    /// the triangles cut at its ends.
    ///
    /// # Errors
    /// As [`fill_box`].
    pub fn walls(&self, dx: f64, x_end: f64, top: f64) -> Result<Vec<Vector<2>>> {
        let t = self.layers as f64 * dx;
        fill_global(
            Vector::<2>::new(self.toe, 0.0),
            Vector::<2>::new(x_end, top),
            dx,
            |p| {
                let d = self.depth_below(p);
                d > 0.0 && d <= t && p[0] < x_end && p[1] > 0.0 && p[1] < top
            },
        )
    }
}

/// A piston paddle: a vertical wall `layers` particles thick whose fluid-side face is at
/// `face` at `t = 0`, from the floor `y = 0` up to `height`. Its particles are the paddle's
/// position at `t = 0`; a [`Motion`](floe_elastic::Motion) then moves them from there (the
/// motions of [`crate::motion`] take the `t = 0` position as the reference).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Paddle {
    /// `x` of the face touching the water at `t = 0` (m).
    pub face: f64,
    /// Top of the paddle (m).
    pub height: f64,
    /// Thickness in particle layers.
    pub layers: usize,
}

impl Paddle {
    /// The paddle's particles at spacing `dx` (`layers × height/Δx` of them).
    ///
    /// # Errors
    /// As [`fill_box`].
    pub fn particles(&self, dx: f64) -> Result<Vec<Vector<2>>> {
        let t = self.layers as f64 * dx;
        fill_box(
            Vector::<2>::new(self.face - t, 0.0),
            Vector::<2>::new(self.face, self.height),
            dx,
        )
    }
}

/// A rectangular plate floating freely on water of depth `depth`, placed at its hydrostatic
/// draft `d = (ρ_s/ρ_w) H` (Archimedes: the weight `ρ_s L H g` equals the displaced water
/// `ρ_w L d g` per unit width).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FloatingPlate {
    /// `x` of the plate's centre (m).
    pub centre: f64,
    /// Length `L` (m).
    pub length: f64,
    /// Thickness `H` (m).
    pub thickness: f64,
    /// Density `ρ_s` (kg/m³).
    pub density: f64,
}

impl FloatingPlate {
    /// The hydrostatic draft `(ρ_s/ρ_w) H` (m) in water of density `water_density`.
    pub fn draft(&self, water_density: f64) -> f64 {
        self.density / water_density * self.thickness
    }

    /// The plate's region `(lo, hi)` floating at its draft on water of depth `depth`.
    pub fn region(&self, depth: f64, water_density: f64) -> (Vector<2>, Vector<2>) {
        let bottom = depth - self.draft(water_density);
        (
            Vector::<2>::new(self.centre - 0.5 * self.length, bottom),
            Vector::<2>::new(self.centre + 0.5 * self.length, bottom + self.thickness),
        )
    }

    /// The plate's particles at spacing `dx` on its own lattice, anchored at the region's
    /// lower-left corner (so that the region's edges are the outer faces of the particles'
    /// cells, whatever the draft), `⌊L/Δx⌋ × ⌊H/Δx⌋` of them.
    ///
    /// # Errors
    /// As [`fill_box`].
    pub fn particles(&self, dx: f64, depth: f64, water_density: f64) -> Result<Vec<Vector<2>>> {
        let (lo, hi) = self.region(depth, water_density);
        Ok(lattice::fill_box(lo, hi, dx)?)
    }
}

/// Hydrostatic pressure `P = ρ g (depth − y)` (zero above `depth`) at each point: the
/// initial pressure of water at rest under a free surface at `y = depth`.
///
/// ```
/// use floe_scenario::geometry::hydrostatic_pressure;
/// let p = hydrostatic_pressure(&[[0.0, 0.2].into(), [0.0, 1.5].into()], 1.0, 1000.0, 9.81);
/// assert!((p[0] - 1000.0 * 9.81 * 0.8).abs() < 1e-9);
/// assert_eq!(p[1], 0.0);
/// ```
pub fn hydrostatic_pressure(
    points: &[Vector<2>],
    depth: f64,
    density: f64,
    gravity: f64,
) -> Vec<f64> {
    points
        .iter()
        .map(|p| density * gravity.abs() * (depth - p[1]).max(0.0))
        .collect()
}

/// Removes the points for which `inside` holds (fluid where a body is); returns how many.
pub fn remove_inside<const D: usize>(
    points: &mut Vec<Vector<D>>,
    inside: impl Fn(&Vector<D>) -> bool,
) -> usize {
    let before = points.len();
    points.retain(|p| !inside(p));
    before - points.len()
}

/// The smallest distance between a point of `a` and a point of `b`, if any pair is closer
/// than `radius` (cell-grid search, `O(|a| + |b|)`); `None` when no pair is.
///
/// # Errors
/// [`Error::Kernel`] for a non-positive radius or non-finite points.
pub fn closest_within<const D: usize>(
    a: &[Vector<D>],
    b: &[Vector<D>],
    radius: f64,
) -> Result<Option<f64>> {
    if a.is_empty() || b.is_empty() {
        return Ok(None);
    }
    let mut grid = CellGrid::new(radius, Periodicity::none())?;
    grid.build(b)?;
    let mut list = NeighbourList::new();
    grid.neighbours_of(a, &mut list)?;
    let mut best: Option<f64> = None;
    for (i, p) in a.iter().enumerate() {
        for &j in list.neighbours(i) {
            let d = (p - b[j as usize]).norm();
            if d < radius {
                best = Some(best.map_or(d, |m: f64| m.min(d)));
            }
        }
    }
    Ok(best)
}

/// Checks that no point of `a` is closer than `limit` to a point of `b`.
///
/// # Errors
/// [`Error::Overlap`] naming both bodies and the distance.
pub fn check_gap<const D: usize>(
    first: &str,
    a: &[Vector<D>],
    second: &str,
    b: &[Vector<D>],
    limit: f64,
) -> Result<()> {
    match closest_within(a, b, limit)? {
        Some(distance) => Err(Error::Overlap {
            first: first.into(),
            second: second.into(),
            distance,
            limit,
        }),
        None => Ok(()),
    }
}
