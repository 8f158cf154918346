//! `learn`: a coherent structure's stances, inputs, input set and motion model
//! (`mtran::learn`), from Python.

use crate::core::PyRobot;
use crate::interruptible;
use mtran::learn::{Behaviour, LearnError, LearnSettings};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

fn behaviour(name: &str) -> PyResult<Behaviour> {
    Behaviour::ALL.into_iter().find(|b| b.name() == name).ok_or_else(|| {
        let all: Vec<&str> = Behaviour::ALL.iter().map(|b| b.name()).collect();
        PyValueError::new_err(format!("unknown behaviour `{name}` (expected one of {})", all.join(", ")))
    })
}

/// Learns `robot` into the folder `out` as the `learn` command does: its stances, one checked
/// input per stance and behaviour, `NAME_learned.ron`, `NAME_learned.mtm` and `learn.json`;
/// resumes from what a stopped run saved there. Returns the report (`learn.json`) as JSON
/// text; `mtran.learn` gives it as a dict. With `list_tasks`, only finds the stances and
/// returns the searches' keys as a JSON list (`mtran::learn::learn_tasks`); with `task`, runs
/// that one search into `out/progress` and returns `{"task": key, "reused": bool}`
/// (`mtran::learn::learn_task`): how `mtran.learn` spreads the searches over Ray.
#[pyfunction]
#[pyo3(signature = (robot, out, *, seed = 1, generations = 25, stances = 2, starts = 2, check_starts = 3,
    candidates = 6, tip_seconds = 20.0, behaviours = None, stance_values = None, veer_deg = 10.0, spin_penalty = 10.0, low_height = 1.2, max_amplitude = 30.0, max_rise = 1.0, threads = 0,
    list_tasks = false, task = None))]
#[allow(clippy::too_many_arguments)]
fn _learn(
    py: Python<'_>,
    robot: &PyRobot,
    out: PathBuf,
    seed: u64,
    generations: usize,
    stances: usize,
    starts: usize,
    check_starts: usize,
    candidates: usize,
    tip_seconds: f64,
    behaviours: Option<Vec<String>>,
    stance_values: Option<Vec<f64>>,
    veer_deg: f64,
    spin_penalty: f64,
    low_height: f64,
    max_amplitude: f64,
    max_rise: f64,
    threads: usize,
    list_tasks: bool,
    task: Option<String>,
) -> PyResult<String> {
    let defaults = LearnSettings::default();
    let behaviours = match behaviours {
        Some(v) => v.iter().map(|b| behaviour(b)).collect::<PyResult<Vec<_>>>()?,
        None => defaults.behaviours.clone(),
    };
    let settings = LearnSettings {
        seed,
        generations,
        stances,
        starts,
        check_starts,
        candidates,
        tip_seconds,
        behaviours,
        stance_values: stance_values.unwrap_or(defaults.stance_values.clone()),
        veer_deg,
        spin_penalty,
        low_height,
        max_amplitude,
        max_rise,
        threads,
        ..defaults
    };
    settings.validate().map_err(|e| PyValueError::new_err(e.to_string()))?;
    let robot = (*robot.inner).clone();
    let cancel = Arc::new(AtomicBool::new(false));
    let c = cancel.clone();
    let text = interruptible(py, &cancel, move || {
        let stop = || c.load(Ordering::Relaxed);
        if list_tasks {
            mtran::learn::learn_tasks(&robot, &settings, &out).map(|keys| serde_json::json!(keys).to_string())
        } else if let Some(key) = task {
            mtran::learn::learn_task(&robot, &settings, &out, &key, &stop)
                .map(|reused| serde_json::json!({"task": key, "reused": reused}).to_string())
        } else {
            mtran::learn::learn(robot, &settings, &out, &|_| {}, &stop)
                .map(|r| serde_json::to_string(&r).expect("plain data"))
        }
    })?;
    text.map_err(|e| match e {
        LearnError::Settings(e) => PyValueError::new_err(e),
        e => PyRuntimeError::new_err(e.to_string()),
    })
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(_learn, m)?)?;
    Ok(())
}
