//! The exceptions Python sees, and how core errors and panics become them.
//!
//! A bad scenario raises `ScenarioError`, a bad planner name, parameter, seed or path raises
//! `ParameterError`; both subclass `ValueError` and read `field: what is wrong and what is
//! allowed`. A panic in the core is caught and raised as `RuntimeError` saying it is a bug,
//! never as pyo3's `PanicException`.

use mrrt_core::dynamic::SimError;
use mrrt_core::params::ParameterError as CoreParameterError;
use mrrt_core::wsn::WsnError;
use mrrt_core::ScenarioError as CoreScenarioError;
use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::panic::{catch_unwind, AssertUnwindSafe};

create_exception!(
    mrrt,
    ScenarioError,
    PyValueError,
    "A scenario is invalid. The message reads `field: what is wrong and what is allowed`."
);
create_exception!(
    mrrt,
    ParameterError,
    PyValueError,
    "A planner name, parameter, seed or path is invalid. The message reads `name: what is wrong and what is allowed`."
);

pub(crate) fn scenario_error(e: CoreScenarioError) -> PyErr {
    ScenarioError::new_err(e.to_string())
}

pub(crate) fn parameter_error(e: CoreParameterError) -> PyErr {
    ParameterError::new_err(e.to_string())
}

pub(crate) fn wsn_error(e: WsnError) -> PyErr {
    match e {
        WsnError::Scenario(e) => scenario_error(e),
        WsnError::Parameter(e) => parameter_error(e),
    }
}

pub(crate) fn sim_error(e: SimError) -> PyErr {
    match e {
        SimError::Scenario(e) => scenario_error(e),
        SimError::Parameter(e) => parameter_error(e),
    }
}

/// A failure of the binding itself (a core value that did not convert): a bug, not bad input.
pub(crate) fn internal_error(what: impl std::fmt::Display) -> PyErr {
    PyRuntimeError::new_err(format!("internal error in mrrt: {what}"))
}

/// Run `f`, turning a panic into a `RuntimeError` that names it a bug: a panic must never
/// reach Python as `PanicException` (a `BaseException` that `except Exception` misses).
pub(crate) fn guarded<T>(what: &str, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string());
        Err(PyRuntimeError::new_err(format!(
            "internal error in mrrt-core while {what}: {msg} (this is a bug in mrrt; please report it with the scenario, planner, seed and parameters)"
        )))
    })
}

/// Run `f` with the GIL released (other Python threads go on meanwhile), panics guarded.
/// Ctrl-C meanwhile stops the core's work within a few iterations and raises
/// `KeyboardInterrupt` here ([`crate::interrupt`]).
pub(crate) fn detached<T: Send>(
    py: Python<'_>,
    what: &str,
    f: impl FnOnce() -> PyResult<T> + Send,
) -> PyResult<T> {
    crate::interrupt::arm();
    let out = py.detach(|| guarded(what, f));
    if mrrt_core::cancel::clear() {
        // Python's own handler ran too (ours hands the signal on): raise what it asks for.
        py.check_signals()?;
        return Err(pyo3::exceptions::PyKeyboardInterrupt::new_err(format!(
            "interrupted while {what}"
        )));
    }
    out
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    Ok(())
}
