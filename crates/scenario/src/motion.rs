//! Prescribed motions of walls ([`floe_elastic::Motion`]): the paper's piston (eq. 15), a
//! sinusoid ramped in over a number of periods, a time series read from CSV. A scene hands
//! its piston's motion to `floe_coupling::SimulationBuilder::moving_wall`.
//!
//! Convention: every motion here is a horizontal translation (axis 0) and takes the
//! particle's position at `t = 0` as its reference, `position(X, 0) = X`. A paddle is
//! therefore built where it stands at `t = 0`.

use crate::{Error, Result};
use floe_elastic::Motion;
use floe_kernel::Vector;
use std::f64::consts::PI;
use std::path::Path;

/// The unit vector of axis 0.
fn e0<const D: usize>() -> Vector<D> {
    let mut e = Vector::<D>::zeros();
    e[0] = 1.0;
    e
}

/// The paper's piston wave-maker (eq. 15), `x(t) = S cos(2πt/T − π)` about its mean
/// position. It starts at `x = −S` with zero velocity, so a particle whose `t = 0` position
/// is `X` moves as
///
/// `X + (x(t) + S) e₀ = X + S (1 − cos ωt) e₀`,  velocity `S ω sin(ωt) e₀`,  `ω = 2π/T`:
///
/// the paddle's mean position is `S` ahead of where it is built, and its stroke spans
/// `[X, X + 2S]`.
///
/// ```
/// use floe_elastic::Motion;
/// use floe_scenario::motion::PaperPiston;
/// let p = PaperPiston { stroke: 0.1, period: 1.5 };
/// let x0 = floe_kernel::Vector::<2>::new(0.0, 0.5);
/// assert_eq!(p.position(&x0, 0.0), x0);
/// assert!((p.position(&x0, 0.75)[0] - 0.2).abs() < 1e-12); // half a period: x = +S
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PaperPiston {
    /// Stroke amplitude `S` (m).
    pub stroke: f64,
    /// Period `T` (s).
    pub period: f64,
}

impl<const D: usize> Motion<D> for PaperPiston {
    fn position(&self, reference: &Vector<D>, t: f64) -> Vector<D> {
        let w = 2.0 * PI / self.period;
        reference + e0::<D>() * (self.stroke * (1.0 - (w * t).cos()))
    }

    fn velocity(&self, _reference: &Vector<D>, t: f64) -> Vector<D> {
        let w = 2.0 * PI / self.period;
        e0::<D>() * (self.stroke * w * (w * t).sin())
    }
}

/// A sinusoid `x(t) = r(t) S sin(ωt)` ramped in over `N` periods by
/// `r(t) = ½ (1 − cos(π t / (N T)))` for `t < N T`, `r = 1` after: it starts at rest at its
/// reference with zero velocity and acceleration-free jerk, so the fluid is not shocked.
/// Velocity `ṙ S sin ωt + r S ω cos ωt`, `ṙ = (π / (2 N T)) sin(π t / (N T))`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampedSinusoid {
    /// Amplitude `S` (m).
    pub amplitude: f64,
    /// Period `T` (s).
    pub period: f64,
    /// Ramp length `N` in periods (`0`: no ramp).
    pub ramp_periods: f64,
}

impl RampedSinusoid {
    /// `(r, ṙ)` at `t`.
    fn ramp(&self, t: f64) -> (f64, f64) {
        let t_ramp = self.ramp_periods * self.period;
        if t_ramp <= 0.0 || t >= t_ramp {
            (1.0, 0.0)
        } else if t <= 0.0 {
            (0.0, 0.0)
        } else {
            let a = PI * t / t_ramp;
            (0.5 * (1.0 - a.cos()), 0.5 * PI / t_ramp * a.sin())
        }
    }
}

impl<const D: usize> Motion<D> for RampedSinusoid {
    fn position(&self, reference: &Vector<D>, t: f64) -> Vector<D> {
        let (r, _) = self.ramp(t);
        let w = 2.0 * PI / self.period;
        reference + e0::<D>() * (r * self.amplitude * (w * t).sin())
    }

