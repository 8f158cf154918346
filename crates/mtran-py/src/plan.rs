//! `Scenario`, `plan` and its result (`PlanResult`, `Tree`, `Replay`).

use crate::core::PyParams;
use crate::errors::{ScenarioError, scenario_error};
use crate::interruptible;
use crate::sim::{PyObstacle, PySimulator};
use crate::state::{PyState, Samples};
use mtran::{Overrides, PlanRun, Scenario, Start, System};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A planning problem: robot, bounds, start, goal, obstacles, inputs, planner and physics
/// settings. Read from a RON file (`scenarios/*.ron`) or built from a dict.
#[pyclass(name = "Scenario", module = "mtran", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    pub(crate) inner: Scenario,
}

fn json_of(obj: &Bound<'_, PyAny>) -> PyResult<String> {
    obj.py().import("json")?.call_method1("dumps", (obj,))?.extract()
}

#[pymethods]
impl PyScenario {
    /// Reads a scenario file (RON); errors carry `file`, `line` and `column`.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(Self { inner: Scenario::load(&path).map_err(scenario_error)? })
    }

    /// Parses scenario RON text; `file` labels errors.
    #[staticmethod]
    #[pyo3(signature = (text, file = "<string>"))]
    fn from_ron(text: &str, file: &str) -> PyResult<Self> {
        Ok(Self { inner: Scenario::from_ron(text, file).map_err(scenario_error)? })
    }

    /// Builds a scenario from a dict of the same shape as `to_dict()` returns (missing
    /// `inputs`, `planner` fields and `physics` take their defaults).
    #[staticmethod]
    fn from_dict(d: &Bound<'_, PyDict>) -> PyResult<Self> {
        let json = json_of(d.as_any())?;
        let inner: Scenario =
            serde_json::from_str(&json).map_err(|e| ScenarioError::new_err(format!("scenario dict: {e}")))?;
        Ok(Self { inner })
    }

    /// The scenario as plain Python data.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_string(&self.inner).expect("a scenario serialises");
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// Start pose `(X, Y, Theta)`.
    #[getter]
    fn start(&self) -> (f64, f64, f64) {
        self.inner.start
    }

    /// Goal pose `(X, Y, Theta)`.
    #[getter]
    fn goal(&self) -> (f64, f64, f64) {
        self.inner.goal.pose
    }

    /// The obstacles.
    #[getter]
    fn obstacles(&self) -> Vec<PyObstacle> {
        self.inner.obstacles.iter().map(|o| PyObstacle { inner: *o }).collect()
    }

    /// Bounds `((xmin, ymin), (xmax, ymax))`, u.
    #[getter]
    fn bounds(&self) -> ([f64; 2], [f64; 2]) {
        (self.inner.bounds.min, self.inner.bounds.max)
    }

    /// A simulator of this scenario's robot, obstacles, bounds and physics.
    fn simulator(&self) -> PyResult<PySimulator> {
        let system = System::new(self.inner.clone()).map_err(scenario_error)?;
        Ok(PySimulator { inner: Arc::new(system.sim) })
    }

    fn __repr__(&self) -> String {
        format!("Scenario(name={:?}, obstacles={})", self.inner.name, self.inner.obstacles.len())
    }
}

/// The explored tree: vertex poses and edges.
#[pyclass(name = "Tree", module = "mtran", frozen)]
pub struct PyTree {
    vertices: Vec<f64>,
    edges: Vec<i64>,
}

#[pymethods]
impl PyTree {
    /// Vertex poses X, Y (u), Theta (degrees), shape (N, 3); vertex 0 is the start.
    #[getter]
    fn vertices<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_vec((self.vertices.len() / 3, 3), self.vertices.clone())
            .expect("3 per vertex")
            .into_pyarray(py)
    }

    /// Edges `(parent, child, input index)`, shape (N - 1, 3).
    #[getter]
    fn edges<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        Array2::from_shape_vec((self.edges.len() / 3, 3), self.edges.clone()).expect("3 per edge").into_pyarray(py)
    }

    fn __len__(&self) -> usize {
        self.vertices.len() / 3
    }

    fn __repr__(&self) -> String {
        format!("Tree(vertices={})", self.vertices.len() / 3)
    }
}

