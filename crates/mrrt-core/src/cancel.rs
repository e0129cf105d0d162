//! Cancellation: one process-wide flag that a caller sets (the Python binding does on Ctrl-C)
//! and every long loop reads, so that work stops within a few iterations. A search that sees
//! it ends as if its time limit had passed; the caller, which set it, knows the difference.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};

static REQUESTED: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The flag itself, for a signal handler to set (`signal_hook::flag::register`, say).
pub fn flag() -> Arc<AtomicBool> {
    REQUESTED.get_or_init(Default::default).clone()
}

/// Ask every running search, simulation and mission to stop.
pub fn request() {
    flag().store(true, Ordering::Relaxed);
}

/// Whether a stop was asked for (and not yet cleared).
#[inline]
pub fn requested() -> bool {
    REQUESTED.get().is_some_and(|f| f.load(Ordering::Relaxed))
}

/// Clear the request; true when there was one.
pub fn clear() -> bool {
    REQUESTED
        .get()
        .is_some_and(|f| f.swap(false, Ordering::Relaxed))
}