    fn velocity(&self, _reference: &Vector<D>, t: f64) -> Vector<D> {
        let (r, dr) = self.ramp(t);
        let w = 2.0 * PI / self.period;
        e0::<D>() * (self.amplitude * (dr * (w * t).sin() + r * w * (w * t).cos()))
    }
}

/// A displacement time series `x(t_k)` (axis 0), interpolated by the cubic Hermite spline
/// through the samples with the three-point slopes of Fornberg (non-uniform central
/// differences; one-sided at the ends): `C¹`, exact for quadratics, and its velocity is the
/// analytic derivative of the interpolated position. The displacement is taken relative to
/// the first sample (a particle is at its reference at `t₀`); before `t₀` and after the last
/// sample the wall holds still.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeSeries {
    times: Vec<f64>,
    values: Vec<f64>,
    slopes: Vec<f64>,
}

impl TimeSeries {
    /// A series from its samples.
    ///
    /// # Errors
    /// [`Error::TimeSeries`] (path `<samples>`) for fewer than 2 samples, different lengths,
    /// non-finite values or times that do not increase strictly.
    pub fn new(times: Vec<f64>, values: Vec<f64>) -> Result<Self> {
        let bad = |line, message: String| Error::TimeSeries {
            path: "<samples>".into(),
            line,
            message,
        };
        if times.len() != values.len() {
            return Err(bad(
                0,
                format!("{} times but {} values", times.len(), values.len()),
            ));
        }
        if times.len() < 2 {
            return Err(bad(
                0,
                format!("needs at least 2 samples, got {}", times.len()),
            ));
        }
        for (k, (t, v)) in times.iter().zip(&values).enumerate() {
            if !(t.is_finite() && v.is_finite()) {
                return Err(bad(k + 1, format!("sample ({t}, {v}) is not finite")));
            }
            if k > 0 && *t <= times[k - 1] {
                return Err(bad(
                    k + 1,
                    format!("time {t} does not increase (previous {})", times[k - 1]),
                ));
            }
        }
        let n = times.len();
        let slopes = (0..n)
            .map(|k| {
                let (a, b, c) = match k {
                    0 if n == 2 => return (values[1] - values[0]) / (times[1] - times[0]),
                    0 => (0, 1, 2),
                    _ if k == n - 1 && n == 2 => {
                        return (values[1] - values[0]) / (times[1] - times[0]);
                    }
                    _ if k == n - 1 => (n - 3, n - 2, n - 1),
                    _ => (k - 1, k, k + 1),
                };
                three_point_slope(
                    [times[a], times[b], times[c]],
                    [values[a], values[b], values[c]],
                    times[k],
                )
            })
            .collect();
        Ok(Self {
            times,
            values,
            slopes,
        })
    }

    /// Reads a series from CSV: two columns `t, x` (s, m), `#` comments and blank lines
    /// skipped, one optional non-numeric header line first.
    ///
    /// # Errors
    /// [`Error::Io`] if the file cannot be read; [`Error::TimeSeries`] naming the line for
    /// a row without exactly two columns, a non-numeric value, and the errors of
    /// [`new`](Self::new).
    pub fn from_csv(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        Self::parse_csv(&text, &path.display().to_string())
    }

