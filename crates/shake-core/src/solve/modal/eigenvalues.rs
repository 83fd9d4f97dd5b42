//! Eigenvalues (only) of a real square matrix, written for this project
//! from the published algorithms (G. H. Golub and C. F. Van Loan, *Matrix
//! Computations*, 4th ed., 2013: Householder reduction to Hessenberg form,
//! Algorithm 7.4.2, and Francis's implicit double-shift QR step, Algorithm
//! 7.5.1), after a balancing by powers of two.
//!
//! - Balancing: a diagonal similarity `D^-1 A D` by powers of two (so it
//!   changes no eigenvalue and rounds nothing) that makes the off-diagonal
//!   norm of each row and its column nearly equal (Parlett and Reinsch's
//!   criterion, 1969): the iteration's backward error is relative to the
//!   norm of the matrix it works on, and a vehicle's state matrix mixes rows
//!   of 1 with rows of `K / (alpha^2 M)`.
//! - Hessenberg form by Householder reflections.
//! - Francis steps on the active window only (no Schur vectors: the parts
//!   of the matrix outside the window do not change its eigenvalues), a
//!   subdiagonal entry taken as zero when it is below `EPSILON` times its
//!   two diagonal neighbours; a 1 x 1 block deflates a real eigenvalue, a
//!   2 x 2 block a real pair (computed without cancellation) or an exactly
//!   conjugate complex pair.
//!
//! Work is bounded: at most [`MAX_ITERATIONS_PER_EIGENVALUE`] steps per
//! deflation (an exceptional shift every tenth step breaks cycles), then
//! `None`; balancing stops after [`MAX_BALANCING_SWEEPS`] sweeps.
//!
//! faer's `evd_real` without eigenvectors gives the same eigenvalues (a
//! test compares them) but costs about twice as much at the state
//! matrices' size (2 n = 28 for sedan-hem): its blocked kernels are built
//! for large matrices, and design studies solve one of these per design.

use num_complex::Complex64;

/// Francis steps allowed before one eigenvalue (or pair) deflates.
pub(super) const MAX_ITERATIONS_PER_EIGENVALUE: usize = 30;

/// Balancing sweeps at most.
const MAX_BALANCING_SWEEPS: usize = 64;

/// A sweep changes a row and column pair only when that lowers the sum of
/// their off-diagonal norms below this fraction of what it was.
const BALANCING_GAIN: f64 = 0.95;

/// The eigenvalues of the n x n matrix `a` (row-major; overwritten), in
/// the order they deflate; a complex pair as exactly conjugate values.
/// `None` when an entry is not finite or the iteration does not converge.
pub(super) fn eigenvalues(a: &mut [f64], n: usize) -> Option<Vec<Complex64>> {
    assert_eq!(a.len(), n * n, "a is n x n");
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    balance(a, n);
    let mut h = Square { a, n };
    h.reduce_to_hessenberg();
    let out = h.francis_eigenvalues()?;
    out.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(out)
}

/// An n x n row-major matrix being reduced.
struct Square<'a> {
    a: &'a mut [f64],
    n: usize,
}

/// A Householder reflection `I - beta v v^T` of length 2 or 3 that maps
/// `w` to a multiple of the first unit vector; None when `w` is zero.
fn reflector<const M: usize>(w: [f64; M]) -> Option<([f64; M], f64)> {
    let sigma = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    if sigma == 0.0 {
        return None;
    }
    let mut v = w;
    v[0] += sigma.copysign(w[0]);
    let vv: f64 = v.iter().map(|x| x * x).sum();
    Some((v, 2.0 / vv))
}

