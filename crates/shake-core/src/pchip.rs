//! Monotone piecewise cubic Hermite interpolation (PCHIP, Fritsch–Carlson),
//! the interpolation of measured mount tables (storage stiffness and loss
//! angle against frequency).
//!
//! On each interval `[x_k, x_k+1]` (width `h_k`, secant `delta_k =
//! (y_k+1 - y_k) / h_k`) the interpolant is the cubic Hermite polynomial
//! through `(x_k, y_k)`, `(x_k+1, y_k+1)` with slopes `d_k`, `d_k+1`:
//!
//! - interior slopes: `d_k = 0` where the secants change sign or one is zero
//!   (a local extremum of the data stays one of the interpolant), otherwise
//!   the weighted harmonic mean
//!   `(w1 + w2) / (w1 / delta_k-1 + w2 / delta_k)`, `w1 = 2 h_k + h_k-1`,
//!   `w2 = h_k + 2 h_k-1` (Fritsch–Butland weights, as in SciPy's
//!   `PchipInterpolator`);
//! - end slopes: the one-sided three-point estimate, set to 0 when its sign
//!   differs from the end secant and limited to `3 delta` when the secants
//!   change sign;
//! - two points: the straight line.
//!
//! Invariants (tested): the interpolant passes through every knot, is `C1`,
//! reproduces straight lines exactly, is monotone wherever the data are
//! (no overshoot between knots), and for smooth data converges with the
//! knot spacing. Outside `[x_0, x_n-1]` [`Pchip::eval`] holds the end value;
//! whether a caller may go there is the caller's rule.

/// A PCHIP interpolant of `y(x)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Pchip {
    x: Vec<f64>,
    y: Vec<f64>,
    d: Vec<f64>,
}

impl Pchip {
    /// The interpolant through `(x[k], y[k])`. `x` must be strictly
    /// increasing and every value finite, with at least two points and as
    /// many `y` as `x`; the error says which rule is broken.
    pub fn new(x: Vec<f64>, y: Vec<f64>) -> Result<Self, String> {
        let n = x.len();
        if n < 2 {
            return Err(format!("needs at least two points, got {n}"));
        }
        if y.len() != n {
            return Err(format!(
                "needs as many values as points: {} and {n}",
                y.len()
            ));
        }
        if let Some(v) = x.iter().chain(&y).find(|v| !v.is_finite()) {
            return Err(format!("values must be finite, got {v}"));
        }
        if let Some(k) = (1..n).find(|&k| x[k] <= x[k - 1]) {
            return Err(format!(
                "points must be strictly increasing: {} after {}",
                x[k],
                x[k - 1]
            ));
        }
        let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
        let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
        let mut d = vec![0.0; n];
        if n == 2 {
            d[0] = delta[0];
            d[1] = delta[0];
        } else {
            for k in 1..n - 1 {
                let (a, b) = (delta[k - 1], delta[k]);
                if a * b > 0.0 {
                    let w1 = 2.0 * h[k] + h[k - 1];
                    let w2 = h[k] + 2.0 * h[k - 1];
                    d[k] = (w1 + w2) / (w1 / a + w2 / b);
                }
            }
            d[0] = end_slope(h[0], h[1], delta[0], delta[1]);
            d[n - 1] = end_slope(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
        }
        Ok(Self { x, y, d })
    }

    /// The knots `x`.
    pub fn knots(&self) -> &[f64] {
        &self.x
    }

    /// The values at the knots.
    pub fn values(&self) -> &[f64] {
        &self.y
    }

    /// `[x_0, x_n-1]`.
    pub fn range(&self) -> (f64, f64) {
        (self.x[0], self.x[self.x.len() - 1])
    }

    /// The interpolant at `t`; the end value outside the knots' range.
    /// Allocates nothing (binary search for the interval).
    pub fn eval(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t <= self.x[0] {
            return self.y[0];
        }
        if t >= self.x[n - 1] {
            return self.y[n - 1];
        }
        // x[k] <= t < x[k + 1]
        let k = self.x.partition_point(|&v| v <= t) - 1;
        let h = self.x[k + 1] - self.x[k];
        let s = (t - self.x[k]) / h;
        let (s2, s3) = (s * s, s * s * s);
        let h00 = 2.0 * s3 - 3.0 * s2 + 1.0;
        let h10 = s3 - 2.0 * s2 + s;
        let h01 = -2.0 * s3 + 3.0 * s2;
        let h11 = s3 - s2;
        h00 * self.y[k] + h * h10 * self.d[k] + h01 * self.y[k + 1] + h * h11 * self.d[k + 1]
    }
}

impl Pchip {
    /// The interpolant's slope `dy/dx` at `t` within the knots' range (at
    /// or beyond an end: that end's slope). Allocates nothing.
    pub fn slope(&self, t: f64) -> f64 {
        let n = self.x.len();
        if t <= self.x[0] {
            return self.d[0];
        }
        if t >= self.x[n - 1] {
            return self.d[n - 1];
        }
        let k = self.x.partition_point(|&v| v <= t) - 1;
        let h = self.x[k + 1] - self.x[k];
        let s = (t - self.x[k]) / h;
        let s2 = s * s;
        // Derivatives of the Hermite basis with respect to s, over h.
        let dh00 = 6.0 * s2 - 6.0 * s;
        let dh10 = 3.0 * s2 - 4.0 * s + 1.0;
        let dh01 = -6.0 * s2 + 6.0 * s;
        let dh11 = 3.0 * s2 - 2.0 * s;
        (dh00 * self.y[k] + dh01 * self.y[k + 1]) / h + dh10 * self.d[k] + dh11 * self.d[k + 1]
    }
}

/// The shape-preserving three-point end slope (`h0`, `delta0` of the end
/// interval, `h1`, `delta1` of its neighbour).
fn end_slope(h0: f64, h1: f64, delta0: f64, delta1: f64) -> f64 {
    let d = ((2.0 * h0 + h1) * delta0 - h0 * delta1) / (h0 + h1);
    if d.signum() != delta0.signum() || delta0 == 0.0 {
        0.0
    } else if delta0.signum() != delta1.signum() && d.abs() > 3.0 * delta0.abs() {
        3.0 * delta0
    } else {
        d
    }
}

#[cfg(test)]
mod tests {
    //! PCHIP invariants: knots reproduced, lines exact, monotone data give a
    //! monotone interpolant without overshoot, C1 at the knots, extrema of the
    //! data stay flat, and smooth data converge with the knot spacing.
    use super::*;

