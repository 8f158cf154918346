//! `Obstacle`, `State`, `Rollout`, `Trajectory` and `Simulator`.

use crate::core::{PyParams, PyRobot};
use crate::errors::{SimError, sim_error};
use crate::interruptible;
use mtran_core::prelude::*;
use mtran_core::robot::{Block, Bond, BondChange, Connector, Face};
use mtran_sim::{Bounds, Invalid, Obstacle, Pose2, Rollout, RolloutOptions, SimConfig, SimState, Simulator};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyType};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A static box: centre and full size in u (`z` of the centre is its height above the
/// ground), turned by `yaw_deg` about the vertical.
#[pyclass(name = "Obstacle", module = "mtran", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyObstacle {
    pub(crate) inner: Obstacle,
}

#[pymethods]
impl PyObstacle {
    /// A box at `center` of extents `size` (u), turned by `yaw_deg`.
    #[new]
    #[pyo3(signature = (center, size, yaw_deg = 0.0))]
    fn new(center: [f64; 3], size: [f64; 3], yaw_deg: f64) -> Self {
        Self { inner: Obstacle { center, size, yaw_deg } }
    }

    /// Centre, u.
    #[getter]
    fn center(&self) -> [f64; 3] {
        self.inner.center
    }

    /// Full extents, u.
    #[getter]
    fn size(&self) -> [f64; 3] {
        self.inner.size
    }

    /// Turn about the vertical, degrees.
    #[getter]
    fn yaw_deg(&self) -> f64 {
        self.inner.yaw_deg
    }

    fn __repr__(&self) -> String {
        let o = &self.inner;
        format!("Obstacle(center={:?}, size={:?}, yaw_deg={:?})", o.center, o.size, o.yaw_deg)
    }
}

/// An obstacle given as an `Obstacle` or as a dict with `center`, `size` and optionally
/// `yaw_deg`.
fn obstacle_of(v: &Bound<'_, PyAny>) -> PyResult<Obstacle> {
    if let Ok(o) = v.cast::<PyObstacle>() {
        return Ok(o.get().inner);
    }
    if let Ok(d) = v.cast::<PyDict>() {
        let get = |k: &str| -> PyResult<Bound<'_, PyAny>> {
            d.get_item(k)?.ok_or_else(|| SimError::new_err(format!("obstacle dict needs `{k}`")))
        };
        let yaw = match d.get_item("yaw_deg")? {
            Some(y) => y.extract()?,
            None => 0.0,
        };
        return Ok(Obstacle { center: get("center")?.extract()?, size: get("size")?.extract()?, yaw_deg: yaw });
    }
    Err(pyo3::exceptions::PyTypeError::new_err("an obstacle is an mtran.Obstacle or a dict with center and size"))
}

/// Physics settings from an optional dict (the Rust `SimConfig`'s fields; the rest default).
pub(crate) fn config_of(config: Option<Bound<'_, PyDict>>) -> PyResult<SimConfig> {
    match config {
        None => Ok(SimConfig::default()),
        Some(d) => {
            let json: String = d.py().import("json")?.call_method1("dumps", (d,))?.extract()?;
            serde_json::from_str(&json).map_err(|e| SimError::new_err(format!("config: {e}")))
        }
    }
}