impl Square<'_> {
    fn at(&self, i: usize, j: usize) -> f64 {
        self.a[i * self.n + j]
    }

    /// Rows `rows` of columns `cols` times `I - beta v v^T` from the left
    /// (`v` over the rows `r0..r0 + M`).
    fn reflect_rows<const M: usize>(
        &mut self,
        v: &[f64; M],
        beta: f64,
        r0: usize,
        cols: std::ops::RangeInclusive<usize>,
    ) {
        let n = self.n;
        for j in cols {
            let s: f64 = (0..M).map(|i| v[i] * self.a[(r0 + i) * n + j]).sum();
            let f = beta * s;
            for i in 0..M {
                self.a[(r0 + i) * n + j] -= f * v[i];
            }
        }
    }

    /// Columns `c0..c0 + M` of rows `rows` times `I - beta v v^T` from the right.
    fn reflect_columns<const M: usize>(
        &mut self,
        v: &[f64; M],
        beta: f64,
        c0: usize,
        rows: std::ops::RangeInclusive<usize>,
    ) {
        let n = self.n;
        for i in rows {
            let row = &mut self.a[i * n + c0..i * n + c0 + M];
            let s: f64 = row.iter().zip(v).map(|(x, v)| x * v).sum();
            let f = beta * s;
            for (x, v) in row.iter_mut().zip(v) {
                *x -= f * v;
            }
        }
    }

    /// Upper Hessenberg form by Householder reflections (a similarity).
    fn reduce_to_hessenberg(&mut self) {
        let n = self.n;
        if n < 3 {
            return;
        }
        let mut v = vec![0.0; n];
        for k in 0..n - 2 {
            let m = n - k - 1;
            for i in 0..m {
                v[i] = self.at(k + 1 + i, k);
            }
            let sigma = v[..m].iter().map(|x| x * x).sum::<f64>().sqrt();
            if sigma == 0.0 {
                continue;
            }
            v[0] += sigma.copysign(v[0]);
            let vv: f64 = v[..m].iter().map(|x| x * x).sum();
            let beta = 2.0 / vv;
            // From the left: rows k+1..n, columns k..n.
            for j in k..n {
                let s: f64 = (0..m).map(|i| v[i] * self.a[(k + 1 + i) * n + j]).sum();
                let f = beta * s;
                for i in 0..m {
                    self.a[(k + 1 + i) * n + j] -= f * v[i];
                }
            }
            // From the right: every row, columns k+1..n.
            for i in 0..n {
                let row = &mut self.a[i * n + k + 1..(i + 1) * n];
                let s: f64 = row.iter().zip(&v[..m]).map(|(x, v)| x * v).sum();
                let f = beta * s;
                for (x, v) in row.iter_mut().zip(&v[..m]) {
                    *x -= f * v;
                }
            }
            for i in k + 2..n {
                self.a[i * n + k] = 0.0;
            }
        }
    }

    /// The eigenvalues of the Hessenberg matrix by Francis steps.
    fn francis_eigenvalues(&mut self) -> Option<Vec<Complex64>> {
        let n = self.n;
        let mut out = Vec::with_capacity(n);
        if n == 0 {
            return Some(out);
        }
        let norm = self.a.iter().map(|x| x.abs()).fold(0.0, f64::max);
        let mut hi = n - 1;
        let mut steps = 0;
        loop {
            if hi == 0 {
                out.push(Complex64::new(self.at(0, 0), 0.0));
                return Some(out);
            }
            // The lowest row of the active window: below a negligible subdiagonal.
            let mut lo = hi;
            while lo > 0 {
                let neighbours = self.at(lo - 1, lo - 1).abs() + self.at(lo, lo).abs();
                let scale = if neighbours == 0.0 { norm } else { neighbours };
                if self.at(lo, lo - 1).abs() <= f64::EPSILON * scale {
                    self.a[lo * n + lo - 1] = 0.0;
                    break;
                }
                lo -= 1;
            }
            if lo == hi {
                out.push(Complex64::new(self.at(hi, hi), 0.0));
                hi -= 1;
                steps = 0;
                continue;
            }
            if lo + 1 == hi {
                let (x, y) = two_by_two(
                    self.at(hi - 1, hi - 1),
                    self.at(hi - 1, hi),
                    self.at(hi, hi - 1),
                    self.at(hi, hi),
                );
                out.push(x);
                out.push(y);
                if hi < 2 {
                    return Some(out);
                }
                hi -= 2;
                steps = 0;
                continue;
            }
            if steps == MAX_ITERATIONS_PER_EIGENVALUE {
                return None;
            }
            steps += 1;
            self.francis_step(lo, hi, steps % 10 == 0);
        }
    }

    /// One implicit double-shift step on rows and columns `lo..=hi` (at
    /// least three): the shifts are the eigenvalues of the trailing 2 x 2
    /// block, or an exceptional pair when `exceptional`.
    fn francis_step(&mut self, lo: usize, hi: usize, exceptional: bool) {
        let h = |s: &Self, i: usize, j: usize| s.at(i, j);
        let (sum, product) = if exceptional {
            let e = h(self, hi, hi - 1).abs() + h(self, hi - 1, hi - 2).abs();
            (1.5 * e, e * e)
        } else {
            (
                h(self, hi - 1, hi - 1) + h(self, hi, hi),
                h(self, hi - 1, hi - 1) * h(self, hi, hi)
                    - h(self, hi - 1, hi) * h(self, hi, hi - 1),
            )
        };
        // The first column of (H - s1)(H - s2) = H^2 - sum H + product.
        let (a00, a01, a10) = (h(self, lo, lo), h(self, lo, lo + 1), h(self, lo + 1, lo));
        let mut x = a00 * a00 + a01 * a10 - sum * a00 + product;
        let mut y = a10 * (a00 + h(self, lo + 1, lo + 1) - sum);
        let mut z = a10 * h(self, lo + 2, lo + 1);
        for k in lo..hi - 1 {
            if let Some((v, beta)) = reflector([x, y, z]) {
                let first = if k > lo { k - 1 } else { lo };
                self.reflect_rows(&v, beta, k, first..=hi);
                let last = (k + 3).min(hi);
                self.reflect_columns(&v, beta, k, lo..=last);
            }
            x = h(self, k + 1, k);
            y = h(self, k + 2, k);
            if k + 3 <= hi {
                z = h(self, k + 3, k);
            }
        }
        if let Some((v, beta)) = reflector([x, y]) {
            self.reflect_rows(&v, beta, hi - 1, hi - 2..=hi);
            self.reflect_columns(&v, beta, hi - 1, lo..=hi);
        }
    }
}

