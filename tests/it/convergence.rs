//! The order and target-resolution estimates of the validation summary
//! (`examples/common/convergence.rs`) against synthetic errors whose answers are known: an
//! exact power law `e = C n^(−p)` (the estimate must recover `p` and `(C/τ)^(1/p)` to rounding),
//! and errors that rise, change sign or were measured once (no number may be invented).

#[path = "../../examples/common/convergence.rs"]
mod estimates;

use approx::assert_relative_eq;
use estimates::{Need, Point, Trend, need, order, trend};
use proptest::prelude::*;

/// Points at resolutions `ns` with errors `errors`.
fn points(ns: &[f64], errors: &[f64]) -> Vec<Point> {
    ns.iter()
        .zip(errors)
        .map(|(&n, &error)| Point { n, error })
        .collect()
}

proptest! {
    /// On an exact power law the observed order is `p` and the resolution for `τ` is
    /// `(C/τ)^(1/p)`, classified by where it falls against the measured range. The
    /// tolerance 1e-9 (relative) covers the rounding of `ln` and `powf` on values up to 1e12.
    #[test]
    fn an_exact_power_law_is_recovered(
        c in 1e-3f64..10.0,
        p in 0.5f64..4.0,
        n0 in 5.0f64..50.0,
        ratio in 1.2f64..3.0,
        target in 1e-5f64..1.0,
        error_sign in prop::sample::select(vec![1.0, -1.0]),
    ) {
        let ns = [n0, n0 * ratio, n0 * ratio * ratio];
        let errors = ns.map(|n| error_sign * c * n.powf(-p));
        // Shuffled input: the estimates sort by resolution themselves.
        let measured = points(&[ns[2], ns[0], ns[1]], &[errors[2], errors[0], errors[1]]);
        match trend(&measured) {
            Trend::Falls { order, monotone } => {
                assert_relative_eq!(order, p, max_relative = 1e-9);
                prop_assert!(monotone);
            }
            other => prop_assert!(false, "trend {other:?} on a power law"),
        }
        let exact = (c / target).powf(1.0 / p);
        match need(&measured, target) {
            Need::Measured { coarsest } => {
                prop_assert!(exact <= n0 * (1.0 + 1e-9));
                prop_assert_eq!(coarsest, n0);
            }
            Need::Bracketed { lo, hi, n } => {
                prop_assert!(lo < exact && exact <= hi * (1.0 + 1e-9));
                assert_relative_eq!(n.expect("same sign"), exact, max_relative = 1e-9);
            }
            Need::Extrapolated { n, factor } => {
                prop_assert!(exact > ns[2]);
                assert_relative_eq!(n, exact, max_relative = 1e-9);
                assert_relative_eq!(factor, exact / ns[2], max_relative = 1e-9);
            }
            other => prop_assert!(false, "{other:?} on a power law"),
        }
    }
}

/// An error that rises with resolution (the shape of the Martin & Moyce front error): no
/// convergence, the target is reported as met only where it was measured to be met.
#[test]
fn a_rising_error_is_not_reached() {
    let measured = points(&[20.0, 40.0, 80.0], &[0.03, 0.04, 0.06]);
    let expected = -(0.06f64 / 0.04).ln() / 2f64.ln();
    match trend(&measured) {
        Trend::DoesNotFall { order } => assert_relative_eq!(order, expected, epsilon = 1e-12),
        other => panic!("trend {other:?}"),
    }
    assert_eq!(
        need(&measured, 0.05),
        Need::NotReached { met_at: Some(40.0) }
    );
    assert_eq!(need(&measured, 0.01), Need::NotReached { met_at: None });
    assert_eq!(need(&measured, 0.1), Need::Measured { coarsest: 20.0 });
}

/// A sign change gives no power law: a bracket without a number, and no extrapolation.
#[test]
fn a_sign_change_gives_no_estimate() {
    let measured = points(&[10.0, 20.0], &[0.02, -0.01]);
    assert_eq!(trend(&measured), Trend::ChangesSign);
    assert_eq!(
        need(&measured, 0.015),
        Need::Bracketed {
            lo: 10.0,
            hi: 20.0,
            n: None
        }
    );
    assert_eq!(need(&measured, 0.005), Need::Unknown);
}

/// One resolution: met or unknown, never estimated.
#[test]
fn one_resolution_is_not_extrapolated() {
    let measured = points(&[12.0], &[3.7e-3]);
    assert_eq!(trend(&measured), Trend::Single);
    assert_eq!(need(&measured, 1e-3), Need::Unknown);
    assert_eq!(need(&measured, 1e-2), Need::Measured { coarsest: 12.0 });
}

/// An error that rises then falls (the oscillating plate's period error, 4–12 across):
/// falling, not monotone, extrapolated with the finest pair's order only.
#[test]
fn a_non_monotone_error_uses_the_finest_pair() {
    let ns = [4.0, 6.0, 8.0, 10.0, 12.0];
    let measured = points(&ns, &[0.018, 0.025, 0.022, 0.019, 0.016]);
    let p = order(measured[3], measured[4]);
    assert_relative_eq!(p, (0.019f64 / 0.016).ln() / 1.2f64.ln(), epsilon = 1e-12);
    assert_eq!(
        trend(&measured),
        Trend::Falls {
            order: p,
            monotone: false
        }
    );
    let n = 12.0 * 1.6f64.powf(1.0 / p);
    match need(&measured, 0.01) {
        Need::Extrapolated { n: got, factor } => {
            assert_relative_eq!(got, n, max_relative = 1e-12);
            assert_relative_eq!(factor, n / 12.0, max_relative = 1e-12);
        }
        other => panic!("{other:?}"),
    }
}