/// The MJCF document of `robot` among `obstacles` with the physics settings `config`.
pub(crate) fn mjcf_of(
    robot: Robot,
    obstacles: &[Bound<'_, PyAny>],
    config: Option<Bound<'_, PyDict>>,
) -> PyResult<String> {
    let obstacles = obstacles.iter().map(obstacle_of).collect::<PyResult<Vec<_>>>()?;
    let sim = Simulator::new(robot, config_of(config)?, obstacles, None).map_err(sim_error)?;
    Ok(mtran::mjcf::to_mjcf(&sim))
}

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
fn bond_pair(b: &Bond) -> (String, String) {
    (b.0.to_string(), b.1.to_string())
}

/// A connector from its name, `module.block.face` (`"P1.A.End"`; faces `End`, `SidePlus`,
/// `SideMinus`).
fn connector_of(name: &str) -> PyResult<Connector> {
    let bad = |why: &str| {
        SimError::new_err(format!("connector `{name}`: {why} (a connector is `module.block.face`, e.g. `P1.A.End`)"))
    };
    let mut parts = name.rsplitn(3, '.');
    let (face, block, module) = (parts.next(), parts.next(), parts.next());
    let (Some(face), Some(block), Some(module)) = (face, block, module) else { return Err(bad("not three parts")) };
    let block = match block {
        "A" => Block::A,
        "B" => Block::B,
        _ => return Err(bad("the block is A or B")),
    };
    let face = match face {
        "End" => Face::End,
        "SidePlus" => Face::SidePlus,
        "SideMinus" => Face::SideMinus,
        _ => return Err(bad("the face is End, SidePlus or SideMinus")),
    };
    Ok(Connector { module: module.to_string(), block, face })
}

/// Bonds from `(connector, connector)` name pairs.
fn bonds_of(pairs: &[(String, String)]) -> PyResult<Vec<Bond>> {
    pairs.iter().map(|(a, b)| Ok(Bond(connector_of(a)?, connector_of(b)?))).collect()
}

/// A change of bonds from a dict with `make` and `release`, each a list of connector pairs.
fn change_of(d: &Bound<'_, PyAny>) -> PyResult<BondChange> {
    let d = d
        .cast::<PyDict>()
        .map_err(|_| pyo3::exceptions::PyTypeError::new_err("a change of bonds is a dict with `make` and `release`"))?;
    for k in d.keys() {
        let k: String = k.extract()?;
        if k != "make" && k != "release" {
            return Err(SimError::new_err(format!("a change of bonds has `make` and `release`, not `{k}`")));
        }
    }
    let list = |k: &str| -> PyResult<Vec<Bond>> {
        match d.get_item(k)? {
            Some(v) => bonds_of(&v.extract::<Vec<(String, String)>>()?),
            None => Ok(Vec::new()),
        }
    };
    Ok(BondChange { make: list("make")?, release: list("release")? })
}

/// A reconfiguration motion as the dict `Simulator.plan_motion` returns (`n` actuators).
fn motion_dict(py: Python<'_>, m: mtran::reconfig::Motion, n: usize) -> PyResult<Bound<'_, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("module", &m.module)?;
    d.set_item("make", m.change.make.iter().map(bond_pair).collect::<Vec<_>>())?;
    d.set_item("release", m.change.release.iter().map(bond_pair).collect::<Vec<_>>())?;
    d.set_item("waypoints", m.waypoints.clone())?;
    d.set_item("expanded", m.expanded)?;
    d.set_item("planner", m.planner)?;
    d.set_item("rollout", Py::new(py, PyRollout::from_rollout(m.rollout, n))?)?;
    Ok(d)
}

fn invalid_name(i: Option<Invalid>) -> Option<&'static str> {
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

    /// The changes of bonds made during the rollout (its `docks`), in order: dicts with
    /// `time` (s), `distance` (u, the largest between two faces it bonded), `make` and
    /// `release` (connector pairs).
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
    fn from_rollout(r: Rollout, n_joints: usize) -> Self {
        let mut samples = Samples::new(n_joints);
        samples.push(&r, false);
        Self { end: r.end, samples, invalid: r.invalid, max_height: r.max_height, bond_changes: r.bond_changes }
    }
}

/// A simulator of one robot among fixed obstacles, optionally inside bounds.
#[pyclass(name = "Simulator", module = "mtran", frozen)]
pub struct PySimulator {
    pub(crate) inner: Arc<Simulator>,
}

