//! The exact slider-crank as Fourier series in the crank angle.
//!
//! A piston on a crank of radius `r` and a con-rod of length `l`
//! (`lambda = r / l < 1`), at crank angle `psi` from its top dead centre,
//! stands at
//!
//! ```text
//! x(psi) = r cos(psi) + l sqrt(1 - lambda^2 sin^2(psi)) = sum_h a_h cos(h psi)
//! ```
//!
//! from the crank's axis, along the cylinder. The binomial series
//! `sqrt(1 - u) = sum_k c_k u^k` and `sin^2k = 4^-k (C(2k, k) + 2 sum_j
//! (-1)^j C(2k, k - j) cos(2 j psi))` give every coefficient exactly:
//! `a_1 = r`, `a_2j = 2 (-1)^j l sum_(k>=j) c_k lambda^2k 4^-k C(2k, k - j)`,
//! odd `h > 1` none. At a constant crank speed `w` the piston's acceleration
//! is `w^2 x''(psi)` and its inertia torque on the crank `-m w^2 x'' x'`
//! (power `-m xddot xdot`), whose sine series is the product of the two
//! series. The terms fall as `lambda^h`; every one above `1e-17 r` is kept.

/// Largest `r / l` accepted: beyond it the series needs thousands of terms.
pub const MAX_LAMBDA: f64 = 0.95;

/// Relative size below which a coefficient is left out.
const TOLERANCE: f64 = 1e-17;

/// The Fourier coefficients of one slider-crank's piston position.
#[derive(Debug, Clone, PartialEq)]
pub struct SliderCrank {
    /// `a[h]`, m: `x(psi) = sum_h a[h] cos(h psi)` (`a[0]` the mean).
    a: Vec<f64>,
}

impl SliderCrank {
    /// The series of a crank radius `r` and a con-rod length `l` (m, both
    /// finite and > 0, `r / l <= MAX_LAMBDA`; checked by the caller).
    pub fn new(r: f64, l: f64) -> Self {
        let lambda2 = (r / l).powi(2);
        // s[j] = sum_k c_k lambda^2k 4^-k C(2k, k - j), k >= j.
        let mut s: Vec<f64> = vec![1.0];
        let mut c = 1.0; // c_k
        let mut p = 1.0; // lambda^2k
        let mut centre = 1.0; // C(2k, k) 4^-k
        for k in 1.. {
            let kf = k as f64;
            c *= (2.0 * kf - 3.0) / (2.0 * kf);
            p *= lambda2;
            centre *= (2.0 * kf) * (2.0 * kf - 1.0) / (4.0 * kf * kf);
            let scale = c * p;
            if scale.abs() * centre < TOLERANCE {
                break;
            }
            s.push(0.0);
            let mut w = centre; // C(2k, k - j) 4^-k
            for (j, sj) in s.iter_mut().enumerate().take(k + 1) {
                if j > 0 {
                    let jf = j as f64;
                    w *= (kf - jf + 1.0) / (kf + jf);
                }
                *sj += scale * w;
            }
        }
        let mut a = vec![0.0; 2 * s.len()];
        a[0] = l * s[0];
        a[1] = r;
        for (j, sj) in s.iter().enumerate().skip(1) {
            let sign = if j.is_multiple_of(2) { 1.0 } else { -1.0 };
            a[2 * j] = 2.0 * sign * l * sj;
        }
        while a.len() > 2 && a[a.len() - 1].abs() < TOLERANCE * r {
            a.pop();
        }
        Self { a }
    }

    /// `a_h`, m: the cosine coefficient of the piston position at harmonic `h`.
    pub fn position(&self, h: usize) -> f64 {
        self.a.get(h).copied().unwrap_or(0.0)
    }

    /// The cosine coefficient of `x''(psi)` at harmonic `h`, m per rad^2:
    /// the piston's acceleration per `w^2` is `sum_h (-h^2 a_h) cos(h psi)`.
    pub fn acceleration(&self, h: usize) -> f64 {
        let hf = h as f64;
        -hf * hf * self.position(h)
    }

    /// The sine coefficient `b_n` of `x'(psi) x''(psi)`, m^2: the inertia
    /// torque of a reciprocating mass `m` on the crank is
    /// `-m w^2 sum_n b_n sin(n psi)` (N m).
    pub fn torque(&self, n: usize) -> f64 {
        // x' x'' = 1/2 sum_(h,k) h k^2 a_h a_k [sin((h + k) psi) + sin((h - k) psi)].
        let term = |h: usize, k: usize| {
            let (hf, kf) = (h as f64, k as f64);
            0.5 * hf * kf * kf * self.position(h) * self.position(k)
        };
        // Only pairs of kept coefficients count (h, k <= top): the work is
        // bounded by the series' length, whatever the order asked.
        let top = self.a.len();
        if n >= 2 * top {
            return 0.0;
        }
        let mut b = 0.0;
        for h in n.saturating_sub(top - 1).max(1)..n.min(top) {
            b += term(h, n - h);
        }
        for k in 1..top.saturating_sub(n) {
            b += term(k + n, k) - term(k, k + n);
        }
        b
    }

    /// The highest harmonic with a coefficient kept.
    pub fn highest_harmonic(&self) -> usize {
        self.a.len() - 1
    }
}
