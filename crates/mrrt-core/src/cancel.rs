//! Cancellation: one process-wide flag that a caller sets (the Python binding does on Ctrl-C)
//! and every long loop reads, so that work stops within a few iterations. A search that sees
//! it ends as if its time limit had passed; the caller, which set it, knows the difference.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, OnceLock};
use std::time::Instant;

static REQUESTED: OnceLock<Arc<AtomicBool>> = OnceLock::new();

/// The flag itself, for a signal handler to set (`signal_hook::flag::register`, say).
pub fn flag() -> Arc<AtomicBool> {
    REQUESTED.get_or_init(Default::default).clone()
}

/// Ask every running search, simulation and mission to stop.
pub fn request() {
    flag().store(true, Ordering::Relaxed);
}

/// Nanoseconds after [`EPOCH`] past which every loop stops as if cancelled; 0: no deadline.
static DEADLINE_NS: AtomicU64 = AtomicU64::new(0);
/// The instant deadlines are counted from.
static EPOCH: OnceLock<Instant> = OnceLock::new();

/// Stop every running and later search, simulation and mission once `seconds` of wall clock
/// have passed from now (a whole command's limit, over the per-call ones); `None` lifts it.
/// Work cut by it ends as if its own time limit had passed.
pub fn set_deadline(seconds: Option<f64>) {
    let epoch = *EPOCH.get_or_init(Instant::now);
    let ns = seconds.map_or(0, |s| {
        let at = epoch.elapsed().as_secs_f64() + s.max(0.0);
        ((at * 1e9) as u64).max(1)
    });
    DEADLINE_NS.store(ns, Ordering::Relaxed);
}

/// Whether a stop was asked for (and not yet cleared), or the deadline passed.
#[inline]
pub fn requested() -> bool {
    REQUESTED.get().is_some_and(|f| f.load(Ordering::Relaxed)) || past_deadline()
}

#[inline]
fn past_deadline() -> bool {
    let ns = DEADLINE_NS.load(Ordering::Relaxed);
    ns != 0
        && EPOCH
            .get()
            .is_some_and(|e| e.elapsed().as_nanos() as u64 >= ns)
}

/// Clear the request; true when there was one.
pub fn clear() -> bool {
    REQUESTED
        .get()
        .is_some_and(|f| f.swap(false, Ordering::Relaxed))
}
