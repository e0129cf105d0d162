//! Ctrl-C while the core works: SIGINT also sets the core's stop flag
//! ([`mrrt_core::cancel`]), registered with `signal-hook`, which hands the signal on to the
//! handler it found (Python's, which marks the `KeyboardInterrupt` that
//! [`crate::errors::detached`] then raises).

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
