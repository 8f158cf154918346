//! `mtran.generate`: a set of checked problems of one family, as `mtran generate` writes it.

use crate::errors::scenario_error;
use crate::interruptible;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// Writes `count` checked problems of `family` (`walls`, `boxes`, `corridors`, `gap`,
/// `overhead` or `mixed`) drawn from `seed` into the folder `out`, as the `generate` command
/// does; returns a dict: `written` (the file paths, in order) and `rejected` (draws rejected,
/// by reason). Problem `i` depends on `seed` and `i` alone. Raises `ValueError` for an
/// unknown family or a count outside `1..=100000`.
#[pyfunction]
fn generate<'py>(py: Python<'py>, family: &str, count: usize, seed: u64, out: PathBuf) -> PyResult<Bound<'py, PyDict>> {
    let fam = mtran::generate::Family::from_name(family).map_err(pyo3::exceptions::PyValueError::new_err)?;
    if !(1..=100_000).contains(&count) {
        return Err(pyo3::exceptions::PyValueError::new_err(format!("count {count} must be in 1..=100000")));
    }
    let cancel = Arc::new(AtomicBool::new(false));
    let set =
        interruptible(py, &cancel, move || mtran::generate::generate(fam, count, seed))?.map_err(scenario_error)?;
    mtran::generate::write(&set, fam, seed, &out)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("cannot write {}: {e}", out.display())))?;
    let d = PyDict::new(py);
    let written: Vec<PathBuf> = set.scenarios.iter().map(|s| out.join(format!("{}.ron", s.name))).collect();
    d.set_item("written", written)?;
    let mut why: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &set.rejected {
        *why.entry(r.text()).or_default() += 1;
    }
    d.set_item("rejected", why)?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(generate, m)?)?;
    Ok(())
}
