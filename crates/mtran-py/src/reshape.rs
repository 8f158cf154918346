//! `plan_changing_shape`: a plan that may change the robot's shape, from Python.

use crate::errors::ScenarioError;
use crate::interruptible;
use crate::plan::{PyScenario, setting_value};
use mtran::Overrides;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Plans a scenario whose robot may change its shape (`reconfigure: true`): its first
/// structure alone and each change of shape into another offered structure side by side
/// (`mtran::reshape::plan_changing_shape`), keeping the solved plan of the shortest duration
/// (the first structure alone among equals). Returns the kept plan's `plan.json` as a dict:
/// `solved`, `structures_along`, `counts` (`path_steps`, `reconfigurations`,
/// `bond_changes`, `motions`), `legs` (each locomotion's robot and steps, the change's
/// sequence and the module playing each part of the new structure), `tried` (every plan
/// tried and why it was or was not kept); a plan that keeps its shape has the keys of a plain
/// run's `plan.json` and `tried`. With `out`, also writes the plan's files there as the
/// `plan` command does. Keyword arguments override planner parameters as for `plan()`.
/// Raises `ScenarioError` when the structures cannot change into each other or nothing could
/// be planned; releases the GIL; Ctrl-C stops it with `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (scenario, *, out = None, model_dir = None, **settings))]
pub(crate) fn plan_changing_shape<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    out: Option<PathBuf>,
    model_dir: Option<PathBuf>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyAny>> {
    use mtran::reshape::Chosen;
    let cancel = Arc::new(AtomicBool::new(false));
    let mut overrides = Overrides {
        cancel: Some(cancel.clone()),
        cancel_replay: Some(cancel.clone()),
        model_dir,
        ..Default::default()
    };
    for (k, v) in settings.into_iter().flat_map(|d| d.iter()) {
        let name: String = k.extract()?;
        if !v.is_none() {
            overrides.set(&name, setting_value(&name, &v)?).map_err(pyo3::exceptions::PyTypeError::new_err)?;
        }
    }
    let scenario = scenario.inner.clone();
    let text = interruptible(py, &cancel, move || -> Result<String, String> {
        let tried = mtran::reshape::plan_changing_shape(&scenario, &overrides).map_err(|e| e.to_string())?;
        let names: Vec<String> = scenario
            .structures()
            .iter()
            .map(|s| s.robot().map_or_else(|_| String::new(), |r| r.name().into()))
            .collect();
        let rows = tried.rows(&names);
        let plan = match tried.chosen().or_else(|| tried.alone.as_ref().ok().map(|_| Chosen::Alone)) {
            Some(Chosen::Alone) => {
                let l = tried.alone.as_ref().map_err(Clone::clone)?;
                if let Some(dir) = &out {
                    l.run.write(&l.system, dir).map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
                }
                let mut v = l.run.plan_json(&l.system);
                v["tried"] = rows;
                v
            }
            Some(Chosen::Change(k)) => {
                let p = tried.changes[k].2.as_ref().map_err(|f| f.why.clone())?;
                if let Some(dir) = &out {
                    p.write(dir, rows.clone()).map_err(|e| format!("cannot write {}: {e}", dir.display()))?;
                }
                p.plan_json(rows)
            }
            None => return Err(format!("no plan for this scenario: {rows}")),
        };
        Ok(plan.to_string())
    })?
    .map_err(ScenarioError::new_err)?;
    py.import("json")?.call_method1("loads", (text,))
}
