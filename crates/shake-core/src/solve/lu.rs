//! The dense factor-and-solve step: faer's partial-pivot LU in place, with
//! the pivot check that decides whether `D(w)` can be answered in double
//! precision at all.

use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::lu::partial_pivoting::{factor, solve};
use faer::reborrow::ReborrowMut;
use faer::{MatMut, Par};
use num_complex::Complex64;

/// Why a factorization was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PivotFailure {
    /// A pivot at most the tolerance: singular to working precision.
    Tiny,
    /// A pivot is NaN or infinite: the factorization overflowed.
    NonFinite,
}

/// Factors `a` in place with faer's partial-pivot LU and overwrites `b`
/// with `a^-1 b`. Refused when a pivot is at most `tol` in size (`max(|re|,
/// |im|)`), else when one is not finite; `b` is then left unsolved.
pub(crate) fn lu_solve(
    mut a: MatMut<'_, Complex64>,
    b: MatMut<'_, Complex64>,
    perm: &mut [usize],
    perm_inv: &mut [usize],
    mem: &mut MemBuffer,
    tol: f64,
) -> Result<(), PivotFailure> {
    let (_, perm) = factor::lu_in_place(
        a.rb_mut(),
        perm,
        perm_inv,
        Par::Seq,
        MemStack::new(mem),
        Default::default(),
    );
    // A vanished pivot first: the NaNs a zero pivot spreads into later
    // pivots are its consequence, not an overflow.
    let mut non_finite = false;
    for i in 0..a.nrows() {
        let p = a[(i, i)];
        let size = p.re.abs().max(p.im.abs());
        if size <= tol {
            return Err(PivotFailure::Tiny);
        }
        non_finite |= !size.is_finite();
    }
    if non_finite {
        return Err(PivotFailure::NonFinite);
    }
    solve::solve_in_place(
        a.as_ref(),
        a.as_ref(),
        perm,
        b,
        Par::Seq,
        MemStack::new(mem),
    );
    Ok(())
}
