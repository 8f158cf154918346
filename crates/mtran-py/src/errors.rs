//! The package's exception classes and the mapping from the Rust errors.
//!
//! `MtranError` is the base of all; `RobotError`, `NetworkError` (a robot whose oscillator
//! network is not a tree), `ParamError`, `InputSetError`, `SimError` and `ScenarioError`
//! derive from it. Errors read from a file carry `file`, `line` and `column` attributes
//! (`None` when not known).

use mtran::ScenarioError as RsScenarioError;
use mtran_core::input_set::InputSetError as RsInputSetError;
use mtran_core::params::ParamError as RsParamError;
use mtran_core::robot::RobotError as RsRobotError;
use mtran_core::source::SourceError;
use mtran_sim::SimError as RsSimError;
use pyo3::create_exception;
use pyo3::exceptions::PyException;
use pyo3::prelude::*;

create_exception!(mtran, MtranError, PyException, "Base class of every error mtran raises.");
create_exception!(mtran, RobotError, MtranError, "A robot description that cannot be read or is invalid.");
create_exception!(mtran, NetworkError, RobotError, "An oscillator network with a loop, a gap or a bad edge.");
create_exception!(mtran, ParamError, MtranError, "Parameters that are not finite or have the wrong length.");
create_exception!(mtran, InputSetError, MtranError, "An input set that cannot be read or is empty.");
create_exception!(mtran, SimError, MtranError, "A simulation that cannot be built or run.");
create_exception!(mtran, ScenarioError, MtranError, "A scenario that cannot be read or planned.");

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("MtranError", py.get_type::<MtranError>())?;
    m.add("RobotError", py.get_type::<RobotError>())?;
    m.add("NetworkError", py.get_type::<NetworkError>())?;
    m.add("ParamError", py.get_type::<ParamError>())?;
    m.add("InputSetError", py.get_type::<InputSetError>())?;
    m.add("SimError", py.get_type::<SimError>())?;
    m.add("ScenarioError", py.get_type::<ScenarioError>())?;
    Ok(())
}

/// Sets `file`, `line`, `column` on an exception (from a source error, or `None`).
fn with_location(err: PyErr, source: Option<&SourceError>) -> PyErr {
    Python::attach(|py| {
        let v = err.value(py);
        let (file, line, column) = match source {
            Some(s) if s.line > 0 => (Some(s.file.clone()), Some(s.line), Some(s.column)),
            Some(s) => (Some(s.file.clone()), None, None),
            None => (None, None, None),
        };
        let _ = v.setattr("file", file);
        let _ = v.setattr("line", line);
        let _ = v.setattr("column", column);
    });
    err
}

pub(crate) fn robot_error(e: RsRobotError) -> PyErr {
    match &e {
        RsRobotError::Source(s) => with_location(RobotError::new_err(e.to_string()), Some(s)),
        RsRobotError::Network { .. } => with_location(NetworkError::new_err(e.to_string()), None),
        _ => with_location(RobotError::new_err(e.to_string()), None),
    }
}

pub(crate) fn param_error(e: RsParamError) -> PyErr {
    with_location(ParamError::new_err(e.to_string()), None)
}

pub(crate) fn input_set_error(e: RsInputSetError) -> PyErr {
    match &e {
        RsInputSetError::Source(s) => with_location(InputSetError::new_err(e.to_string()), Some(s)),
        _ => with_location(InputSetError::new_err(e.to_string()), None),
    }
}

pub(crate) fn sim_error(e: RsSimError) -> PyErr {
    if e == RsSimError::Cancelled {
        return pyo3::exceptions::PyKeyboardInterrupt::new_err("cancelled");
    }
    with_location(SimError::new_err(e.to_string()), None)
}

pub(crate) fn scenario_error(e: RsScenarioError) -> PyErr {
    match e {
        RsScenarioError::Robot(r) => robot_error(r),
        RsScenarioError::Inputs(i) => input_set_error(i),
        RsScenarioError::Source(s) => with_location(ScenarioError::new_err(s.to_string()), Some(&s)),
        other => with_location(ScenarioError::new_err(other.to_string()), None),
    }
}
