//! Motions: velocity is the time derivative of position (central finite differences with
//! their truncation bound), the paper's piston starts at rest at its reference, the CSV series
//! is exact for quadratics and its errors are typed.

use approx::assert_relative_eq;
use floe_elastic::Motion;
use floe_kernel::Vector;
use floe_scenario::Error;
use floe_scenario::motion::{PaperPiston, RampedSinusoid, TimeSeries};
use std::f64::consts::PI;

/// Largest `|v(t) − (x(t+h) − x(t−h))/2h|` over `times`. The central difference errs by
/// `x'''(ξ) h²/6`; callers bound `|x'''|` analytically.
fn fd_error(m: &dyn Motion<2>, times: impl Iterator<Item = f64>, h: f64) -> f64 {
    let r = Vector::<2>::new(0.3, 0.7);
    times
        .map(|t| {
            let fd = (m.position(&r, t + h) - m.position(&r, t - h)) / (2.0 * h);
            (m.velocity(&r, t) - fd).norm()
        })
        .fold(0.0, f64::max)
}

/// Round-off of the central difference of positions of order 1 m at step `h`.
fn roundoff(h: f64) -> f64 {
    8.0 * f64::EPSILON / h
}

#[test]
fn paper_piston_velocity_is_derivative_and_starts_at_rest() {
    let p = PaperPiston {
        stroke: 0.1,
        period: 1.5,
    };
    let w = 2.0 * PI / 1.5;
    let h = 1e-4;
    // |x'''| ≤ S ω³.
    let bound = 0.1 * w.powi(3) * h * h / 6.0 + roundoff(h);
    let err = fd_error(&p, (0..300).map(|k| k as f64 * 0.01), h);
    assert!(err <= bound, "{err} > {bound}");
    let r = Vector::<2>::new(0.0, 0.4);
    assert_eq!(Motion::<2>::position(&p, &r, 0.0), r);
    assert_eq!(Motion::<2>::velocity(&p, &r, 0.0), Vector::<2>::zeros());
    // eq. 15 about its mean position r + S: x(t) = S cos(2πt/T − π).
    for t in [0.1, 0.5, 0.75, 1.2, 7.3] {
        let x = Motion::<2>::position(&p, &r, t)[0] - (r[0] + 0.1);
        assert_relative_eq!(x, 0.1 * (2.0 * PI * t / 1.5 - PI).cos(), epsilon = 1e-14);
    }
}

#[test]
fn ramped_sinusoid_velocity_is_derivative() {
    let m = RampedSinusoid {
        amplitude: 0.1,
        period: 1.5,
        ramp_periods: 3.0,
    };
    let (w, a) = (2.0 * PI / 1.5, PI / 4.5);
    let h = 1e-4;
    // Leibniz: |(r s)'''| ≤ Σ C(3,k) |r^(k)| |s^(3−k)| ≤ S (a + ω)³ with |r^(k)| ≤ a^k.
    // The ramp's second derivative jumps at t = N T = 4.5 s: stay h away from it.
    let bound = 0.1 * (a + w).powi(3) * h * h / 6.0 + roundoff(h);
    let times = (0..1000)
        .map(|k| k as f64 * 0.0091)
        .filter(|t| (t - 4.5).abs() > 2.0 * h);
    let err = fd_error(&m, times, h);
    assert!(err <= bound, "{err} > {bound}");
    let r = Vector::<2>::zeros();
    assert_eq!(Motion::<2>::position(&m, &r, 0.0), r);
    assert_eq!(Motion::<2>::velocity(&m, &r, 0.0), Vector::<2>::zeros());
    // Fully ramped: the plain sinusoid.
    assert_relative_eq!(
        Motion::<2>::position(&m, &r, 5.0)[0],
        0.1 * (w * 5.0).sin(),
        epsilon = 1e-14
    );
}

/// The spline with three-point slopes reproduces a quadratic exactly (position and
/// velocity) on non-uniform samples, and its velocity is the derivative of its position.
#[test]
fn time_series_exact_for_quadratics_and_consistent() {
    let times: Vec<f64> = (0..12)
        .map(|k| 0.1 * k as f64 + 0.013 * (k * k) as f64)
        .collect();
    let f = |t: f64| 3.0 * t * t - t + 0.25;
    let s = TimeSeries::new(times.clone(), times.iter().map(|&t| f(t)).collect()).unwrap();
    let t_end = *times.last().unwrap();
    for k in 0..500 {
        let t = times[0] + (t_end - times[0]) * k as f64 / 499.0;
        assert_relative_eq!(s.displacement(t), f(t) - f(times[0]), epsilon = 1e-12);
        assert_relative_eq!(s.rate(t), 6.0 * t - 1.0, epsilon = 1e-10);
    }
    // A sine: velocity against the difference of positions, away from the samples (the
    // spline is cubic on each segment, |x'''| ≤ 6 (|Δy| + |m| Δt)/Δt³ ≲ 50 here).
    let dt = 0.1;
    let ts: Vec<f64> = (0..60).map(|k| k as f64 * dt).collect();
    let s = TimeSeries::new(ts.clone(), ts.iter().map(|t| t.sin()).collect()).unwrap();
    let h = 1e-5;
    let bound = 50.0 * h * h / 6.0 + roundoff(h);
    let times = (0..580).map(|k| 0.0537 + k as f64 * 0.01).filter(|t| {
        let frac = (t / dt).fract();
        frac > 1e-3 && frac < 1.0 - 1e-3
    });
    let err = fd_error(&s, times, h);
    assert!(err <= bound, "{err} > {bound}");
    // Outside the series the wall holds still.
    assert_eq!(s.rate(10.0), 0.0);
    assert_relative_eq!(s.displacement(10.0), ts[59].sin(), epsilon = 1e-15);
}

#[test]
fn time_series_csv_errors_are_typed() {
    let line_of = |text: &str| match TimeSeries::parse_csv(text, "test.csv") {
        Err(Error::TimeSeries { path, line, .. }) => {
            assert_eq!(path, "test.csv");
            line
        }
        other => panic!("expected a TimeSeries error, got {other:?}"),
    };
    assert_eq!(line_of("t,x\n0,0\n1,abc\n"), 3);
    assert_eq!(line_of("0,0\n1,2,3\n"), 2);
    assert_eq!(line_of("0,0\n1,1\n1,2\n"), 3);
    assert_eq!(line_of("t,x\n0,0\n"), 0);
    assert_eq!(line_of("0,0\n1,inf\n"), 2);
    assert!(matches!(
        TimeSeries::from_csv(std::path::Path::new("/nonexistent/floe.csv")),
        Err(Error::Io { .. })
    ));
    // Comments and a header are fine.
    let ok = TimeSeries::parse_csv("# piston\nt,x\n0,0\n\n1,0.1\n2,0.4\n", "ok.csv").unwrap();
    assert_relative_eq!(ok.displacement(2.0), 0.4);
}