    #[test]
    fn slope_is_the_derivative_of_eval() {
        let p = Pchip::new(
            vec![-2.0, -0.5, 0.0, 0.7, 1.5, 3.0],
            vec![-9.0, -1.0, 0.0, 0.4, 2.5, 14.0],
        )
        .unwrap();
        let h = 1e-6;
        for i in 0..=200 {
            let t = -1.99 + 4.98 * i as f64 / 200.0;
            let fd = (p.eval(t + h) - p.eval(t - h)) / (2.0 * h);
            assert!(
                (p.slope(t) - fd).abs() <= 1e-6 * (1.0 + fd.abs()),
                "t {t}: {} vs {fd}",
                p.slope(t)
            );
        }
        // At a knot the slope is the knot's Hermite slope from either side (C1).
        for &t in &[-0.5, 0.0, 0.7, 1.5] {
            let (l, r) = (p.slope(t - 1e-12), p.slope(t));
            assert!((l - r).abs() <= 1e-6 * (1.0 + r.abs()), "{t}: {l} vs {r}");
        }
    }

    fn fine(p: &Pchip, n: usize) -> Vec<(f64, f64)> {
        let (a, b) = p.range();
        (0..=n)
            .map(|i| {
                let t = a + (b - a) * i as f64 / n as f64;
                (t, p.eval(t))
            })
            .collect()
    }

    #[test]
    fn passes_through_every_knot() {
        let x = vec![0.0, 0.5, 2.0, 2.1, 7.0];
        let y = vec![1.0, -3.0, 4.0, 4.0, 0.5];
        let p = Pchip::new(x.clone(), y.clone()).unwrap();
        for (xi, yi) in x.iter().zip(&y) {
            assert_eq!(p.eval(*xi), *yi);
        }
    }

