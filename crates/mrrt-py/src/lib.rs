//! PyO3 bindings of mrrt-core (filled in by the bindings work).
