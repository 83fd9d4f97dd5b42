//! Allocations sized by user input are fallible: too large is
//! [`Error::OutOfMemory`] (MemoryError in Python, exit 1 with advice on the
//! command line), never an abort. [`probe`] reserves a computation's peak
//! once before any work, for steps whose buffers are allocated by other
//! libraries (an FFT plan) or in several stages.

use crate::error::Error;

/// Reserves `bytes` once (and releases them) before the work: an
/// [`Error::OutOfMemory`] carrying `advice` when they cannot be had.
pub fn probe(bytes: u128, advice: &'static str) -> Result<(), Error> {
    let oom = || Error::OutOfMemory { bytes, advice };
    let n = usize::try_from(bytes).map_err(|_| oom())?;
    let mut v: Vec<u8> = Vec::new();
    v.try_reserve_exact(n).map_err(|_| oom())
}

/// `len` copies of `value`, allocated fallibly.
pub fn try_vec<T: Clone>(len: usize, value: T, advice: &'static str) -> Result<Vec<T>, Error> {
    let mut v = Vec::new();
    v.try_reserve_exact(len).map_err(|_| Error::OutOfMemory {
        bytes: (len as u128).saturating_mul(std::mem::size_of::<T>() as u128),
        advice,
    })?;
    v.resize(len, value);
    Ok(v)
}