/// The path replayed from the start in a fresh simulation.
#[pyclass(name = "Replay", module = "mtran", frozen)]
pub struct PyReplay {
    reached_goal: bool,
    collisions: usize,
    final_pose: [f64; 3],
    cancelled: bool,
    samples: Samples,
}

#[pymethods]
impl PyReplay {
    /// Whether the replay ends in the goal region.
    #[getter]
    fn reached_goal(&self) -> bool {
        self.reached_goal
    }

    /// Steps of the replay that were invalid.
    #[getter]
    fn collisions(&self) -> usize {
        self.collisions
    }

    /// Final pose `(X, Y, Theta)`.
    #[getter]
    fn final_pose(&self) -> (f64, f64, f64) {
        (self.final_pose[0], self.final_pose[1], self.final_pose[2])
    }

    /// Whether the replay was cancelled (Ctrl-C) before its end; it then confirms nothing.
    #[getter]
    fn cancelled(&self) -> bool {
        self.cancelled
    }

    /// Sample times along the path, s, shape (N,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        self.samples.t(py)
    }

    /// Module 1's pose along the path (X, Y in u, Theta in degrees), shape (N, 3).
    #[getter]
    fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.samples.pose(py)
    }

    /// Joint angles along the path, degrees, shape (N, actuators).
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.samples.joints(py)
    }

    /// `{"reached_goal": ..., "collisions": ..., "final_pose": [...], "cancelled": ...}` as in
    /// `plan.json`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("reached_goal", self.reached_goal)?;
        d.set_item("collisions", self.collisions)?;
        d.set_item("final_pose", self.final_pose.to_vec())?;
        d.set_item("cancelled", self.cancelled)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!(
            "Replay(reached_goal={}, collisions={}, final_pose={:?}, cancelled={})",
            self.reached_goal, self.collisions, self.final_pose, self.cancelled
        )
    }
}

/// The result of `mtran.plan`: the same content as the `plan` command's outputs.
#[pyclass(name = "PlanResult", module = "mtran", frozen)]
pub struct PyPlanResult {
    system: Arc<System>,
    run: PlanRun,
}

