//! Ctrl-C while the core works: SIGINT also sets the core's stop flag
//! ([`mrrt_core::cancel`]), registered with `signal-hook`, which hands the signal on to the
//! handler it found (Python's, which marks the `KeyboardInterrupt` that
//! [`crate::errors::detached`] then raises).

use pyo3::prelude::*;
use std::sync::Once;

static ARMED: Once = Once::new();

/// Make sure Ctrl-C reaches the core (once per process; a no-op without POSIX signals).
pub(crate) fn arm() {
    ARMED.call_once(|| {
        #[cfg(unix)]
        {
            // A failure leaves Ctrl-C as it was: handled when the call returns.
            let _ =
                signal_hook::flag::register(signal_hook::consts::SIGINT, mrrt_core::cancel::flag());
        }
    });
}

/// A whole command's wall-clock limit: every core call running now or later stops once
/// `seconds` have passed (as if its own time limit had); `None` lifts it.
#[pyfunction]
#[pyo3(signature = (seconds))]
fn set_deadline(seconds: Option<f64>) -> PyResult<()> {
    if let Some(s) = seconds.filter(|s| !(s.is_finite() && *s >= 0.0)) {
        return Err(crate::errors::ParameterError::new_err(format!(
            "seconds: must be a finite number >= 0, got {s}"
        )));
    }
    mrrt_core::cancel::set_deadline(seconds);
    Ok(())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(set_deadline, m)?)
}