    #[test]
    fn straight_lines_are_exact() {
        let x = vec![0.1, 0.3, 1.0, 4.0, 4.5, 10.0];
        let y: Vec<f64> = x.iter().map(|v| 3.0 * v - 2.0).collect();
        let p = Pchip::new(x, y).unwrap();
        for (t, v) in fine(&p, 1000) {
            assert!((v - (3.0 * t - 2.0)).abs() < 1e-12, "{t}: {v}");
        }
    }

    #[test]
    fn monotone_data_stay_monotone_and_bounded() {
        // Steep rise then plateau: a natural cubic spline overshoots here.
        let x = vec![0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0];
        let y = vec![1.0, 1.1, 1.2, 5.0, 9.0, 9.05, 9.1];
        let p = Pchip::new(x, y).unwrap();
        let pts = fine(&p, 6000);
        for w in pts.windows(2) {
            assert!(w[1].1 >= w[0].1 - 1e-12, "not monotone at {}", w[0].0);
        }
        assert!(pts.iter().all(|&(_, v)| (1.0..=9.1).contains(&v)));
        // Decreasing data too.
        let p = Pchip::new(vec![0.0, 1.0, 3.0, 3.5], vec![4.0, 3.9, 0.2, 0.1]).unwrap();
        for w in fine(&p, 3000).windows(2) {
            assert!(w[1].1 <= w[0].1 + 1e-12);
        }
    }

    #[test]
    fn extremum_of_the_data_is_kept_flat() {
        let p = Pchip::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0]).unwrap();
        assert!(fine(&p, 2000).iter().all(|&(_, v)| v <= 1.0 + 1e-15));
        assert_eq!(p.d[1], 0.0);
    }

    #[test]
    fn first_derivative_is_continuous_at_knots() {
        let x = vec![0.0, 0.7, 1.5, 2.0, 3.7];
        let y = vec![0.0, 0.4, 1.9, 2.0, 5.0];
        let p = Pchip::new(x.clone(), y).unwrap();
        let e = 1e-7;
        for &k in &x[1..4] {
            let left = (p.eval(k) - p.eval(k - e)) / e;
            let right = (p.eval(k + e) - p.eval(k)) / e;
            assert!(
                (left - right).abs() < 1e-5 * left.abs().max(1.0),
                "{k}: {left} {right}"
            );
        }
    }

    #[test]
    fn smooth_data_converge_with_the_spacing() {
        // A monotone smooth curve: the error falls at least ~h^3 (PCHIP's
        // order is 3 away from flat spots); halving h twice gains > 16x.
        let f = |t: f64| (1.0 + t).ln() + 0.3 * t;
        let err = |n: usize| {
            let x: Vec<f64> = (0..=n).map(|i| 4.0 * i as f64 / n as f64).collect();
            let y = x.iter().map(|&t| f(t)).collect();
            let p = Pchip::new(x, y).unwrap();
            fine(&p, 4000)
                .iter()
                .map(|&(t, v)| (v - f(t)).abs())
                .fold(0.0, f64::max)
        };
        let (e1, e2) = (err(10), err(40));
        assert!(e1 > 0.0 && e2 < e1 / 16.0, "{e1} -> {e2}");
        assert!(e2 < 1e-4);
    }

    #[test]
    fn holds_end_values_outside_and_rejects_bad_knots() {
        let p = Pchip::new(vec![1.0, 2.0], vec![5.0, 7.0]).unwrap();
        assert_eq!(p.eval(0.0), 5.0);
        assert_eq!(p.eval(9.0), 7.0);
        assert_eq!(p.eval(1.5), 6.0);
        assert!(Pchip::new(vec![1.0], vec![1.0]).is_err());
        assert!(Pchip::new(vec![1.0, 1.0], vec![1.0, 2.0]).is_err());
        assert!(Pchip::new(vec![2.0, 1.0], vec![1.0, 2.0]).is_err());
        assert!(Pchip::new(vec![1.0, 2.0], vec![1.0, f64::NAN]).is_err());
        assert!(Pchip::new(vec![1.0, 2.0], vec![1.0]).is_err());
    }
}
