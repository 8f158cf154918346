//! `Robot`, `Params` and `InputSet`.

use crate::errors::{ParamError, input_set_error, param_error, robot_error};
use mtran_core::prelude::*;
use pyo3::exceptions::{PyIndexError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use std::path::PathBuf;
use std::sync::Arc;

/// A robot: modules, bonds, actuators and the oscillator network.
#[pyclass(name = "Robot", module = "mtran", frozen)]
#[derive(Clone)]
pub struct PyRobot {
    pub(crate) inner: Arc<Robot>,
}

#[pymethods]
impl PyRobot {
    /// The nine-module coherent configuration of the paper.
    #[staticmethod]
    fn nine_module() -> Self {
        Self { inner: Arc::new(Robot::nine_module()) }
    }

    /// A built-in robot by name (`Robot.builtin_names()`): `"nine_module"`,
    /// `"caterpillar9"`, `"caterpillar5"`, `"caterpillar3"`, `"mini_walker"`, `"folded5"`, `"folded3"`.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        Robot::builtin(name).map(|r| Self { inner: Arc::new(r) }).ok_or_else(|| {
            let all: Vec<&str> = Robot::builtin_names().collect();
            PyValueError::new_err(format!("unknown robot `{name}` (built in: {})", all.join(", ")))
        })
    }

    /// The names of the built-in robots.
    #[staticmethod]
    fn builtin_names() -> Vec<&'static str> {
        Robot::builtin_names().collect()
    }

    /// The robot's coherent parameters, as text: `"alpha1..6, beta1..6, phi1..5, omega"`.
    #[getter]
    fn space(&self) -> String {
        self.inner.space().to_string()
    }

    /// The offset groups that make the robot's stance, e.g. `["beta1", "beta2"]`.
    #[getter]
    fn stance_groups(&self) -> Vec<String> {
        self.inner.space().stance_groups().map(|g| g.to_string()).collect()
    }

    /// The input that holds the robot still in its assembled pose.
    fn hold_params(&self) -> PyParams {
        PyParams { inner: self.inner.hold_params() }
    }

    /// Reads a robot description (RON).
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        Ok(Self { inner: Arc::new(Robot::load(&path).map_err(robot_error)?) })
    }

    /// Parses a robot description from RON text; `file` labels errors.
    #[staticmethod]
    #[pyo3(signature = (text, file = "<string>"))]
    fn from_ron(text: &str, file: &str) -> PyResult<Self> {
        Ok(Self {
            inner: Arc::new(
                Robot::new(RobotDescription::from_ron(text, file).map_err(robot_error)?).map_err(robot_error)?,
            ),
        })
    }

    /// The description as RON text.
    fn to_ron(&self) -> String {
        self.inner.description().to_ron()
    }

    /// The robot's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }

    /// Number of modules.
    #[getter]
    fn module_count(&self) -> usize {
        self.inner.module_count()
    }

    /// Number of actuators (oscillators).
    #[getter]
    fn actuator_count(&self) -> usize {
        self.inner.actuator_count()
    }

    /// Actuator names, in the order of the joint columns of trajectories.
    #[getter]
    fn actuator_names(&self) -> Vec<String> {
        self.inner.actuator_names().into_iter().map(String::from).collect()
    }

    /// The rigid bodies' names (bonded blocks joined by `+`, links as `<module>.link`), in
    /// the order of `Simulator.body_poses` and of the body nodes of `replay.glb`.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.inner.bodies().iter().map(|b| b.name.clone()).collect()
    }

    /// The robot as a MuJoCo model (MJCF XML text): its bodies with the masses and inertias
    /// mtran's physics uses, the blocks' hulls, hinges with their ranges, actuators that
    /// follow mtran's motor law, the ground and `obstacles` (`Obstacle`s or dicts), with the
    /// physics settings `config` (a dict as `Simulator` takes; default mtran's). Loads as it
    /// is with `mujoco.MjModel.from_xml_string`.
    #[pyo3(signature = (obstacles = Vec::new(), config = None))]
    fn to_mjcf(&self, obstacles: Vec<Bound<'_, PyAny>>, config: Option<Bound<'_, PyDict>>) -> PyResult<String> {
        crate::sim::mjcf_of((*self.inner).clone(), &obstacles, config)
    }

    fn __repr__(&self) -> String {
        format!(
            "Robot(name={:?}, modules={}, actuators={})",
            self.inner.name(),
            self.inner.module_count(),
            self.inner.actuator_count()
        )
    }
}

/// One input of the planner: amplitudes, offsets, phase differences (degrees) and the
/// angular velocity (degrees per second) of the coherent oscillator network.
#[pyclass(name = "Params", module = "mtran", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyParams {
    pub(crate) inner: CoherentParams,
}

fn array<const N: usize>(name: &str, v: Vec<f64>) -> PyResult<[f64; N]> {
    let n = v.len();
    v.try_into().map_err(|_| ParamError::new_err(format!("{name} needs {N} values, got {n}")))
}

#[pymethods]
impl PyParams {
    /// `alpha` (amplitudes), `beta` (offsets), `phi` (phase differences), degrees; `omega`
    /// in degrees per second: the nine-module robot's (6, 6 and 5 of them), or `robot`'s.
    #[new]
    #[pyo3(signature = (alpha, beta, phi, omega, robot = None))]
    fn new(
        alpha: Vec<f64>,
        beta: Vec<f64>,
        phi: Vec<f64>,
        omega: f64,
        robot: Option<PyRef<'_, PyRobot>>,
    ) -> PyResult<Self> {
        let p = match robot {
            Some(r) => r.inner.space().params(&alpha, &beta, &phi, omega).map_err(param_error)?,
            None => CoherentParams::new(array("alpha", alpha)?, array("beta", beta)?, array("phi", phi)?, omega)
                .map_err(param_error)?,
        };
        Ok(Self { inner: p })
    }

