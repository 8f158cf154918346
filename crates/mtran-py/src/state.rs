//! `State` and `Rollout`, and the names of bonds and connectors (`"P1.A.End"`) the simulator's
//! methods take and give.

use crate::core::{PyParams, PyRobot};
use crate::errors::SimError;
use mtran_core::robot::{Bond, BondChange, Connector, ConnectorError};
use mtran_sim::{Invalid, Rollout, SimState};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};

/// The exact state of a simulation: joint coordinates and velocities, the root body's pose,
/// oscillator phases, the parameters in force and the simulated time. Picklable; restoring
/// it and rolling out gives bit-identical results.
#[pyclass(name = "State", module = "mtran", frozen)]
#[derive(Clone)]
pub struct PyState {
    pub(crate) inner: SimState,
}

#[pymethods]
impl PyState {
    /// Rebuilds a state from the JSON of [`PyState::to_json`].
    #[new]
    fn new(json: &str) -> PyResult<Self> {
        serde_json::from_str(json)
            .map(|inner| Self { inner })
            .map_err(|e| SimError::new_err(format!("not a state: {e}")))
    }

    /// The state as JSON (exact: floats round-trip).
    fn to_json(&self) -> String {
        serde_json::to_string(&self.inner).expect("a state serialises")
    }

    /// Simulated time, s.
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time
    }

    /// The parameters in force.
    #[getter]
    fn params(&self) -> PyParams {
        PyParams { inner: self.inner.params }
    }

    /// Oscillator phases, radians.
    #[getter]
    fn phases(&self) -> Vec<f64> {
        self.inner.phases.clone()
    }

    /// The bonds of the structure the state is in when they changed during a simulation
    /// (`Simulator.rebond`, a rollout's `docks`), as `("module.block.face", ...)` pairs; `None`
    /// for the simulator's own robot.
    #[getter]
    fn bonds(&self) -> Option<Vec<(String, String)>> {
        self.inner.topology.as_ref().map(|d| d.bonds.iter().map(bond_pair).collect())
    }

    /// The name of the structure the state is in when its bonds changed during a simulation:
    /// the robot's own name, or that of a library structure a change formed (`becomes`);
    /// `None` for the simulator's own robot.
    #[getter]
    fn structure(&self) -> Option<String> {
        self.inner.topology.as_ref().map(|d| d.name.clone())
    }

    /// The root body's pose: translation (m) and unit quaternion `(x, y, z, w)`; the root is
    /// the first of `Robot.body_names` (the free body of the exported MJCF).
    #[getter]
    fn root_pose(&self) -> Vec<f32> {
        self.inner.root_pose.to_vec()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> (Bound<'py, PyType>, (String,)) {
        (slf.get_type(), (slf.get().to_json(),))
    }

    fn __eq__(&self, other: &Bound<'_, PyAny>) -> bool {
        other.cast::<PyState>().is_ok_and(|o| o.get().inner == self.inner)
    }

    fn __repr__(&self) -> String {
        format!("State(time={:.3})", self.inner.time)
    }
}

/// A bond as a pair of connector names, `module.block.face`.
pub(crate) fn bond_pair(b: &Bond) -> (String, String) {
    (b.0.to_string(), b.1.to_string())
}

/// A connector from its name, `module.block.face` (`"P1.A.End"`; faces `End`, `SidePlus`,
/// `SideMinus`).
pub(crate) fn connector_of(name: &str) -> PyResult<Connector> {
    name.parse().map_err(|e: ConnectorError| SimError::new_err(e.to_string()))
}

/// Bonds from `(connector, connector)` name pairs.
pub(crate) fn bonds_of(pairs: &[(String, String)]) -> PyResult<Vec<Bond>> {
    pairs.iter().map(|(a, b)| Ok(Bond(connector_of(a)?, connector_of(b)?))).collect()
}

/// A change of bonds from a dict with `make` and `release`, each a list of connector pairs,
/// and optionally `becomes`, the `Robot` (a library structure) the change forms.
pub(crate) fn change_of(d: &Bound<'_, PyAny>) -> PyResult<BondChange> {
    let d = d
        .cast::<PyDict>()
        .map_err(|_| pyo3::exceptions::PyTypeError::new_err("a change of bonds is a dict with `make` and `release`"))?;
    for k in d.keys() {
        let k: String = k.extract()?;
        if k != "make" && k != "release" && k != "becomes" {
            return Err(SimError::new_err(format!("a change of bonds has `make`, `release` and `becomes`, not `{k}`")));
        }
    }
    let becomes = match d.get_item("becomes")? {
        Some(v) if !v.is_none() => Some(v.extract::<PyRef<'_, PyRobot>>()?.inner.description().clone()),
        _ => None,
    };
    let list = |k: &str| -> PyResult<Vec<Bond>> {
        match d.get_item(k)? {
            Some(v) => bonds_of(&v.extract::<Vec<(String, String)>>()?),
            None => Ok(Vec::new()),
        }
    };
    Ok(BondChange { make: list("make")?, release: list("release")?, becomes })
}

/// A reconfiguration motion as the dict `Simulator.plan_motion` returns (`n` actuators).
pub(crate) fn motion_dict(py: Python<'_>, m: mtran::reconfig::Motion, n: usize) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("module", &m.module)?;
    d.set_item("carried", &m.carried)?;
    d.set_item("make", m.change.make.iter().map(bond_pair).collect::<Vec<_>>())?;
    d.set_item("release", m.change.release.iter().map(bond_pair).collect::<Vec<_>>())?;
    d.set_item("waypoints", m.waypoints.clone())?;
    d.set_item("expanded", m.expanded)?;
    d.set_item("planner", m.planner)?;
    d.set_item("rollout", Py::new(py, PyRollout::from_rollout(m.rollout, n))?)?;
    Ok(d)
}

pub(crate) fn invalid_name(i: Option<Invalid>) -> Option<&'static str> {
    i.map(|v| v.name())
}