#[pymethods]
impl PySimulator {
    /// `robot` (default the nine-module robot); `obstacles`: `Obstacle`s or dicts; `bounds`:
    /// `((xmin, ymin), (xmax, ymax))` in u; `config`: physics settings as a dict
    /// (`dt`, `solver_iterations`, `friction`, `motor`, ..., see the Rust `SimConfig`).
    #[new]
    #[pyo3(signature = (robot = None, obstacles = Vec::new(), bounds = None, config = None))]
    fn new(
        robot: Option<PyRef<'_, PyRobot>>,
        obstacles: Vec<Bound<'_, PyAny>>,
        bounds: Option<([f64; 2], [f64; 2])>,
        config: Option<Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let robot = robot.map_or_else(Robot::nine_module, |r| (*r.inner).clone());
        let obstacles = obstacles.iter().map(obstacle_of).collect::<PyResult<Vec<_>>>()?;
        let config = config_of(config)?;
        let bounds = bounds.map(|(min, max)| Bounds { min, max });
        let sim = Simulator::new(robot, config, obstacles, bounds).map_err(sim_error)?;
        Ok(Self { inner: Arc::new(sim) })
    }

    /// The robot.
    #[getter]
    fn robot(&self) -> PyRobot {
        PyRobot { inner: Arc::new(self.inner.robot().clone()) }
    }

    /// The robot in its assembled pose just above the ground at `(x, y)` facing `theta_deg`,
    /// not settled.
    #[pyo3(signature = (x = 0.0, y = 0.0, theta_deg = 0.0))]
    fn initial_state(&self, x: f64, y: f64, theta_deg: f64) -> PyResult<PyState> {
        let s = self.inner.initial_state(Pose2 { x, y, theta_deg }).map_err(sim_error)?;
        Ok(PyState { inner: s })
    }

    /// The robot placed at `(x, y, theta_deg)` and left to come to rest for `seconds`.
    #[pyo3(signature = (x = 0.0, y = 0.0, theta_deg = 0.0, seconds = 1.0))]
    fn settle(&self, py: Python<'_>, x: f64, y: f64, theta_deg: f64, seconds: f64) -> PyResult<PyState> {
        let sim = self.inner.clone();
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let r = interruptible(py, &cancel, move || {
            sim.settle(Pose2 { x, y, theta_deg }, seconds, Some(&|| c.load(Ordering::Relaxed)))
        })?;
        Ok(PyState { inner: r.map_err(sim_error)? })
    }

    /// Module 1's pose `(X, Y, Theta)` in a state.
    fn pose(&self, state: &PyState) -> PyResult<(f64, f64, f64)> {
        let p = self.inner.pose(&state.inner).map_err(sim_error)?;
        Ok((p.x, p.y, p.theta_deg))
    }

