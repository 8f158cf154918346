//! Scenario files: the planning problem as written in RON (`scenarios/README.md`), read with
//! errors that say file, line and column, and checked before anything is built.

use crate::error::ScenarioError;
use mtran_core::input_set::{Axis, BUILTIN_INPUT_SETS, InputSet, InputSetDesc};
use mtran_core::robot::Robot;
use mtran_core::source::{from_ron_file, from_ron_str};
use mtran_rrt::{PlannerSettings, PoseGoal};
use mtran_sim::{Bounds, Obstacle, SimConfig};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Which robot a scenario uses.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum RobotSource {
    /// A robot built into the library: `"nine_module"`, `"caterpillar9"`, ...
    /// ([`mtran_core::robot::BUILTIN_ROBOTS`]).
    Builtin(String),
    /// A robot description file, relative to the scenario file.
    File(PathBuf),
}

impl RobotSource {
    /// Builds the robot: the built-in one, or the description file read and validated.
    pub fn robot(&self) -> Result<Robot, ScenarioError> {
        match self {
            RobotSource::Builtin(n) => Robot::builtin(n).ok_or_else(|| ScenarioError::UnknownRobot(n.clone())),
            RobotSource::File(p) => Ok(Robot::load(p)?),
        }
    }

    /// The robot a command-line argument names: a built-in robot's name, else a description
    /// file.
    pub fn from_arg(arg: &str) -> Self {
        if Robot::builtin_names().any(|n| n == arg) {
            RobotSource::Builtin(arg.into())
        } else {
            RobotSource::File(arg.into())
        }
    }
}

/// Which input set a scenario plans with.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InputSource {
    /// A set built into the library: `"table1"` (the paper's, the default), `"evolved"` or
    /// `"table1_evolved"` (both, Table I first: the shipped scenarios' set).
    Builtin(String),
    /// An input set file (the format of `scenarios/inputs/table1.ron`), relative to the
    /// scenario file.
    File(PathBuf),
    /// The set written out in the scenario: `InputSet(axes: [...])`, as in an input set file.
    InputSet {
        /// The axes (see [`InputSetDesc`]).
        axes: Vec<Axis>,
    },
}

impl InputSource {
    /// Builds the set for `robot`: the built-in one, the file read and validated, or the
    /// inline set validated; then checked to set exactly the robot's parameters (an error
    /// naming the missing and extra ones, where in the file for a file).
    pub fn input_set(&self, robot: &Robot) -> Result<InputSet, ScenarioError> {
        let (space, name) = (robot.space(), robot.name());
        Ok(match self {
            InputSource::Builtin(n) => InputSet::builtin(n)
                .ok_or_else(|| ScenarioError::UnknownInputSet(n.clone()))?
                .for_space(&space, name)?,
            InputSource::File(p) => InputSet::load_for(p, &space, name)?,
            InputSource::InputSet { axes } => {
                InputSet::new(InputSetDesc { axes: axes.clone() })?.for_space(&space, name)?
            }
        })
    }
}

impl InputSource {
    /// The input set a command-line argument names: a built-in set's name
    /// ([`BUILTIN_INPUT_SETS`]), else an input set file.
    pub fn from_arg(arg: &str) -> Self {
        if BUILTIN_INPUT_SETS.contains(&arg) { InputSource::Builtin(arg.into()) } else { InputSource::File(arg.into()) }
    }
}

impl From<InputSetDesc> for InputSource {
    fn from(d: InputSetDesc) -> Self {
        InputSource::InputSet { axes: d.axes }
    }
}

/// The names of the built-in input sets, for messages.
pub fn builtin_input_sets() -> String {
    BUILTIN_INPUT_SETS.join(", ")
}

fn nine() -> RobotSource {
    RobotSource::Builtin("nine_module".into())
}

/// The goal region of a scenario.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GoalSpec {
    /// Goal pose `(X, Y, Theta)`, u and degrees.
    pub pose: (f64, f64, f64),
    /// Position tolerance, u. Range: `(0, 1000000]`.
    pub position_tolerance: f64,
    /// Heading tolerance, degrees. Range: `(0, 180]` (180: any heading).
    pub heading_tolerance_deg: f64,
}

impl GoalSpec {
    /// Checks the tolerances, and that the goal lies inside `bounds`.
    pub fn validate(&self, bounds: &Bounds) -> Result<(), ScenarioError> {
        let checks = [
            ("goal.position_tolerance", self.position_tolerance, 1e6, "must be in (0, 1000000] u"),
            (
                "goal.heading_tolerance_deg",
                self.heading_tolerance_deg,
                180.0,
                "must be in (0, 180] deg (180: any heading)",
            ),
        ];
        for (name, value, max, why) in checks {
            if !(value.is_finite() && value > 0.0 && value <= max) {
                return Err(ScenarioError::BadGoal { name, value, why });
            }
        }
        if !bounds.contains(self.pose.0, self.pose.1) {
            return Err(ScenarioError::GoalOutOfBounds(self.pose.0, self.pose.1));
        }
        Ok(())
    }

    /// The goal region for the planner.
    pub fn region(&self) -> PoseGoal {
        PoseGoal {
            position: [self.pose.0, self.pose.1],
            heading_deg: self.pose.2,
            position_tolerance: self.position_tolerance,
            heading_tolerance_deg: self.heading_tolerance_deg,
        }
    }
}

