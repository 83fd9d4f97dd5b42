//! Eigenvalues (only) of a real square matrix: balancing by powers of two
//! (Parlett-Reinsch), reduction to upper Hessenberg form by stabilised
//! elementary similarity transformations, and the implicit double-shift QR
//! iteration of Francis on the active window (the EISPACK routines
//! `balanc`, `elmhes`, `hqr`, as given in Numerical Recipes). Without the
//! Schur vectors, the iteration touches only the unreduced window, so it
//! costs about half of a Schur decomposition with vectors. Work is bounded:
//! at most [`MAX_ITERATIONS_PER_EIGENVALUE`] QR steps per eigenvalue (with
//! exceptional shifts at 10 and 20), then `None`; balancing stops after
//! [`MAX_BALANCING_SWEEPS`] sweeps.

use num_complex::Complex64;

/// QR steps allowed before one eigenvalue (or pair) deflates.
pub(super) const MAX_ITERATIONS_PER_EIGENVALUE: usize = 30;

/// Balancing sweeps at most (each scales rows and columns by powers of two,
/// so it changes no eigenvalue and rounds nothing).
const MAX_BALANCING_SWEEPS: usize = 64;

/// The eigenvalues of the n x n matrix `a` (row-major; overwritten), in
/// the order they deflate; a complex pair as `(re - j im, re + j im)` with
/// exactly conjugate values. `None` when the iteration does not converge
/// or an entry is not finite.
pub(super) fn eigenvalues(a: &mut [f64], n: usize) -> Option<Vec<Complex64>> {
    assert_eq!(a.len(), n * n, "a is n x n");
    if !a.iter().all(|v| v.is_finite()) {
        return None;
    }
    if n == 0 {
        return Some(Vec::new());
    }
    // 1-based indexing below, as in the published routines: h[i][j] at
    // (i - 1) * n + (j - 1).
    let at = |i: usize, j: usize| (i - 1) * n + (j - 1);
    balance(a, n);
    hessenberg(a, n);
    for i in 3..=n {
        for j in 1..i - 1 {
            a[at(i, j)] = 0.0;
        }
    }
    let mut wr = vec![0.0; n + 1];
    let mut wi = vec![0.0; n + 1];
    hqr(a, n, &mut wr, &mut wi)?;
    let out: Vec<Complex64> = (1..=n).map(|i| Complex64::new(wr[i], wi[i])).collect();
    out.iter()
        .all(|z| z.re.is_finite() && z.im.is_finite())
        .then_some(out)
}

/// Parlett-Reinsch balancing by powers of two.
fn balance(a: &mut [f64], n: usize) {
    const RADIX: f64 = 2.0;
    let sqrdx = RADIX * RADIX;
    for _ in 0..MAX_BALANCING_SWEEPS {
        let mut done = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[j * n + i].abs();
                    r += a[i * n + j].abs();
                }
            }
            if c != 0.0 && r != 0.0 {
                let mut g = r / RADIX;
                let mut f = 1.0;
                let s = c + r;
                while c < g {
                    f *= RADIX;
                    c *= sqrdx;
                }
                g = r * RADIX;
                while c > g {
                    f /= RADIX;
                    c /= sqrdx;
                }
                if (c + r) / f < 0.95 * s {
                    done = false;
                    let g = 1.0 / f;
                    for j in 0..n {
                        a[i * n + j] *= g;
                    }
                    for j in 0..n {
                        a[j * n + i] *= f;
                    }
                }
            }
        }
        if done {
            break;
        }
    }
}

/// Reduction to upper Hessenberg form by elimination with pivoting (the
/// multipliers are left below the subdiagonal; the caller clears them).
fn hessenberg(a: &mut [f64], n: usize) {
    for m in 1..n.saturating_sub(1) {
        let (mut x, mut i) = (0.0f64, m);
        for j in m..n {
            if a[j * n + m - 1].abs() > x.abs() {
                x = a[j * n + m - 1];
                i = j;
            }
        }
        if i != m {
            for j in m - 1..n {
                a.swap(i * n + j, m * n + j);
            }
            for j in 0..n {
                a.swap(j * n + i, j * n + m);
            }
        }
        if x != 0.0 {
            for i in m + 1..n {
                let mut y = a[i * n + m - 1];
                if y != 0.0 {
                    y /= x;
                    a[i * n + m - 1] = y;
                    let (upper, lower) = a.split_at_mut(i * n);
                    let (pivot_row, row) = (&upper[m * n + m..m * n + n], &mut lower[m..n]);
                    for (v, &pv) in row.iter_mut().zip(pivot_row) {
                        *v -= y * pv;
                    }
                    for j in 0..n {
                        a[j * n + m] += y * a[j * n + i];
                    }
                }
            }
        }
    }
}

