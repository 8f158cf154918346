//! The benchmark sweep's pieces for `mtran.bench` (`python/mtran/_bench.py`): the runs of a
//! sweep file, one run, the finished runs, and the outputs. Records cross as JSON text so that
//! any executor (processes, Ray) can carry them.

use crate::errors::scenario_error;
use crate::interruptible;
use mtran::bench::{BenchSpec, RunRecord, finished, run_one, save_record, write_results};
use pyo3::prelude::*;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

fn load(spec: &PathBuf) -> PyResult<BenchSpec> {
    BenchSpec::load(spec).map_err(scenario_error)
}

fn record_of(text: &str) -> PyResult<RunRecord> {
    serde_json::from_str(text).map_err(|e| pyo3::exceptions::PyValueError::new_err(format!("not a run record: {e}")))
}

/// The runs of a sweep file as `(scenario file, planner name, seed, external)`, in run order
/// (`external`: the planner's runs come from another program); checks the file and every
/// scenario it names first.
#[pyfunction(name = "_bench_runs")]
fn bench_runs(spec: PathBuf) -> PyResult<Vec<(String, String, u64, bool)>> {
    let s = load(&spec)?;
    s.check_scenarios().map_err(scenario_error)?;
    Ok(s.runs()
        .iter()
        .map(|k| {
            let p = &s.planners[k.planner];
            (s.scenarios[k.scenario].display().to_string(), p.name.clone(), k.seed, p.external)
        })
        .collect())
}

/// A sweep file as a dict (its fields: `name`, `scenarios`, `planners`, `seeds`, the limits,
/// `threads_per_run`, `jobs`), after checking it.
#[pyfunction(name = "_bench_spec")]
fn bench_spec<'py>(py: Python<'py>, spec: PathBuf) -> PyResult<Bound<'py, PyAny>> {
    let s = load(&spec)?;
    py.import("json")?.call_method1("loads", (serde_json::to_string(&s).expect("a sweep serialises"),))
}

/// Runs run `index` of a sweep file and returns its record as JSON. Releases the GIL;
/// Ctrl-C stops it with `KeyboardInterrupt`.
#[pyfunction(name = "_bench_run")]
fn bench_run(py: Python<'_>, spec: PathBuf, index: usize) -> PyResult<String> {
    let s = load(&spec)?;
    let key = *s.runs().get(index).ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("no run {index}")))?;
    let cancel = Arc::new(AtomicBool::new(false));
    let c = cancel.clone();
    let r = interruptible(py, &cancel, move || run_one(&s, &key, Some(c)))?.map_err(scenario_error)?;
    Ok(serde_json::to_string(&r).expect("a record serialises"))
}

/// The records (JSON, or `None`) of the runs of a sweep already finished in `out`.
#[pyfunction(name = "_bench_finished")]
fn bench_finished(spec: PathBuf, out: PathBuf) -> PyResult<Vec<Option<String>>> {
    let s = load(&spec)?;
    Ok(finished(&out, &s).into_iter().map(|r| r.map(|r| serde_json::to_string(&r).expect("json"))).collect())
}

/// Removes the saved runs of a sweep's own planners from `out` (not those of external ones).
#[pyfunction(name = "_bench_forget")]
fn bench_forget(spec: PathBuf, out: PathBuf) -> PyResult<()> {
    let s = load(&spec)?;
    mtran::bench::forget(&out, &s).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
}

/// Saves the record (JSON) of run `index` under `out/runs/`, as the `bench` command does.
#[pyfunction(name = "_bench_save")]
fn bench_save(spec: PathBuf, index: usize, record: &str, out: PathBuf) -> PyResult<()> {
    let s = load(&spec)?;
    let key = *s.runs().get(index).ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("no run {index}")))?;
    save_record(&out, &s, &key, &record_of(record)?).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
}

/// Writes the OMPL logs, `runs.csv` and `summary.md` of the records (JSON or `None`, in run
/// order) into `out`; returns the files written.
#[pyfunction(name = "_bench_write")]
fn bench_write(spec: PathBuf, records: Vec<Option<String>>, out: PathBuf, total_seconds: f64) -> PyResult<Vec<String>> {
    let s = load(&spec)?;
    let records = records.iter().map(|r| r.as_deref().map(record_of).transpose()).collect::<PyResult<Vec<_>>>()?;
    let files = write_results(&out, &s, &records, total_seconds)
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))?;
    Ok(files.iter().map(|f| f.display().to_string()).collect())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bench_runs, m)?)?;
    m.add_function(wrap_pyfunction!(bench_spec, m)?)?;
    m.add_function(wrap_pyfunction!(bench_run, m)?)?;
    m.add_function(wrap_pyfunction!(bench_finished, m)?)?;
    m.add_function(wrap_pyfunction!(bench_save, m)?)?;
    m.add_function(wrap_pyfunction!(bench_forget, m)?)?;
    m.add_function(wrap_pyfunction!(bench_write, m)?)?;
    Ok(())
}