/// The eigenvalues of `[[a, b], [c, d]]`: a real pair without cancellation
/// (`d + z` and `d - b c / z`, `z = p + sign(p) sqrt(p^2 + b c)`, `p = (a -
/// d) / 2`), or a complex pair with exactly conjugate values.
fn two_by_two(a: f64, b: f64, c: f64, d: f64) -> (Complex64, Complex64) {
    let p = 0.5 * (a - d);
    let disc = p * p + b * c;
    if disc >= 0.0 {
        let z = p + disc.sqrt().copysign(p);
        let (x, y) = if z == 0.0 {
            (d, d)
        } else {
            (d + z, d - b * c / z)
        };
        (Complex64::new(x, 0.0), Complex64::new(y, 0.0))
    } else {
        let (re, im) = (d + p, (-disc).sqrt());
        (Complex64::new(re, -im), Complex64::new(re, im))
    }
}

/// Balances `a` (n x n, row-major) in place: per index `i`, the power of
/// two `f` nearest `sqrt(row_i / column_i)` of the off-diagonal norms scales
/// column `i` by `f` and row `i` by `1 / f`, when that lowers their sum by
/// [`BALANCING_GAIN`]; sweeps until none changes.
fn balance(a: &mut [f64], n: usize) {
    for _ in 0..MAX_BALANCING_SWEEPS {
        let mut changed = false;
        for i in 0..n {
            let (mut column, mut row) = (0.0, 0.0);
            for j in (0..n).filter(|&j| j != i) {
                column += a[j * n + i].abs();
                row += a[i * n + j].abs();
            }
            if column == 0.0 || row == 0.0 {
                continue;
            }
            // f = 2^k with k the nearest integer to log2(row / column) / 2.
            let k = ((row / column).log2() / 2.0).round();
            if k == 0.0 || !k.is_finite() {
                continue;
            }
            let f = 2f64.powi(k as i32);
            if column * f + row / f >= BALANCING_GAIN * (column + row) {
                continue;
            }
            for j in 0..n {
                a[j * n + i] *= f;
                a[i * n + j] /= f;
            }
            changed = true;
        }
        if !changed {
            break;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<Complex64>) -> Vec<Complex64> {
        v.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        v
    }

    #[test]
    fn companion_matrix_has_its_polynomials_roots() {
        // (s + 1)(s + 2)(s^2 + 2 s + 5): roots -1, -2, -1 +- 2j.
        // s^4 + 5 s^3 + 13 s^2 + 19 s + 10.
        let c = [5.0, 13.0, 19.0, 10.0];
        let n = 4;
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            a[j] = -c[j];
        }
        for i in 1..n {
            a[i * n + i - 1] = 1.0;
        }
        let got = eigenvalues(&mut a, n).unwrap();
        let want = [
            Complex64::new(-1.0, 0.0),
            Complex64::new(-2.0, 0.0),
            Complex64::new(-1.0, 2.0),
            Complex64::new(-1.0, -2.0),
        ];
        assert_eq!(got.len(), want.len());
        // Each root is found, and only once (nearest match; no order assumed).
        let mut left = got.clone();
        for w in want {
            let (k, d) = left
                .iter()
                .enumerate()
                .map(|(k, g)| (k, (g - w).norm()))
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .unwrap();
            assert!(d < 1e-13, "{w}: nearest at {d:e} in {got:?}");
            left.remove(k);
        }
    }

    #[test]
    fn a_general_matrix_has_the_eigenvalues_of_nalgebra() {
        // A fixed pseudo-random 9 x 9 matrix with entries spanning 1e-3..1e3.
        let n = 9;
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let a: Vec<f64> = (0..n * n)
            .map(|k| next() * 10f64.powi((k % 7) as i32 - 3))
            .collect();
        let m = nalgebra::DMatrix::from_row_slice(n, n, &a);
        let want = sorted(m.complex_eigenvalues().iter().copied().collect());
        let got = sorted(eigenvalues(&mut a.clone(), n).unwrap());
        let scale = want.iter().map(|z| z.norm()).fold(0.0, f64::max);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-12 * scale, "{g} vs {w}");
        }
    }

    #[test]
    fn balancing_is_an_exact_similarity_that_evens_rows_and_columns() {
        // D A D^-1 with D = diag(2^20, 1, 2^-20): badly scaled, same eigenvalues.
        let base = [4.0, 1.0, 0.5, 2.0, -3.0, 1.0, 0.25, 1.5, 2.0];
        let d = [2f64.powi(20), 1.0, 2f64.powi(-20)];
        let n = 3;
        let mut a: Vec<f64> = (0..9).map(|k| base[k] * d[k / 3] / d[k % 3]).collect();
        let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
        balance(&mut a, n);
        // Powers of two: the diagonal (and so the trace) is untouched, to the bit.
        assert_eq!((0..n).map(|i| a[i * n + i]).sum::<f64>(), trace);
        let largest = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(
            largest < 16.0,
            "balanced entries stay near the base's: {a:?}"
        );
        let got = sorted(eigenvalues(&mut a, n).unwrap());
        let want = sorted(eigenvalues(&mut base.to_vec(), n).unwrap());
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-13, "{g} vs {w}");
        }
    }

    /// The eigenvalues faer's real eigendecomposition gives for `a`.
    fn faer_eigenvalues(a: &[f64], n: usize) -> Vec<Complex64> {
        use faer::dyn_stack::{MemBuffer, MemStack};
        use faer::linalg::evd::{self, ComputeEigenvectors::No};
        let m = faer::Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j]);
        let (mut re, mut im) = (
            faer::diag::Diag::<f64>::zeros(n),
            faer::diag::Diag::<f64>::zeros(n),
        );
        let par = faer::Par::Seq;
        let mut mem = MemBuffer::new(evd::evd_scratch::<f64>(n, No, No, par, Default::default()));
        let stack = MemStack::new(&mut mem);
        evd::evd_real(
            m.as_ref(),
            re.as_mut(),
            im.as_mut(),
            None,
            None,
            par,
            stack,
            Default::default(),
        )
        .unwrap();
        (0..n).map(|i| Complex64::new(re[i], im[i])).collect()
    }

    #[test]
    fn state_matrices_have_faers_eigenvalues() {
        // Damped second-order systems of 14 DOFs in state form (as the
        // modal form builds them), stiffness and damping of random sizes:
        // each eigenvalue is matched to faer's, and only once.
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for trial in 0..20 {
            let (n, n2) = (14, 28);
            let mut a = vec![0.0; n2 * n2];
            for i in 0..n {
                a[i * n2 + n + i] = 1.0;
                for j in 0..n {
                    let scale = 10f64.powi(trial % 5 - 2);
                    a[(n + i) * n2 + j] = -next() * scale - if i == j { 2.0 } else { 0.0 };
                    a[(n + i) * n2 + n + j] = -0.1 * next().abs() * scale;
                }
            }
            let want = faer_eigenvalues(&a, n2);
            let got = eigenvalues(&mut a.clone(), n2).unwrap();
            let scale = want.iter().map(|z| z.norm()).fold(1.0, f64::max);
            let mut left = got.clone();
            for w in &want {
                let (k, d) = left
                    .iter()
                    .enumerate()
                    .map(|(k, g)| (k, (g - w).norm()))
                    .min_by(|a, b| a.1.total_cmp(&b.1))
                    .unwrap();
                assert!(d < 1e-9 * scale, "trial {trial}: {w} nearest at {d:e}");
                left.remove(k);
            }
            // Complex pairs are exactly conjugate.
            for z in got.iter().filter(|z| z.im > 0.0) {
                assert!(got.contains(&z.conj()), "{z}");
            }
        }
    }

    #[test]
    fn non_finite_entries_are_refused() {
        let mut a = vec![1.0, f64::NAN, 0.0, 1.0];
        assert!(eigenvalues(&mut a, 2).is_none());
    }
}