/// A planning problem, as written in a RON scenario file (see `scenarios/README.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name (used for the output folder).
    pub name: String,
    /// The robot.
    #[serde(default = "nine")]
    pub robot: RobotSource,
    /// Bounds Module 1 must stay in, u.
    pub bounds: Bounds,
    /// Start pose `(X, Y, Theta)`, u and degrees.
    pub start: (f64, f64, f64),
    /// Goal region.
    pub goal: GoalSpec,
    /// Static box obstacles.
    #[serde(default)]
    pub obstacles: Vec<Obstacle>,
    /// The input set (when absent the robot's default: Table I for the nine-module robot, a
    /// built-in robot's learned set for another): built in, a file, or written out.
    #[serde(default)]
    pub inputs: Option<InputSource>,
    /// Planner settings (each checked by [`PlannerSettings::validate`]).
    #[serde(default)]
    pub planner: PlannerSettings,
    /// Physics settings (each checked by [`SimConfig::validate`]).
    #[serde(default)]
    pub physics: SimConfig,
    /// The structures `plan` may choose from: when given, it plans for each one (instead of
    /// `robot` with `inputs`) and keeps the solved and confirmed plan of the shortest duration
    /// ([`Scenario::structures`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub robots: Vec<Structure>,
    /// The robot may change its shape on the way: it starts as the first of `robots` and may
    /// become any other of them with as many modules, by reconfiguration motions in physics
    /// ([`crate::reshape`]); `plan` keeps the solved plan of the shortest duration, changing
    /// shape only where that is shorter than keeping it.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub reconfigure: bool,
}

/// A robot file and an input set file named relative to `dir` (the scenario file's folder),
/// joined to it.
fn relative_to(dir: &Path, robot: &mut RobotSource, inputs: &mut Option<InputSource>) {
    if let RobotSource::File(f) = robot {
        if f.is_relative() {
            *f = dir.join(&*f);
        }
    }
    if let Some(InputSource::File(f)) = inputs {
        if f.is_relative() {
            *f = dir.join(&*f);
        }
    }
}

/// One structure a scenario offers: a robot and, optionally, its input set (else the robot's
/// default, [`InputSet::default_name_for`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Structure {
    /// The robot.
    pub robot: RobotSource,
    /// Its input set.
    #[serde(default)]
    pub inputs: Option<InputSource>,
}

impl Scenario {
    /// The scenarios of the structures it offers: one per entry of `robots`, each this
    /// scenario with that robot and input set (and no `robots`); this scenario alone if it
    /// offers none.
    pub fn structures(&self) -> Vec<Scenario> {
        if self.robots.is_empty() {
            return vec![self.clone()];
        }
        self.robots
            .iter()
            .map(|s| Scenario {
                robot: s.robot.clone(),
                inputs: s.inputs.clone(),
                robots: Vec::new(),
                reconfigure: false,
                ..self.clone()
            })
            .collect()
    }

    /// The paper's problem without obstacles: the built-in nine-module robot, Table I, default
    /// physics and planner, bounds `(-6, -12)` to `(24, 12)`, start `(0, 0, 0)`, goal
    /// `(18, 0, 0)` within 1.5 u and 30 degrees.
    pub fn builtin_default() -> Self {
        Scenario {
            name: "open_field".into(),
            robot: nine(),
            bounds: Bounds { min: [-6.0, -12.0], max: [24.0, 12.0] },
            start: (0.0, 0.0, 0.0),
            goal: GoalSpec { pose: (18.0, 0.0, 0.0), position_tolerance: 1.5, heading_tolerance_deg: 30.0 },
            obstacles: Vec::new(),
            inputs: None,
            planner: PlannerSettings::default(),
            physics: SimConfig::default(),
            robots: Vec::new(),
            reconfigure: false,
        }
    }

    /// Reads a scenario file; a robot file and an input set file are resolved relative to it.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let mut s: Scenario = from_ron_file(path)?;
        let dir = path.parent().unwrap_or(Path::new("."));
        relative_to(dir, &mut s.robot, &mut s.inputs);
        for st in &mut s.robots {
            relative_to(dir, &mut st.robot, &mut st.inputs);
        }
        Ok(s)
    }

    /// Parses scenario text; `file` labels errors.
    pub fn from_ron(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Ok(from_ron_str(text, file)?)
    }

    /// The robot.
    pub fn robot(&self) -> Result<Robot, ScenarioError> {
        self.robot.robot()
    }

    /// The input set, for the scenario's robot ([`InputSource::input_set`]); a scenario that
    /// names none gets the robot's default ([`InputSet::default_name_for`]: Table I for the
    /// nine-module robot, a built-in robot's learned set for another).
    pub fn input_set(&self, robot: &Robot) -> Result<InputSet, ScenarioError> {
        match &self.inputs {
            None => match InputSet::default_name_for(robot.name()) {
                Some(n) => InputSource::Builtin(n.into()).input_set(robot),
                None => Err(ScenarioError::NoInputSet(robot.name().into())),
            },
            Some(src) => src.input_set(robot),
        }
    }

    /// Checks the planner settings, the bounds and the goal (the physics and the obstacles
    /// are checked where the simulator is built, [`mtran_sim::Simulator::new`]).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.planner.validate()?;
        self.bounds.validate()?;
        self.goal.validate(&self.bounds)
    }
}