#[pymethods]
impl PyPlanResult {
    /// `"exact"`, `"approximate"`, `"timeout"`, `"stuck"` (no progress toward the goal for
    /// `stuck_steps` executed steps or `stuck_seconds`; `reason` says more), `"invalid_start"` or
    /// `"invalid_goal"`.
    #[getter]
    fn status(&self) -> &'static str {
        self.run.solution.status.name()
    }

    /// Exact, and the replay confirmed it: ran to its end (not cancelled) and reached the goal
    /// touching nothing.
    #[getter]
    fn solved(&self) -> bool {
        self.run.solved()
    }

    /// Why the planner stopped short of the goal, in words, where it can say more than the
    /// status (a stuck run: since when and how far from the goal); else `None`.
    #[getter]
    fn reason(&self) -> Option<String> {
        self.run.solution.reason.clone()
    }

    /// The steps executed and refused (the model planner's), one dict each: `from` (the
    /// pose it started from), `input_index` and `reason` (`touched obstacle 2`, `left the
    /// bounds`, `tipped over`, `the physics blew up`).
    #[getter]
    fn discarded<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = py.import("json")?;
        json.call_method1("loads", (self.run.discarded_json().to_string(),))
    }

    /// The path: one dict per step with `input_index`, `params` (a `Params`), `pose`
    /// `(X, Y, Theta)` reached and the exact `state` there.
    #[getter]
    fn path<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let mut out = Vec::new();
        for &v in self.run.solution.path.iter().skip(1) {
            let vx = &self.run.data.vertices[v];
            let d = PyDict::new(py);
            d.set_item("input_index", vx.input)?;
            d.set_item("params", vx.input.map(|i| PyParams { inner: self.system.inputs[i] }))?;
            let p = vx.state.pose;
            d.set_item("pose", (p.x, p.y, p.theta_deg))?;
            d.set_item("state", PyState { inner: vx.state.state.clone() })?;
            out.push(d);
        }
        Ok(out)
    }

    /// The explored tree.
    #[getter]
    fn tree(&self) -> PyTree {
        let d = &self.run.data;
        let vertices =
            d.vertices.iter().flat_map(|v| [v.state.pose.x, v.state.pose.y, v.state.pose.theta_deg]).collect();
        let edges = d.edges().flat_map(|(p, c, i)| [p as i64, c as i64, i as i64]).collect();
        PyTree { vertices, edges }
    }

    /// The replay of the path from the start in a fresh simulation, with its trajectory.
    fn replay(&self) -> PyReplay {
        let r = &self.run.replay;
        let mut samples = Samples::new(self.system.sim.robot().actuator_count());
        for (k, step) in r.steps.iter().enumerate() {
            samples.push(step, k > 0);
        }
        PyReplay {
            reached_goal: r.reached_goal,
            collisions: r.collisions,
            final_pose: r.final_pose,
            cancelled: r.cancelled,
            samples,
        }
    }

    /// Iterations run.
    #[getter]
    fn iterations(&self) -> usize {
        self.run.solution.iterations
    }

    /// Rollouts made.
    #[getter]
    fn rollouts(&self) -> usize {
        self.run.solution.rollouts
    }

    /// The `counts` of `plan.json` as a dict: `iterations`, `nodes`, `rollouts` (physics
    /// rollouts made to plan), `trapped`; for the model planner also `searches`, `repairs`,
    /// `expansions`, `model_edges`, `discarded`, `primitives`, `waypoints`, `backtracks`,
    /// `untrusted`, `physics_searches`, `physics_reached`, `physics_rollouts`.
    #[getter]
    fn counts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = py.import("json")?;
        json.call_method1("loads", (self.run.counts_json().to_string(),))
    }

    /// Wall time of the run, s.
    #[getter]
    fn wall_seconds(&self) -> f64 {
        self.run.wall_seconds
    }

    /// The seed used.
    #[getter]
    fn seed(&self) -> u64 {
        self.run.seed
    }

    /// `plan.json` as text: the same content the `plan` command writes.
    fn to_json(&self) -> String {
        serde_json::to_string_pretty(&self.run.plan_json(&self.system)).expect("json")
    }

    /// Writes `plan.json`, `tree.json`, `trajectory.csv`, `tree.svg`, `snapshots.svg` and
    /// `replay.glb` into `out` (atomically, as the `plan` command does).
    fn write(&self, out: PathBuf) -> PyResult<()> {
        self.run.write(&self.system, &out).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))
    }

    /// `replay.glb` as bytes: the replayed path as an animated glTF 2.0 binary (one node per
    /// rigid body, then the ground, the obstacles, start and goal; Y up, metres).
    fn replay_glb<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, pyo3::types::PyBytes>> {
        let bytes =
            self.run.replay_glb(&self.system).map_err(|e| pyo3::exceptions::PyOSError::new_err(e.to_string()))?;
        Ok(pyo3::types::PyBytes::new(py, &bytes))
    }

    /// `tree.svg` as text (the paper's Fig. 13).
    fn tree_svg(&self) -> String {
        self.run.tree_svg(&self.system)
    }

    /// `snapshots.svg` as text (the paper's Figs. 11-12).
    fn snapshots_svg(&self) -> String {
        self.run.snapshots_svg(&self.system)
    }

    fn __repr__(&self) -> String {
        format!(
            "PlanResult(status={:?}, steps={}, nodes={})",
            self.status(),
            self.run.path_inputs().len(),
            self.run.data.vertices.len()
        )
    }
}