    /// Every rigid body's pose in `state` as an `(n_bodies, 7)` float32 array: translation
    /// (m, the physics' Z-up frame) and unit quaternion `(x, y, z, w)`, in the order of
    /// `Robot.body_names` (the nodes of `replay.glb`, which are in glTF's Y-up frame).
    fn body_poses<'py>(&self, py: Python<'py>, state: &PyState) -> PyResult<Bound<'py, PyArray2<f32>>> {
        let poses = self.inner.body_poses_of(&state.inner).map_err(sim_error)?;
        let flat: Vec<f32> = poses.iter().flatten().copied().collect();
        let a = Array2::from_shape_vec((poses.len(), 7), flat).expect("n x 7");
        Ok(a.into_pyarray(py))
    }

    /// Module 1's pose `(X, Y, Theta)` from every body's pose, an `(n_bodies, 7)` array as
    /// `body_poses` gives (m, quaternion `(x, y, z, w)`): the rule of a rollout's samples, for
    /// poses computed elsewhere (MuJoCo running `to_mjcf`'s model, say).
    fn pose_from_bodies(&self, poses: Vec<[f32; 7]>) -> PyResult<(f64, f64, f64)> {
        let p = self.inner.pose_from_bodies(&poses).map_err(sim_error)?;
        Ok((p.x, p.y, p.theta_deg))
    }

    /// Every joint's coordinate in `state`, rad, in actuator order (the order of
    /// `Robot.actuator_names`, of `Oscillators.joint_targets` and of the exported MJCF's
    /// actuators; 0 in the assembled pose, as the MJCF hinges' `qpos`).
    fn joint_coords(&self, state: &PyState) -> PyResult<Vec<f64>> {
        let derived = match &state.inner.topology {
            Some(d) => Some(Robot::new((**d).clone()).map_err(|e| SimError::new_err(e.to_string()))?),
            None => None,
        };
        let robot = derived.as_ref().unwrap_or(self.inner.robot());
        let coords = &state.inner.joint_coords;
        if coords.len() != robot.joints().len() {
            return Err(sim_error(mtran_sim::SimError::StateMismatch {
                expected: robot.joints().len(),
                got: coords.len(),
            }));
        }
        let mut out = vec![0.0; robot.actuator_count()];
        for (j, info) in robot.joints().iter().enumerate() {
            out[info.actuator] = coords[j] as f64;
        }
        Ok(out)
    }

    /// This simulator's robot, obstacles and physics settings as a MuJoCo model (MJCF XML
    /// text); see `Robot.to_mjcf`.
    fn to_mjcf(&self) -> String {
        mtran::mjcf::to_mjcf(&self.inner)
    }

    /// How well two faces meet in `state`: a dict with `distance` (between the face centres,
    /// u), `normal_deg` (0: face to face) and `twist_deg` (about the normal, from the nearest
    /// quarter turn). Connectors are named `module.block.face` (`"P1.A.End"`).
    fn alignment<'py>(&self, py: Python<'py>, state: &PyState, a: &str, b: &str) -> PyResult<Bound<'py, PyDict>> {
        let bond = Bond(connector_of(a)?, connector_of(b)?);
        let al = self.inner.alignment(&state.inner, &bond).map_err(sim_error)?;
        let d = PyDict::new(py);
        d.set_item("distance", al.distance)?;
        d.set_item("normal_deg", al.normal_deg)?;
        d.set_item("twist_deg", al.twist_deg)?;
        Ok(d)
    }

    /// `state` after making the bonds `make` and releasing the bonds `release` at once (lists
    /// of connector pairs, `("P4.B.End", "P1.A.End")`): the same instant, every block where it
    /// is, in the structure the change makes (`State.bonds`). Raises `SimError` saying why when
    /// the change cannot be made there (faces not aligned within the connector tolerance, a bond
    /// the robot does not have, a loop left or the robot split).
    #[pyo3(signature = (state, make = Vec::new(), release = Vec::new()))]
    fn rebond(
        &self,
        state: &PyState,
        make: Vec<(String, String)>,
        release: Vec<(String, String)>,
    ) -> PyResult<PyState> {
        let change = BondChange { make: bonds_of(&make)?, release: bonds_of(&release)? };
        Ok(PyState { inner: self.inner.rebond(&state.inner, &change).map_err(sim_error)? })
    }

    /// The rollout primitive: from `state`, under `params`, for `duration` seconds. Stops
    /// early at the first invalid step (see `Rollout.invalid`). `docks`: changes of bonds
    /// armed for the rollout, dicts with `make` and `release` (connector pairs), each made at
    /// the first physics step at which its faces align (`Rollout.bond_changes`).
    #[pyo3(signature = (state, params, duration, docks = Vec::new()))]
    fn rollout(
        &self,
        py: Python<'_>,
        state: &PyState,
        params: &PyParams,
        duration: f64,
        docks: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<PyRollout> {
        let docks = docks.iter().map(change_of).collect::<PyResult<Vec<_>>>()?;
        let (sim, s, p) = (self.inner.clone(), state.inner.clone(), params.inner);
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let r = interruptible(py, &cancel, move || {
            let stop = || c.load(Ordering::Relaxed);
            sim.rollout(&s, &p, duration, &RolloutOptions { docks: &docks, ..RolloutOptions::until(&stop) })
        })?;
        Ok(PyRollout::from_rollout(r.map_err(sim_error)?, self.inner.robot().actuator_count()))
    }

    /// Moves the robot from `state` along a joint path instead of the oscillators: `times`
    /// (s, from 0, increasing) and, at each, every actuator's angle (`angles`, degrees, in
    /// actuator order and convention, as `joint_angles` gives them), followed piecewise
    /// linearly, then held for `hold` s. Invalid also where blocks of different modules go
    /// through each other (`"self_collision"`). `docks` as for `rollout`.
    #[pyo3(signature = (state, times, angles, hold = 0.0, docks = Vec::new()))]
    fn follow(
        &self,
        py: Python<'_>,
        state: &PyState,
        times: Vec<f64>,
        angles: Vec<Vec<f64>>,
        hold: f64,
        docks: Vec<Bound<'_, PyAny>>,
    ) -> PyResult<PyRollout> {
        let docks = docks.iter().map(change_of).collect::<PyResult<Vec<_>>>()?;
        let path = mtran_sim::JointPath { times, angles };
        let (sim, s) = (self.inner.clone(), state.inner.clone());
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let r = interruptible(py, &cancel, move || {
            let stop = || c.load(Ordering::Relaxed);
            sim.follow(&s, &path, hold, &RolloutOptions { docks: &docks, ..RolloutOptions::until(&stop) })
        })?;
        Ok(PyRollout::from_rollout(r.map_err(sim_error)?, self.inner.robot().actuator_count()))
    }

    /// Every actuator's angle in `state`, degrees, in actuator order and convention (the
    /// rows `follow` takes).
    fn joint_angles(&self, state: &PyState) -> PyResult<Vec<f64>> {
        self.inner.joint_angles_of(&state.inner).map_err(sim_error)
    }

    /// A reconfiguration motion: `module` (attached by one block) carries its free block to
    /// `site`, a pair of connectors (`("L1.B.SideMinus", "R1.B.SidePlus")`: a face of its free
    /// block and a free face of another module), planned in its joint space (joint-grid A*)
    /// and confirmed in physics. Returns a dict: `module`, `make` and `release` (the bonds),
    /// `waypoints` (the module's physical joint angles, degrees), `expanded` (grid points),
    /// `planner`, `rollout` (its end state in the new structure). Raises `SimError` saying
    /// why a motion cannot be made.
    #[pyo3(signature = (state, module, site, joint_speed_deg_s = 45.0, hold = 1.0))]
    fn plan_motion<'py>(
        &self,
        py: Python<'py>,
        state: &PyState,
        module: &str,
        site: (String, String),
        joint_speed_deg_s: f64,
        hold: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        if !(joint_speed_deg_s.is_finite() && joint_speed_deg_s > 0.0) {
            return Err(SimError::new_err(format!("joint_speed_deg_s must be positive, got {joint_speed_deg_s}")));
        }
        let settings = mtran::reconfig::MotionSettings {
            joint_speed_deg_s,
            hold_s: hold,
            ..mtran::reconfig::MotionSettings::default()
        };
        let bond = Bond(connector_of(&site.0)?, connector_of(&site.1)?);
        let (sim, s, m) = (self.inner.clone(), state.inner.clone(), module.to_string());
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let motion = interruptible(py, &cancel, move || {
            let stop = || c.load(Ordering::Relaxed);
            mtran::reconfig::plan_motion_until(&sim, &s, &m, &bond, &settings, Some(&stop))
        })?
        .map_err(|e| SimError::new_err(e.to_string()))?;
        motion_dict(py, motion, self.inner.robot().actuator_count())
    }

    /// A shortest sequence of reconfiguration motions from `state` to a configuration whose
    /// bonds are `target` (connector pairs), found by A* over the robot's connection graphs
    /// (`heuristic=False`: breadth-first), and, with `confirm` (the default), every motion
    /// run in physics. Returns a dict: `moves` (each `(module, (face, face))`), `expanded`,
    /// `motions` (with `confirm`: per motion the dict `plan_motion` gives). Raises `SimError`
    /// saying why when no sequence is found within `max_expansions` or a motion fails.
    #[pyo3(signature = (state, target, heuristic = true, max_expansions = 5000, confirm = true))]
    fn plan_reconfiguration<'py>(
        &self,
        py: Python<'py>,
        state: &PyState,
        target: Vec<(String, String)>,
        heuristic: bool,
        max_expansions: usize,
        confirm: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        use mtran::reconfig::{SearchSettings, confirm_until, plan_reconfiguration_until};
        let target = bonds_of(&target)?;
        let settings = SearchSettings { heuristic, max_expansions, ..SearchSettings::default() };
        let (sim, s) = (self.inner.clone(), state.inner.clone());
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let found = interruptible(py, &cancel, move || -> Result<_, mtran::reconfig::ReconfigError> {
            let stop = || c.load(Ordering::Relaxed);
            let seq = plan_reconfiguration_until(&sim, &s, &target, &settings, Some(&stop))?;
            let motions =
                if confirm { confirm_until(&sim, &s, &seq, &settings.motion, Some(&stop))? } else { Vec::new() };
            Ok((seq, motions))
        })?
        .map_err(|e| SimError::new_err(e.to_string()))?;
        let (seq, motions) = found;
        let d = PyDict::new(py);
        let moves: Vec<(String, (String, String))> =
            seq.moves.iter().map(|m| (m.module.clone(), bond_pair(&m.site))).collect();
        d.set_item("moves", moves)?;
        d.set_item("expanded", seq.expanded)?;
        let n = self.inner.robot().actuator_count();
        let out = motions.into_iter().map(|m| motion_dict(py, m, n)).collect::<PyResult<Vec<_>>>()?;
        d.set_item("motions", out)?;
        Ok(d)
    }

    /// Runs `params` for `seconds` from `state` (default: the robot settled at the origin)
    /// and returns the trajectory. The same as one `rollout`, with the settling done for you.
    #[pyo3(signature = (params, seconds, state = None))]
    fn run(&self, py: Python<'_>, params: &PyParams, seconds: f64, state: Option<&PyState>) -> PyResult<PyRollout> {
        let start = match state {
            Some(s) => s.clone(),
            None => self.settle(py, 0.0, 0.0, 0.0, 1.0)?,
        };
        self.rollout(py, &start, params, seconds, Vec::new())
    }

    fn __repr__(&self) -> String {
        format!("Simulator(robot={:?}, obstacles={})", self.inner.robot().name(), self.inner.obstacles().len())
    }
}

/// A physics configuration as the dict `Simulator(config=...)` takes.
fn config_dict<'py>(py: Python<'py>, config: &SimConfig) -> PyResult<Bound<'py, PyAny>> {
    let json = serde_json::to_string(config).expect("a config serialises");
    py.import("json")?.call_method1("loads", (json,))
}

/// mtran's physics settings (`SimConfig::default()`) as a dict, the form `Simulator(config=...)`
/// and `Robot.to_mjcf(config=...)` take.
#[pyfunction]
fn default_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    config_dict(py, &SimConfig::default())
}

/// The fixed accuracy reference (`SimConfig::reference()`: the previous model at 1/1200 s)
/// as a dict, the form `Simulator(config=...)` takes.
#[pyfunction]
fn reference_config(py: Python<'_>) -> PyResult<Bound<'_, PyAny>> {
    config_dict(py, &SimConfig::reference())
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(default_config, m)?)?;
    m.add_function(wrap_pyfunction!(reference_config, m)?)?;
    m.add_class::<PyObstacle>()?;
    m.add_class::<PyState>()?;
    m.add_class::<PyRollout>()?;
    m.add_class::<PySimulator>()?;
    Ok(())
}