/// `|a|` with the sign of `b`.
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// Francis' double-shift QR on the upper Hessenberg `a` (1-based
/// `wr`, `wi`); `None` after too many steps on one eigenvalue.
#[allow(clippy::many_single_char_names)]
fn hqr(a: &mut [f64], n: usize, wr: &mut [f64], wi: &mut [f64]) -> Option<()> {
    let at = |i: usize, j: usize| (i - 1) * n + (j - 1);
    let mut anorm = 0.0;
    for i in 1..=n {
        for j in i.saturating_sub(1).max(1)..=n {
            anorm += a[at(i, j)].abs();
        }
    }
    let mut nn = n;
    let mut t = 0.0;
    while nn >= 1 {
        let mut its = 0;
        loop {
            let mut l = nn;
            while l >= 2 {
                let mut s = a[at(l - 1, l - 1)].abs() + a[at(l, l)].abs();
                if s == 0.0 {
                    s = anorm;
                }
                if a[at(l, l - 1)].abs() + s == s {
                    a[at(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let mut x = a[at(nn, nn)];
            if l == nn {
                wr[nn] = x + t;
                wi[nn] = 0.0;
                nn -= 1;
            } else {
                let mut y = a[at(nn - 1, nn - 1)];
                let mut w = a[at(nn, nn - 1)] * a[at(nn - 1, nn)];
                if l == nn - 1 {
                    let p = 0.5 * (y - x);
                    let q = p * p + w;
                    let mut z = q.abs().sqrt();
                    x += t;
                    if q >= 0.0 {
                        z = p + sign(z, p);
                        wr[nn - 1] = x + z;
                        wr[nn] = x + z;
                        if z != 0.0 {
                            wr[nn] = x - w / z;
                        }
                        wi[nn - 1] = 0.0;
                        wi[nn] = 0.0;
                    } else {
                        wr[nn - 1] = x + p;
                        wr[nn] = x + p;
                        wi[nn - 1] = -z;
                        wi[nn] = z;
                    }
                    nn -= 2;
                } else {
                    if its == MAX_ITERATIONS_PER_EIGENVALUE {
                        return None;
                    }
                    if its == 10 || its == 20 {
                        // Exceptional shift.
                        t += x;
                        for i in 1..=nn {
                            a[at(i, i)] -= x;
                        }
                        let s = a[at(nn, nn - 1)].abs() + a[at(nn - 1, nn - 2)].abs();
                        x = 0.75 * s;
                        y = x;
                        w = -0.4375 * s * s;
                    }
                    its += 1;
                    let (mut p, mut q, mut r): (f64, f64, f64);
                    let mut m = nn - 2;
                    loop {
                        let z = a[at(m, m)];
                        let r0 = x - z;
                        let s0 = y - z;
                        p = (r0 * s0 - w) / a[at(m + 1, m)] + a[at(m, m + 1)];
                        q = a[at(m + 1, m + 1)] - z - r0 - s0;
                        r = a[at(m + 2, m + 1)];
                        let s = p.abs() + q.abs() + r.abs();
                        p /= s;
                        q /= s;
                        r /= s;
                        if m == l {
                            break;
                        }
                        let u = a[at(m, m - 1)].abs() * (q.abs() + r.abs());
                        let v = p.abs()
                            * (a[at(m - 1, m - 1)].abs() + z.abs() + a[at(m + 1, m + 1)].abs());
                        if u + v == v {
                            break;
                        }
                        m -= 1;
                    }
                    for i in m + 2..=nn {
                        a[at(i, i - 2)] = 0.0;
                        if i != m + 2 {
                            a[at(i, i - 3)] = 0.0;
                        }
                    }
                    let mut k = m;
                    while k < nn {
                        if k != m {
                            p = a[at(k, k - 1)];
                            q = a[at(k + 1, k - 1)];
                            r = if k != nn - 1 {
                                a[at(k + 2, k - 1)]
                            } else {
                                0.0
                            };
                            x = p.abs() + q.abs() + r.abs();
                            if x != 0.0 {
                                p /= x;
                                q /= x;
                                r /= x;
                            }
                        }
                        let s = sign((p * p + q * q + r * r).sqrt(), p);
                        if s != 0.0 {
                            if k == m {
                                if l != m {
                                    a[at(k, k - 1)] = -a[at(k, k - 1)];
                                }
                            } else {
                                a[at(k, k - 1)] = -s * x;
                            }
                            p += s;
                            x = p / s;
                            y = q / s;
                            let z = r / s;
                            q /= p;
                            r /= p;
                            // Rows k, k + 1 (and k + 2), columns k..=nn.
                            let (row0, rest) = a[(k - 1) * n..].split_at_mut(n);
                            let (row1, rest) = rest.split_at_mut(n);
                            let cols = k - 1..nn;
                            let pairs = row0[cols.clone()].iter_mut().zip(&mut row1[cols.clone()]);
                            if k != nn - 1 {
                                for ((a0, a1), a2) in pairs.zip(&mut rest[cols]) {
                                    let p = *a0 + q * *a1 + r * *a2;
                                    *a2 -= p * z;
                                    *a1 -= p * y;
                                    *a0 -= p * x;
                                }
                            } else {
                                for (a0, a1) in pairs {
                                    let p = *a0 + q * *a1;
                                    *a1 -= p * y;
                                    *a0 -= p * x;
                                }
                            }
                            let mmin = if nn < k + 3 { nn } else { k + 3 };
                            // Columns k, k + 1 (and k + 2), rows l..=mmin.
                            for i in l..=mmin {
                                let row =
                                    &mut a[at(i, k)..at(i, k) + if k != nn - 1 { 3 } else { 2 }];
                                let mut p = x * row[0] + y * row[1];
                                if k != nn - 1 {
                                    p += z * row[2];
                                    row[2] -= p * r;
                                }
                                row[1] -= p * q;
                                row[0] -= p;
                            }
                        }
                        k += 1;
                    }
                }
            }
            if nn < 2 || l + 1 >= nn {
                break;
            }
        }
    }
    Some(())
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
        let got = sorted(eigenvalues(&mut a, n).unwrap());
        let want = sorted(vec![
            Complex64::new(-1.0, 0.0),
            Complex64::new(-2.0, 0.0),
            Complex64::new(-1.0, 2.0),
            Complex64::new(-1.0, -2.0),
        ]);
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).norm() < 1e-13, "{g} vs {w}");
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
    fn non_finite_entries_are_refused() {
        let mut a = vec![1.0, f64::NAN, 0.0, 1.0];
        assert!(eigenvalues(&mut a, 2).is_none());
    }
}