    /// Parses CSV text as [`from_csv`](Self::from_csv); `name` names the source in errors.
    ///
    /// # Errors
    /// As [`from_csv`](Self::from_csv).
    ///
    /// ```
    /// use floe_scenario::motion::TimeSeries;
    /// let s = TimeSeries::parse_csv("t,x\n0,0\n1,0.5\n2,1\n", "inline").unwrap();
    /// assert_eq!(s.displacement(1.5), 0.75);
    /// assert!(TimeSeries::parse_csv("t,x\n0,0\n1,abc\n", "inline").is_err());
    /// ```
    pub fn parse_csv(text: &str, name: &str) -> Result<Self> {
        let bad = |line, message: String| Error::TimeSeries {
            path: name.into(),
            line,
            message,
        };
        let (mut times, mut values) = (Vec::new(), Vec::new());
        let mut header_seen = false;
        for (k, raw) in text.lines().enumerate() {
            let line = raw.trim();
            if line.is_empty() || line.starts_with('#') {
                continue;
            }
            let cols: Vec<&str> = line.split(',').map(str::trim).collect();
            if cols.len() != 2 {
                return Err(bad(
                    k + 1,
                    format!("expected 2 columns (t, x), found {}", cols.len()),
                ));
            }
            match (cols[0].parse::<f64>(), cols[1].parse::<f64>()) {
                (Ok(t), Ok(x)) => {
                    times.push(t);
                    values.push(x);
                }
                _ if !header_seen && times.is_empty() => header_seen = true,
                _ => return Err(bad(k + 1, format!("'{line}' is not two numbers"))),
            }
        }
        Self::new(times, values).map_err(|e| match e {
            Error::TimeSeries { line, message, .. } => bad(line, message),
            other => other,
        })
    }

    /// The segment index `k` with `t_k ≤ t < t_{k+1}` (clamped).
    fn segment(&self, t: f64) -> usize {
        self.times
            .partition_point(|&s| s <= t)
            .clamp(1, self.times.len() - 1)
            - 1
    }

    /// The interpolated displacement relative to the first sample (m).
    pub fn displacement(&self, t: f64) -> f64 {
        let n = self.times.len();
        let t = t.clamp(self.times[0], self.times[n - 1]);
        let (_, s, [y0, y1, m0, m1]) = self.local(t);
        let h00 = (1.0 + 2.0 * s) * (1.0 - s) * (1.0 - s);
        let h10 = s * (1.0 - s) * (1.0 - s);
        let h01 = s * s * (3.0 - 2.0 * s);
        let h11 = s * s * (s - 1.0);
        h00 * y0 + h10 * m0 + h01 * y1 + h11 * m1 - self.values[0]
    }

    /// The derivative of [`displacement`](Self::displacement) (m/s); zero outside the series.
    pub fn rate(&self, t: f64) -> f64 {
        let n = self.times.len();
        if t < self.times[0] || t > self.times[n - 1] {
            return 0.0;
        }
        let (h, s, [y0, y1, m0, m1]) = self.local(t);
        let d00 = 6.0 * s * (s - 1.0);
        let d10 = (1.0 - s) * (1.0 - 3.0 * s);
        let d01 = -d00;
        let d11 = s * (3.0 * s - 2.0);
        (d00 * y0 + d10 * m0 + d01 * y1 + d11 * m1) / h
    }

    /// For `t` in segment `k`: its length `h`, the unit coordinate `s` of `t`, and the
    /// Hermite data `[y_k, y_{k+1}, h m_k, h m_{k+1}]`.
    fn local(&self, t: f64) -> (f64, f64, [f64; 4]) {
        let k = self.segment(t);
        let h = self.times[k + 1] - self.times[k];
        let data = [
            self.values[k],
            self.values[k + 1],
            self.slopes[k] * h,
            self.slopes[k + 1] * h,
        ];
        (h, (t - self.times[k]) / h, data)
    }
}

/// The derivative at `t` of the quadratic through three points (Lagrange form).
fn three_point_slope(ts: [f64; 3], ys: [f64; 3], t: f64) -> f64 {
    let [t0, t1, t2] = ts;
    let [y0, y1, y2] = ys;
    y0 * ((t - t1) + (t - t2)) / ((t0 - t1) * (t0 - t2))
        + y1 * ((t - t0) + (t - t2)) / ((t1 - t0) * (t1 - t2))
        + y2 * ((t - t0) + (t - t1)) / ((t2 - t0) * (t2 - t1))
}

impl<const D: usize> Motion<D> for TimeSeries {
    fn position(&self, reference: &Vector<D>, t: f64) -> Vector<D> {
        reference + e0::<D>() * self.displacement(t)
    }

    fn velocity(&self, _reference: &Vector<D>, t: f64) -> Vector<D> {
        e0::<D>() * self.rate(t)
    }
}