/// Sampled motion: times, Module 1's poses and joint angles, over one or more rollouts.
pub(crate) struct Samples {
    t: Vec<f64>,
    pose: Vec<f64>,
    joints: Vec<f64>,
    n_joints: usize,
}

impl Samples {
    pub(crate) fn new(n_joints: usize) -> Self {
        Self { t: Vec::new(), pose: Vec::new(), joints: Vec::new(), n_joints }
    }
    pub(crate) fn push(&mut self, r: &Rollout, skip_first: bool) {
        for ((t, p), j) in r.times.iter().zip(&r.poses).zip(&r.joints).skip(usize::from(skip_first)) {
            self.t.push(*t);
            self.pose.extend([p.x, p.y, p.theta_deg]);
            self.joints.extend_from_slice(j);
        }
    }
    pub(crate) fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.t.clone().into_pyarray(py)
    }
    pub(crate) fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_vec((self.t.len(), 3), self.pose.clone()).expect("3 per sample").into_pyarray(py)
    }
    pub(crate) fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        Array2::from_shape_vec((self.t.len(), self.n_joints), self.joints.clone())
            .expect("joints per sample")
            .into_pyarray(py)
    }
}

/// The result of `Simulator.rollout`: the end state, the samples at the simulator's sample
/// rate and what, if anything, made the motion invalid.
#[pyclass(name = "Rollout", module = "mtran", frozen)]
pub struct PyRollout {
    end: SimState,
    samples: Samples,
    invalid: Option<Invalid>,
    max_height: f64,
    gait_height: f64,
    bond_changes: Vec<mtran_sim::BondEvent>,
}

#[pymethods]
impl PyRollout {
    /// The state where the rollout ended (early, if it became invalid).
    #[getter]
    fn end(&self) -> PyState {
        PyState { inner: self.end.clone() }
    }

    /// Sample times, s, shape (N,).
    #[getter]
    fn t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.samples.t(py)
    }

    /// Module 1's pose at each sample: X, Y in u and Theta in degrees, shape (N, 3).
    #[getter]
    fn pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.samples.pose(py)
    }

    /// Joint angles at each sample, degrees, shape (N, actuators).
    #[getter]
    fn joints<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.samples.joints(py)
    }

    /// Whether nothing made the motion invalid.
    #[getter]
    fn valid(&self) -> bool {
        self.invalid.is_none()
    }

    /// `None`, or why the motion is invalid: `"collision"`, `"out_of_bounds"`, `"tipped"`,
    /// `"blow_up"`.
    #[getter]
    fn invalid(&self) -> Option<&'static str> {
        invalid_name(self.invalid)
    }

    /// For a collision, the index of the obstacle touched (in the simulator's obstacles, as
    /// the scenario lists them); else `None`.
    #[getter]
    fn obstacle(&self) -> Option<usize> {
        self.invalid.and_then(|i| i.obstacle())
    }

    /// Highest point of the robot during the rollout, u.
    #[getter]
    fn max_height(&self) -> f64 {
        self.max_height
    }

    /// Highest point of the robot during the rollout once it is no higher than it comes in
    /// the rollout's second half, u: a start posture higher than anything the motion itself
    /// reaches later left out (what a motion model's sample records as the step's height).
    #[getter]
    fn gait_height(&self) -> f64 {
        self.gait_height
    }

    /// The changes of bonds made during the rollout (its `docks`), in order: dicts with
    /// `time` (s), `distance` (u, the largest between two faces it bonded), `make` and
    /// `release` (connector pairs) and `becomes` (the name of the structure it formed, or
    /// `None`).
    #[getter]
    fn bond_changes<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.bond_changes
            .iter()
            .map(|e| {
                let d = PyDict::new(py);
                d.set_item("time", e.time)?;
                d.set_item("distance", e.distance)?;
                d.set_item("make", e.change.make.iter().map(bond_pair).collect::<Vec<_>>())?;
                d.set_item("release", e.change.release.iter().map(bond_pair).collect::<Vec<_>>())?;
                d.set_item("becomes", e.change.becomes.as_ref().map(|b| b.name.clone()))?;
                Ok(d)
            })
            .collect()
    }

    /// Module 1's final pose `(X, Y, Theta)`.
    #[getter]
    fn final_pose(&self) -> (f64, f64, f64) {
        let n = self.samples.t.len();
        let p = &self.samples.pose[3 * (n - 1)..3 * n];
        (p[0], p[1], p[2])
    }

    fn __repr__(&self) -> String {
        format!("Rollout(samples={}, invalid={:?})", self.samples.t.len(), self.invalid())
    }
}

impl PyRollout {
    pub(crate) fn from_rollout(r: Rollout, n_joints: usize) -> Self {
        let mut samples = Samples::new(n_joints);
        samples.push(&r, false);
        Self {
            end: r.end,
            samples,
            invalid: r.invalid,
            max_height: r.max_height,
            gait_height: r.gait_height,
            bond_changes: r.bond_changes,
        }
    }
}
