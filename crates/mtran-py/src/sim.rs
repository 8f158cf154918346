//! `Obstacle` and `Simulator` (`State` and `Rollout` are in `state.rs`).

use crate::core::{PyParams, PyRobot};
use crate::errors::{SimError, sim_error};
use crate::interruptible;
use crate::state::{PyRollout, PyState, bond_pair, bonds_of, change_of, connector_of, motion_dict};
use mtran_core::prelude::*;
use mtran_core::robot::{Bond, BondChange};
use mtran_sim::{Bounds, Obstacle, Pose2, RolloutOptions, SimConfig, Simulator};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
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
    /// the robot does not have, a loop left or the robot split). `becomes`: a library
    /// structure (`Robot`) the change forms, whose network then takes over (`State.structure`);
    /// `SimError` if the robot after the change is not that structure.
    #[pyo3(signature = (state, make = Vec::new(), release = Vec::new(), becomes = None))]
    fn rebond(
        &self,
        state: &PyState,
        make: Vec<(String, String)>,
        release: Vec<(String, String)>,
        becomes: Option<PyRef<'_, PyRobot>>,
    ) -> PyResult<PyState> {
        let becomes = becomes.map(|r| r.inner.description().clone());
        let change = BondChange { make: bonds_of(&make)?, release: bonds_of(&release)?, becomes };
        Ok(PyState { inner: self.inner.rebond(&state.inner, &change).map_err(sim_error)? })
    }

    /// The rollout primitive: from `state`, under `params`, for `duration` seconds. Stops
    /// early at the first invalid step (see `Rollout.invalid`). `docks`: changes of bonds
    /// armed for the rollout, dicts with `make` and `release` (connector pairs) and optionally
    /// `becomes` (the library structure, a `Robot`, the change forms), each made at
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
    /// through each other (`"self_collision"`). `docks` as for `rollout`, made no sooner than
    /// `dock_after` s from the start (a motion switches its connectors on when it reaches its
    /// site, as `plan_motion` does); `tip_block` (`"MODULE.A"` or `"MODULE.B"`): the block
    /// whose tilt from where it started counts as tipping, instead of the reference module's
    /// (the block a motion holds still).
    #[pyo3(signature = (state, times, angles, hold = 0.0, docks = Vec::new(), dock_after = 0.0, tip_block = None))]
    #[allow(clippy::too_many_arguments)]
    fn follow(
        &self,
        py: Python<'_>,
        state: &PyState,
        times: Vec<f64>,
        angles: Vec<Vec<f64>>,
        hold: f64,
        docks: Vec<Bound<'_, PyAny>>,
        dock_after: f64,
        tip_block: Option<String>,
    ) -> PyResult<PyRollout> {
        let tip_block = match tip_block {
            None => None,
            Some(name) => {
                let robot = self.inner.robot_of(&state.inner).map_err(sim_error)?;
                let block = name.rsplit_once('.').and_then(|(m, b)| {
                    let k = robot.module_index(m)?;
                    match b {
                        "A" => Some(2 * k),
                        "B" => Some(2 * k + 1),
                        _ => None,
                    }
                });
                Some(block.ok_or_else(|| {
                    SimError::new_err(format!("tip_block `{name}`: not MODULE.A or MODULE.B of this robot"))
                })?)
            }
        };
        let docks = docks.iter().map(change_of).collect::<PyResult<Vec<_>>>()?;
        let path = mtran_sim::JointPath { times, angles };
        let (sim, s) = (self.inner.clone(), state.inner.clone());
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let r = interruptible(py, &cancel, move || {
            let stop = || c.load(Ordering::Relaxed);
            let options = RolloutOptions { docks: &docks, dock_after, tip_block, ..RolloutOptions::until(&stop) };
            sim.follow(&s, &path, hold, &options)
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
    /// (`heuristic=False`: breadth-first), or, with `target` a `Robot` (a library structure),
    /// to a configuration that is that structure (any module playing any of its parts, the
    /// structure standing within the tip angle of upright, as its gaits were learned; A* on
    /// the kinds of faces its bonds join, or breadth-first); and, with `confirm` (the
    /// default), every motion run in physics. A motion's module may carry up to `max_carried` modules bonded beyond
    /// its free block (0: every module moves alone). Returns a dict: `moves` (each
    /// `(module, (face, face))`), `carried` (per move the modules it carries), `released` (per
    /// move the bond released), `expanded`, `motions` (with `confirm`: per motion the dict
    /// `plan_motion` gives, with `carried`). Raises `SimError` saying why when no sequence is
    /// found within `max_expansions` or a motion fails. `weight` (1: a shortest sequence)
    /// weights the heuristic: fewer configurations expanded, a sequence at most that many
    /// times as long.
    #[pyo3(signature = (state, target, heuristic = true, max_expansions = 5000, confirm = true, max_carried = 2,
        weight = 1))]
    #[allow(clippy::too_many_arguments)]
    fn plan_reconfiguration<'py>(
        &self,
        py: Python<'py>,
        state: &PyState,
        target: Bound<'py, PyAny>,
        heuristic: bool,
        max_expansions: usize,
        confirm: bool,
        max_carried: usize,
        weight: usize,
    ) -> PyResult<Bound<'py, PyDict>> {
        use mtran::reconfig::{SearchSettings, confirm_until, plan_reconfiguration_to, plan_reconfiguration_until};
        let structure = target.extract::<PyRef<'_, PyRobot>>().ok().map(|r| r.inner.clone());
        let target = match structure {
            Some(_) => Vec::new(),
            None => bonds_of(&target.extract::<Vec<(String, String)>>()?)?,
        };
        let settings = SearchSettings { heuristic, weight, max_expansions, max_carried, ..SearchSettings::default() };
        let (sim, s) = (self.inner.clone(), state.inner.clone());
        let cancel = Arc::new(AtomicBool::new(false));
        let c = cancel.clone();
        let found = interruptible(py, &cancel, move || -> Result<_, mtran::reconfig::ReconfigError> {
            let stop = || c.load(Ordering::Relaxed);
            let seq = match &structure {
                Some(st) => plan_reconfiguration_to(&sim, &s, st, &settings, Some(&stop))?,
                None => plan_reconfiguration_until(&sim, &s, &target, &settings, Some(&stop))?,
            };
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
        d.set_item("carried", seq.moves.iter().map(|m| m.carried.clone()).collect::<Vec<_>>())?;
        d.set_item("released", seq.moves.iter().map(|m| bond_pair(&m.release)).collect::<Vec<_>>())?;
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