/// Plans `scenario` with the planner its settings name (the model planner unless
/// `kind="Rrt"`); keyword arguments override any declared planner parameter
/// (`planner_params()`: `seed`, `threads`, `time_limit`, `max_iterations` (the RRT's
/// iteration limit, or the model planner's limit on physics steps), `max_rollouts`, `kind`,
/// `weight`, `candidates`, ...), each checked against its range. The model
/// planner reads motion models other than the built-in one from `model_dir` (default
/// `models`) and builds a missing one only when `build_model` is true, within the time
/// limit (a build that does not fit raises `ScenarioError`; `build_model()` has no limit). A
/// scenario that lets the robot change its shape (`reconfigure: true`) raises `ScenarioError`:
/// `plan_changing_shape()` plans it. Releases the GIL; Ctrl-C stops it with
/// `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (scenario, *, model_dir = None, build_model = false, **settings))]
fn plan(
    py: Python<'_>,
    scenario: &PyScenario,
    model_dir: Option<PathBuf>,
    build_model: bool,
    settings: Option<&Bound<'_, PyDict>>,
) -> PyResult<PyPlanResult> {
    if scenario.inner.reconfigure {
        return Err(ScenarioError::new_err(
            "this scenario lets the robot change its shape (reconfigure: true): plan it with mtran.plan_changing_shape",
        ));
    }
    let system = Arc::new(System::new(scenario.inner.clone()).map_err(scenario_error)?);
    let cancel = Arc::new(AtomicBool::new(false));
    let mut overrides = Overrides {
        cancel: Some(cancel.clone()),
        cancel_replay: Some(cancel.clone()),
        model_dir,
        build_model,
        ..Default::default()
    };
    for (k, v) in settings.into_iter().flat_map(|d| d.iter()) {
        let name: String = k.extract()?;
        if v.is_none() {
            continue;
        }
        overrides.set(&name, setting_value(&name, &v)?).map_err(pyo3::exceptions::PyTypeError::new_err)?;
    }
    // The overrides are checked with the scenario's own settings, before the robot settles.
    let settings = system.settings(&overrides).map_err(scenario_error)?;
    let sys = system.clone();
    let run = interruptible(py, &cancel, move || -> Result<PlanRun, mtran::ScenarioError> {
        let start = sys.start(Start::Seeded(&settings))?;
        sys.run(start, &overrides, &mut |_| {})
    })?
    .map_err(scenario_error)?;
    Ok(PyPlanResult { system, run })
}

/// The Python value of keyword argument `name` as the declared parameter's type.
pub(crate) fn setting_value(name: &str, v: &Bound<'_, PyAny>) -> PyResult<mtran::mtran_rrt::Value> {
    use mtran::mtran_rrt::{Value, settings::table::Type};
    let p = mtran::mtran_rrt::settings::param(name).ok_or_else(|| {
        let names: Vec<&str> = mtran::mtran_rrt::PARAMS.iter().map(|p| p.name).collect();
        pyo3::exceptions::PyTypeError::new_err(format!(
            "plan() got an unexpected keyword argument {name:?} (planner parameters: {})",
            names.join(", ")
        ))
    })?;
    let wrong = |what: &str| pyo3::exceptions::PyTypeError::new_err(format!("{name} takes {what}"));
    Ok(match p.ty {
        Type::Int => {
            if v.is_instance_of::<pyo3::types::PyBool>() {
                return Err(wrong("a whole number"));
            }
            let n: i128 = v.extract().map_err(|_| wrong("a whole number"))?;
            match u64::try_from(n) {
                Ok(n) => Value::Int(n),
                // A negative count: out of its range, which the settings' check names.
                Err(_) => Value::Float(n as f64),
            }
        }
        Type::Float => Value::Float(v.extract().map_err(|_| wrong("a number"))?),
        Type::Bool => Value::Bool(v.extract().map_err(|_| wrong("True or False"))?),
        Type::Kind => {
            let text: String = v.extract().map_err(|_| wrong("\"Model\" or \"Rrt\""))?;
            p.parse(&text).map_err(pyo3::exceptions::PyValueError::new_err)?
        }
    })
}