    /// One of the paper's parameter sets: `"fig5"`, `"fig6"`, `"fig7"` or `"fig8"`.
    #[staticmethod]
    fn preset(name: &str) -> PyResult<Self> {
        CoherentParams::preset(name).map(|inner| Self { inner }).ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown preset `{name}` (expected one of {})",
                mtran_core::params::PRESETS.join(", ")
            ))
        })
    }

    /// The same gait with every phase difference negated (the opposite direction).
    fn reversed(&self) -> Self {
        Self { inner: self.inner.reversed() }
    }

    /// A copy with one parameter changed by name (`"alpha1"`, `"phi4"`, `"omega"`, ...).
    fn with_value(&self, name: &str, value: f64) -> PyResult<Self> {
        let n: ParamName = name.parse().map_err(|e: mtran_core::params::UnknownParam| PyValueError::new_err(e.0))?;
        Ok(Self { inner: self.inner.with(n, value).map_err(param_error)? })
    }

    /// Amplitudes alpha1..6, degrees.
    #[getter]
    fn alpha(&self) -> Vec<f64> {
        self.inner.alpha().to_vec()
    }

    /// Offsets beta1..6, degrees.
    #[getter]
    fn beta(&self) -> Vec<f64> {
        self.inner.beta().to_vec()
    }

    /// Phase differences phi1..5, degrees.
    #[getter]
    fn phi(&self) -> Vec<f64> {
        self.inner.phi().to_vec()
    }

    /// Angular velocity, degrees per second.
    #[getter]
    fn omega(&self) -> f64 {
        self.inner.omega()
    }

    /// `{"alpha": [...], "beta": [...], "phi": [...], "omega": ...}`.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        d.set_item("alpha", self.alpha())?;
        d.set_item("beta", self.beta())?;
        d.set_item("phi", self.phi())?;
        d.set_item("omega", self.omega())?;
        Ok(d)
    }

    #[allow(clippy::type_complexity)]
    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyType>, (Vec<f64>, Vec<f64>, Vec<f64>, f64)) {
        let p = slf.get();
        (slf.get_type(), (p.alpha(), p.beta(), p.phi(), p.omega()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Params(alpha={:?}, beta={:?}, phi={:?}, omega={:?})",
            self.alpha(),
            self.beta(),
            self.phi(),
            self.omega()
        )
    }
}

/// A finite set of inputs, a product of named axes (Table I by default).
#[pyclass(name = "InputSet", module = "mtran", frozen)]
#[derive(Clone)]
pub struct PyInputSet {
    pub(crate) inner: Arc<InputSet>,
}

#[pymethods]
impl PyInputSet {
    /// The paper's Table I: 2160 inputs.
    #[staticmethod]
    fn table1() -> Self {
        Self { inner: Arc::new(InputSet::table1()) }
    }

    /// The evolved input set of the nine-module robot (`scenarios/inputs/evolved.ron`): one
    /// input per Table I stance and behaviour, found by `python -m mtran.evolve`.
    #[staticmethod]
    fn evolved() -> Self {
        Self { inner: Arc::new(InputSet::evolved()) }
    }

    /// Table I followed by the evolved set (input `2160 + j` is the evolved set's input `j`):
    /// the shipped scenarios' set.
    #[staticmethod]
    fn table1_evolved() -> Self {
        Self { inner: Arc::new(InputSet::table1_evolved()) }
    }

    /// A built-in input set by name: `"table1"`, `"evolved"`, `"table1_evolved"` (the
    /// nine-module robot's) or another built-in robot's learned set, `"NAME_learned"`.
    #[staticmethod]
    fn builtin(name: &str) -> PyResult<Self> {
        InputSet::builtin(name).map(|s| Self { inner: Arc::new(s) }).ok_or_else(|| {
            PyValueError::new_err(format!(
                "unknown input set `{name}` (built in: {})",
                mtran_core::input_set::BUILTIN_INPUT_SETS.join(", ")
            ))
        })
    }

    /// Reads an input set description (RON); with `robot`, checked to set exactly its
    /// parameters (an error naming the missing and extra ones, and where).
    #[staticmethod]
    #[pyo3(signature = (path, robot = None))]
    fn load(path: PathBuf, robot: Option<PyRef<'_, PyRobot>>) -> PyResult<Self> {
        let set = match robot {
            Some(r) => InputSet::load_for(&path, &r.inner.space(), r.inner.name()),
            None => InputSet::load(&path),
        };
        Ok(Self { inner: Arc::new(set.map_err(input_set_error)?) })
    }

    fn __len__(&self) -> usize {
        self.inner.len()
    }

    fn __getitem__(&self, index: isize) -> PyResult<PyParams> {
        let n = self.inner.len() as isize;
        let i = if index < 0 { index + n } else { index };
        if i < 0 || i >= n {
            return Err(PyIndexError::new_err(format!("input index {index} out of range for {n} inputs")));
        }
        Ok(PyParams { inner: self.inner.get(i as usize).expect("index checked") })
    }

    /// `k` distinct indices drawn without replacement; the same seed gives the same draw.
    fn sample(&self, k: usize, seed: u64) -> Vec<usize> {
        self.inner.sample(k, seed)
    }

    fn __repr__(&self) -> String {
        format!("InputSet(len={})", self.inner.len())
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyRobot>()?;
    m.add_class::<PyParams>()?;
    m.add_class::<PyInputSet>()?;
    Ok(())
}
