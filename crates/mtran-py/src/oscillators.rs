//! `Oscillators`: the robot's oscillator network in motion, and the joint targets it asks
//! the motors to follow (to drive another engine with, such as MuJoCo running the exported
//! MJCF model).

use crate::core::{PyParams, PyRobot};
use crate::errors::ParamError;
use mtran_core::oscillator::{DEFAULT_GAIN, Oscillators};
use mtran_core::robot::{JOINT_LIMIT_DEG, Robot};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::sync::Arc;

/// The oscillator network of a robot (paper eqs. 2-3), integrated exactly, as the simulator
/// runs it: before each physics step the motors are given the outputs, then the phases
/// advance by the step.
///
/// `outputs()` are the actuator outputs `a_i = beta_i + alpha_i sin(theta_i)` clamped to
/// the joint limits, and their rates; `joint_targets()` are the same as joint coordinates
/// (0 in the assembled pose: the `qpos` of the exported MJCF's hinges). Everything is in
/// radians (and rad/s), in actuator order (`Robot.actuator_names`).
#[pyclass(name = "Oscillators", module = "mtran")]
pub struct PyOscillators {
    robot: Arc<Robot>,
    osc: Oscillators,
    time: f64,
}

/// The most values one array of `Oscillators.run` may hold.
const MAX_VALUES: usize = 50_000_000;

fn check_dt(dt: f64) -> PyResult<()> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(ParamError::new_err(format!("dt must be a positive number of seconds, got {dt}")))
    }
}

impl PyOscillators {
    /// The outputs now, clamped to the joint limits (rad, rad/s).
    fn clamped_outputs(&self) -> (Vec<f64>, Vec<f64>) {
        let limit = JOINT_LIMIT_DEG.to_radians();
        self.osc.outputs(-limit, limit)
    }

    /// The joint targets (rad, rad/s) the outputs `a`, `da` ask for, in actuator order.
    fn targets_of(&self, a: &[f64], da: &[f64]) -> (Vec<f64>, Vec<f64>) {
        let n = self.robot.actuator_count();
        let (mut q, mut dq) = (vec![0.0; n], vec![0.0; n]);
        for j in self.robot.joints() {
            let (t, v) = j.target(a[j.actuator], da[j.actuator]);
            q[j.actuator] = t;
            dq[j.actuator] = v;
        }
        (q, dq)
    }
}

#[pymethods]
impl PyOscillators {
    /// The oscillators of `robot` driven by `params`, from `phases` (rad, one per actuator;
    /// default all zero, as `Simulator.initial_state`; a `State.phases` continues a
    /// simulated state), with synchronisation gain `gain` (1/s; default the paper's 10,
    /// as `SimConfig`).
    #[new]
    #[pyo3(signature = (robot, params, phases = None, gain = DEFAULT_GAIN))]
    fn new(robot: &PyRobot, params: &PyParams, phases: Option<Vec<f64>>, gain: f64) -> PyResult<Self> {
        if !(gain.is_finite() && gain > 0.0) {
            return Err(ParamError::new_err(format!("gain must be a positive number (1/s), got {gain}")));
        }
        let robot = robot.inner.clone();
        let osc = Oscillators::new(robot.network().clone(), gain, robot.drive(&params.inner));
        let mut s = Self { robot, osc, time: 0.0 };
        if let Some(p) = phases {
            s.set_phases(p)?;
        }
        Ok(s)
    }

    /// Switches to `params`; the phases carry on (as a planner input that changes).
    fn set_params(&mut self, params: &PyParams) {
        self.osc.set_drive(self.robot.drive(&params.inner));
    }

    /// Current phases, rad (not wrapped).
    #[getter]
    fn phases(&self) -> Vec<f64> {
        self.osc.phases().to_vec()
    }

    /// Sets the phases (rad, one per actuator).
    #[setter]
    fn set_phases(&mut self, phases: Vec<f64>) -> PyResult<()> {
        let n = self.robot.actuator_count();
        if phases.len() != n {
            return Err(ParamError::new_err(format!("phases needs {n} values, got {}", phases.len())));
        }
        if let Some(i) = phases.iter().position(|p| !p.is_finite()) {
            return Err(ParamError::new_err(format!("phases[{i}] is {}, not a finite number", phases[i])));
        }
        self.osc.set_phases(&phases);
        Ok(())
    }

    /// Time advanced since construction, s.
    #[getter]
    fn time(&self) -> f64 {
        self.time
    }

    /// Advances the phases exactly by `dt` seconds.
    fn step(&mut self, dt: f64) -> PyResult<()> {
        check_dt(dt)?;
        self.osc.step(dt);
        self.time += dt;
        Ok(())
    }

    /// The actuator outputs `a` and their rates `da/dt` now (rad, rad/s), clamped to the
    /// joint limits (a clamped output has rate 0).
    fn outputs(&self) -> (Vec<f64>, Vec<f64>) {
        self.clamped_outputs()
    }

    /// The joint targets `q*` and their rates `dq*/dt` now (rad, rad/s): joint coordinates
    /// from the assembled pose. The exported MJCF's actuator `i` takes
    /// `ctrl = q*_i + mtran_ctrl_rate_gain * dq*_i/dt`.
    fn joint_targets(&self) -> (Vec<f64>, Vec<f64>) {
        let (a, da) = self.clamped_outputs();
        self.targets_of(&a, &da)
    }

    /// Runs `steps` steps of `dt` seconds (at most 50 million values per array) and returns
    /// what each step starts from, as a dict
    /// of arrays: `t` (s, shape (steps,)), `a`, `da`, `q`, `dq` (shape (steps, actuators)),
    /// row `k` before the `k`-th step: what the simulator gives its motors for that step.
    fn run<'py>(&mut self, py: Python<'py>, steps: usize, dt: f64) -> PyResult<Bound<'py, PyDict>> {
        check_dt(dt)?;
        let n = self.robot.actuator_count();
        // Four arrays of steps x actuators floats: at most 50 million values each (400 MB).
        let max_steps = MAX_VALUES / n.max(1);
        if steps > max_steps {
            return Err(ParamError::new_err(format!(
                "steps must be at most {max_steps} ({MAX_VALUES} values per array), got {steps}"
            )));
        }
        let mut t = Vec::with_capacity(steps);
        let (mut a, mut da, mut q, mut dq) = (
            Vec::with_capacity(steps * n),
            Vec::with_capacity(steps * n),
            Vec::with_capacity(steps * n),
            Vec::with_capacity(steps * n),
        );
        for _ in 0..steps {
            t.push(self.time);
            let (oa, oda) = self.clamped_outputs();
            let (tq, tdq) = self.targets_of(&oa, &oda);
            a.extend(oa);
            da.extend(oda);
            q.extend(tq);
            dq.extend(tdq);
            self.osc.step(dt);
            self.time += dt;
        }
        let shape = |v: Vec<f64>| -> Bound<'py, PyArray2<f64>> {
            Array2::from_shape_vec((steps, n), v).expect("n per step").into_pyarray(py)
        };
        let out = PyDict::new(py);
        let times: Bound<'py, PyArray1<f64>> = t.into_pyarray(py);
        out.set_item("t", times)?;
        out.set_item("a", shape(a))?;
        out.set_item("da", shape(da))?;
        out.set_item("q", shape(q))?;
        out.set_item("dq", shape(dq))?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!("Oscillators(robot={:?}, time={:.3})", self.robot.name(), self.time)
    }
}

pub(crate) fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyOscillators>()?;
    Ok(())
}
