//! Analyses that read a sweep and solve the model again: refined peaks
//! ([`peak`](mod@peak)), the comparison of two models ([`compare`](mod@compare)),
//! the engine-order sweep ([`order`](mod@order)) and the transfer paths
//! through a body given by FRFs ([`paths`](mod@paths)), each over the one
//! solver of a model whichever its body ([`system`](mod@system)). They sit above
//! the solver and the result data and nothing below imports them.

pub mod compare;
pub mod order;
pub mod paths;
pub mod peak;
pub mod system;

pub use compare::{compare, compare_sweeps, Comparison, ComparisonRow, Swept};
pub use order::{
    default_excitation, load_names, order_response_of_loads, Amplitude, Load, LoadKind, LoadValues,
    OrderResponse, OrderRow, DEFAULT_EXCITATION,
};
pub use paths::{
    frequency_paths, order_paths, order_paths_with, rank, share_percent, FrequencyPaths,
    OrderPaths, DIRECTIONS,
};
pub use peak::{
    check_band, find_peak, find_peaks, refine_with, Peak, PeakGrid, DEFAULT_PEAK_BAND_HZ,
    MAX_PEAK_ITERATIONS, PEAK_TOLERANCE_HZ,
};
pub use system::ResponseSolver;
