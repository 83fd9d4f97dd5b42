//! Exchange formats: results and elements in the files other NVH tools
//! read (the repository's docs/exchange.md).
//!
//! - [`uff58`]: frequency responses and order functions as Universal File
//!   Format dataset 58, the ASCII format of test-lab software, one record
//!   per response and input, with units and node/direction labels
//!   ([`uff58::points`] numbers the model's points).
//!
//! Every writer checks what the format cannot carry (a frequency it would
//! round, a non-finite number, a name too long for a fixed-width field is
//! cut, never let run into the next field) before it writes a byte, so a
//! refused export leaves nothing half-written for the caller to clean up.

pub mod adams;
pub(crate) mod bushing;
pub mod nastran;
pub mod npz;
pub mod uff58;