/// The declared planner parameters, one dict each: `name`, `section` (`common`,
/// `termination`, `rrt`, `model`), `type` (`int`, `float`, `bool`, `kind`), `default`,
/// `derived` (what a derived default comes from, or `None`), `range` (the range as the
/// error message says it, empty for switches) and `doc`. Every one is a keyword argument of
/// `plan()`, a flag of the `plan` command and an override of a sweep.
#[pyfunction]
fn planner_params<'py>(py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
    use mtran::mtran_rrt::{
        Value,
        settings::table::{Default as D, Type},
    };
    mtran::mtran_rrt::PARAMS
        .iter()
        .map(|p| {
            let d = PyDict::new(py);
            d.set_item("name", p.name)?;
            d.set_item("section", p.section.name())?;
            let ty = match p.ty {
                Type::Int => "int",
                Type::Float => "float",
                Type::Bool => "bool",
                Type::Kind => "kind",
            };
            d.set_item("type", ty)?;
            let (value, derived) = match p.default {
                D::Fixed(v) => (v, None),
                D::Derived(v, from) => (v, Some(from)),
            };
            match value {
                Value::Int(n) => d.set_item("default", n)?,
                Value::Float(x) => d.set_item("default", x)?,
                Value::Bool(b) => d.set_item("default", b)?,
                Value::Kind(k) => d.set_item("default", format!("{k:?}"))?,
            }
            d.set_item("derived", derived)?;
            d.set_item("range", p.range_text())?;
            d.set_item("doc", p.doc)?;
            Ok(d)
        })
        .collect()
}

/// Builds the motion model of `scenario`'s robot, input set, physics and planner `dt` (every
/// input from every context, by physics rollouts on `threads` workers, 0: one per core) and
/// writes it to `out`, or by default to `models/<key>.mtm`, where `plan` looks for it.
/// Returns a dict: `key`, `path`, `situations` (the start and the stances), `inputs`, `rollouts`, `seconds`. Releases the
/// GIL; Ctrl-C stops it with `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (scenario, out = None, threads = 0))]
fn build_model<'py>(
    py: Python<'py>,
    scenario: &PyScenario,
    out: Option<PathBuf>,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let system = System::new(scenario.inner.clone()).map_err(scenario_error)?;
    let key = system.model_key();
    let path = out.unwrap_or_else(|| PathBuf::from("models").join(mtran::model::MotionModel::file_name(key)));
    let cancel = Arc::new(AtomicBool::new(false));
    let c = cancel.clone();
    let p = path.clone();
    let model = interruptible(py, &cancel, move || -> Result<mtran::model::MotionModel, mtran::ScenarioError> {
        let m = mtran::model::build_model(
            system.sim.robot(),
            &system.inputs,
            *system.sim.config(),
            system.scenario.planner.dt,
            threads,
            &|_| {},
            &|| c.load(Ordering::Relaxed),
        )?;
        m.write(&p)?;
        Ok(m)
    })?
    .map_err(scenario_error)?;
    let d = PyDict::new(py);
    d.set_item("key", key.to_string())?;
    d.set_item("path", path)?;
    d.set_item("situations", model.situations.iter().map(|c| c.name.clone()).collect::<Vec<_>>())?;
    d.set_item("inputs", model.inputs)?;
    d.set_item("rollouts", model.build_rollouts)?;
    d.set_item("seconds", model.build_seconds)?;
    Ok(d)
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScenario>()?;
    m.add_class::<PyTree>()?;
    m.add_class::<PyReplay>()?;
    m.add_class::<PyPlanResult>()?;
    m.add_function(wrap_pyfunction!(plan, m)?)?;
    m.add_function(wrap_pyfunction!(crate::reshape::plan_changing_shape, m)?)?;
    m.add_function(wrap_pyfunction!(build_model, m)?)?;
    m.add_function(wrap_pyfunction!(planner_params, m)?)?;
    Ok(())
}
