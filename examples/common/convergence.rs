//! Observed order of convergence and the resolution an error target needs, from errors
//! measured at a few resolutions (used by `examples/validation_summary.rs`, tested by
//! `tests/it/convergence.rs`).
//!
//! A resolution `n` is a number of particles across a case's length scale (so `n ∝ 1/Δx`).
//! Between two resolutions `n_a < n_b` with errors `e_a`, `e_b` of the same sign, the
//! observed order is the exponent of the power law `|e| = C n^(−p)` through both points,
//!
//! `p = ln(|e_a| / |e_b|) / ln(n_b / n_a)`
//!
//! (the observed order of Roache, *Verification and Validation in Computational Science and
//! Engineering*, 1998, §5.4, for a grid ratio `n_b/n_a` that need not be 2). The resolution
//! of an error target `τ` on that power law is
//!
//! `n_τ = n_b (|e_b| / τ)^(1/p)`.
//!
//! Nothing is estimated where the power law does not describe the data: one resolution, an
//! error that changes sign, or an error that does not fall at the finest refinement.

/// One measurement: the resolution and the (signed) relative error there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Particles across the case's length scale.
    pub n: f64,
    /// Relative error, signed as the study wrote it (the estimates use `|error|`).
    pub error: f64,
}

/// How the error behaves under refinement.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Trend {
    /// One resolution only.
    Single,
    /// The error changes sign between two resolutions: no power law holds.
    ChangesSign,
    /// `|e|` falls at the finest refinement, with the observed `order` of that pair (> 0);
    /// `monotone` when it fell at every refinement.
    Falls {
        /// Observed order of the finest pair.
        order: f64,
        /// `|e|` fell at every refinement, not only the finest.
        monotone: bool,
    },
    /// `|e|` does not fall at the finest refinement (observed `order ≤ 0`): no convergence is
    /// seen.
    DoesNotFall {
        /// Observed order of the finest pair (≤ 0).
        order: f64,
    },
}

/// The resolution an error target needs, as far as the measurements tell.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Need {
    /// Every measured resolution meets the target; `coarsest` is the coarsest measured one
    /// (nothing is claimed below it).
    Measured {
        /// The coarsest measured resolution.
        coarsest: f64,
    },
    /// The target is missed at `lo` and met at `hi` and at every measured resolution finer
    /// than `hi`; `n` is the power law through those two points (`None` where the error
    /// changes sign between them).
    Bracketed {
        /// The finest measured resolution that misses the target.
        lo: f64,
        /// The next finer measured resolution, which meets it.
        hi: f64,
        /// The estimate between them.
        n: Option<f64>,
    },
    /// The finest measured resolution misses the target; `n` is extrapolated with the
    /// finest pair's order, `factor = n / n_finest`.
    Extrapolated {
        /// The estimated resolution.
        n: f64,
        /// How far beyond the finest measured resolution it lies.
        factor: f64,
    },
    /// The finest measured resolution misses the target and the error does not fall there;
    /// `met_at` is the finest resolution that met it, if any.
    NotReached {
        /// The finest measured resolution that met the target.
        met_at: Option<f64>,
    },
    /// The finest resolution misses the target and no estimate is possible: one resolution,
    /// or the error changes sign at the finest refinement.
    Unknown,
}

/// The observed order between two measurements (`a` the coarser): `ln(|e_a|/|e_b|) /
/// ln(n_b/n_a)`.
pub fn order(a: Point, b: Point) -> f64 {
    (a.error.abs() / b.error.abs()).ln() / (b.n / a.n).ln()
}

/// The points sorted by resolution, coarsest first.
fn sorted(points: &[Point]) -> Vec<Point> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a.n.total_cmp(&b.n));
    p
}

/// Whether two errors have opposite signs (a zero has either sign).
fn opposite(a: Point, b: Point) -> bool {
    a.error * b.error < 0.0
}

/// The trend of `points` (any order) under refinement.
pub fn trend(points: &[Point]) -> Trend {
    let p = sorted(points);
    if p.len() < 2 {
        return Trend::Single;
    }
    if p.windows(2).any(|w| opposite(w[0], w[1])) {
        return Trend::ChangesSign;
    }
    let last = order(p[p.len() - 2], p[p.len() - 1]);
    if last > 0.0 {
        let monotone = p.windows(2).all(|w| order(w[0], w[1]) > 0.0);
        Trend::Falls {
            order: last,
            monotone,
        }
    } else {
        Trend::DoesNotFall { order: last }
    }
}

/// The resolution at which the power law through `a` and `b` reaches `target`.
fn on_power_law(a: Point, b: Point, target: f64) -> f64 {
    b.n * (b.error.abs() / target).powf(1.0 / order(a, b))
}

/// The resolution `points` (any order, at least one) need for `|error| ≤ target`.
pub fn need(points: &[Point], target: f64) -> Need {
    let p = sorted(points);
    let meets = |q: &Point| q.error.abs() <= target;
    let Some(k) = p.iter().rposition(|q| !meets(q)) else {
        return Need::Measured { coarsest: p[0].n };
    };
    if k + 1 < p.len() {
        let (lo, hi) = (p[k], p[k + 1]);
        let n = (!opposite(lo, hi)).then(|| on_power_law(lo, hi, target));
        return Need::Bracketed {
            lo: lo.n,
            hi: hi.n,
            n,
        };
    }
    match trend(&p[p.len().saturating_sub(2)..]) {
        Trend::Falls { .. } => {
            let (a, b) = (p[k - 1], p[k]);
            let n = on_power_law(a, b, target);
            Need::Extrapolated { n, factor: n / b.n }
        }
        Trend::DoesNotFall { .. } => Need::NotReached {
            met_at: p.iter().rev().find(|q| meets(q)).map(|q| q.n),
        },
        Trend::Single | Trend::ChangesSign => Need::Unknown,
    }
}
