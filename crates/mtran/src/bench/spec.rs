//! The sweep file: which scenarios, planner configurations and seeds, with which limits.

use crate::scenario::{InputSource, RobotSource};
use crate::{Scenario, ScenarioError};
use mtran_core::source::from_ron_file;
use mtran_rrt::{PlannerSettings, Value};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A sweep: every scenario x every planner configuration x every seed, each run with the
/// same limits. Read from RON ([`BenchSpec::load`]), for example
///
/// ```ron
/// (
///     name: "fig11_fig12",
///     scenarios: ["../scenarios/fig11_obstacle_front.ron", "../scenarios/fig12_under_obstacle.ron"],
///     planners: [
///         (name: "model"),                                     // the scenario's own settings
///         (name: "rrt", planner: Some((kind: Rrt, candidates: 8, guided: 4))),
///     ],
///     seeds: (first: 1, count: 10),
///     time_limit: Some(300),
///     max_rollouts: Some(2000),
/// )
/// ```
///
/// Besides its own fields, a sweep may override any declared planner parameter
/// ([`mtran_rrt::PARAMS`]) for every run, as `name: Some(value)` (`time_limit`,
/// `max_rollouts` and `max_iterations` above; `weight: Some(4.0)`, ...); `None` leaves the
/// run's own. Scenario paths are relative to the sweep file's folder.
#[derive(Clone, Debug, PartialEq)]
pub struct BenchSpec {
    /// The experiment's name (OMPL's `Experiment` line, the output folder's default name).
    pub name: String,
    /// Scenario files, or folders of them (every `.ron` file in it, by name).
    pub scenarios: Vec<PathBuf>,
    /// Planner configurations.
    pub planners: Vec<PlannerConfig>,
    /// Seeds of every (scenario, planner) pair.
    pub seeds: Seeds,
    /// Planner parameters set for every run (for example the time limit), by name; the
    /// rest are each run's own (its scenario's or its configuration's).
    pub settings: Vec<(&'static str, Value)>,
    /// Threads of each run (default 1: runs go in parallel instead).
    pub threads_per_run: usize,
    /// Runs at once (0, the default: one per core, divided by `threads_per_run`).
    pub jobs: usize,
    /// The folder the paths are relative to (the sweep file's; not read from the file).
    pub base: PathBuf,
}

/// One planner configuration of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannerConfig {
    /// Its name in the outputs (OMPL's planner name is `control_<name>`).
    pub name: String,
    /// Planner settings for every scenario (missing fields take their defaults; the seed and
    /// the threads come from the sweep, and so do the limits where the sweep gives them).
    /// `None`: each scenario's own settings.
    #[serde(default)]
    pub planner: Option<PlannerSettings>,
    /// The input set for every scenario, for example `Some(Builtin("evolved"))` (a file is
    /// relative to the sweep file's folder). `None`: each scenario's own.
    #[serde(default)]
    pub inputs: Option<InputSource>,
    /// The robot for every scenario (a sweep over robots: one configuration per robot), with
    /// its own default input set unless `inputs` names one (a file is relative to the sweep
    /// file's folder). `None`: each scenario's own.
    #[serde(default)]
    pub robot: Option<RobotSource>,
    /// Runs of this planner come from another program (OMPL's planners:
    /// `benches/ompl_peers.py`), saved where the sweep keeps its runs; `bench` does not run
    /// them and writes those it finds.
    #[serde(default)]
    pub external: bool,
}

/// The seeds of a sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Seeds {
    /// The first seed.
    pub first: u64,
    /// How many: `first..first + count`.
    pub count: u64,
}

/// One run of a sweep: indices of the scenario and planner configuration, and the seed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct RunKey {
    /// Index into [`BenchSpec::scenarios`].
    pub scenario: usize,
    /// Index into [`BenchSpec::planners`].
    pub planner: usize,
    /// The seed.
    pub seed: u64,
}

impl BenchSpec {
    /// Reads a sweep file; errors say `file:line:column`, or which field is out of range.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, ScenarioError> {
        let path = path.as_ref();
        let mut spec: Self = from_ron_file(path)?;
        spec.base = path.parent().map(Path::to_path_buf).unwrap_or_default();
        spec.expand_folders()?;
        spec.validate()?;
        Ok(spec)
    }

    /// Replaces each scenario entry that is a folder by the `.ron` files in it, sorted by
    /// name (a generated set is swept by naming its folder).
    fn expand_folders(&mut self) -> Result<(), ScenarioError> {
        let mut out = Vec::new();
        for s in &self.scenarios {
            let dir = self.base.join(s);
            if !dir.is_dir() {
                out.push(s.clone());
                continue;
            }
            let read = std::fs::read_dir(&dir)
                .map_err(|e| ScenarioError::Bench(format!("scenario folder {}: {e}", dir.display())))?;
            let mut files: Vec<PathBuf> = read
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "ron"))
                .filter_map(|p| p.file_name().map(|n| s.join(n)))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(ScenarioError::Bench(format!("scenario folder {} holds no .ron file", dir.display())));
            }
            out.extend(files);
        }
        self.scenarios = out;
        Ok(())
    }

    /// Checks the counts, names and limits (the scenarios are read when they run, and by
    /// [`BenchSpec::check_scenarios`]).
    pub fn validate(&self) -> Result<(), ScenarioError> {
        let bad = |what: String| Err(ScenarioError::Bench(what));
        if self.scenarios.is_empty() || self.planners.is_empty() {
            return bad("a sweep needs at least one scenario and one planner".into());
        }
        if !(1..=100_000).contains(&self.seeds.count) {
            return bad(format!("seeds.count {} must be in 1..=100000", self.seeds.count));
        }
        if self.seeds.first.checked_add(self.seeds.count).is_none() {
            return bad("seeds: first + count overflows".into());
        }
        let mut names = std::collections::HashSet::new();
        for p in &self.planners {
            if p.name.is_empty() || !p.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-') {
                return bad(format!("planner name {:?}: use letters, digits, `_` and `-`", p.name));
            }
            if !names.insert(&p.name) {
                return bad(format!("planner name {:?} given twice", p.name));
            }
            if p.external && (p.planner.is_some() || p.inputs.is_some() || p.robot.is_some()) {
                return bad(format!("planner {:?}: an external planner takes no settings", p.name));
            }
            if let Some(s) = &p.planner {
                s.validate().map_err(|e| ScenarioError::Bench(format!("planner {:?}: {e}", p.name)))?;
            }
        }
        for &(name, v) in &self.settings {
            let p = mtran_rrt::settings::param(name).expect("read from the declared table");
            if !p.accepts(v) {
                return bad(format!("{name} {v} {}", p.range_text()));
            }
        }
        let mut labels = std::collections::HashSet::new();
        for i in 0..self.scenarios.len() {
            if !labels.insert(self.scenario_label(i)) {
                return bad(format!(
                    "two scenario files are called {:?}: the outputs are named after the file, give them distinct names",
                    self.scenario_label(i)
                ));
            }
        }
        if !(1..=256).contains(&self.threads_per_run) {
            return bad(format!("threads_per_run {} must be in 1..=256", self.threads_per_run));
        }
        if self.jobs > 256 {
            return bad(format!("jobs {} must be in 0..=256 (0: one per core)", self.jobs));
        }
        Ok(())
    }

    /// Reads every scenario once, so that a bad one is reported before any run starts.
    pub fn check_scenarios(&self) -> Result<(), ScenarioError> {
        for i in 0..self.scenarios.len() {
            let s = self.scenario(i)?;
            for p in self.planners.iter().filter(|p| !p.external) {
                if p.planner.is_some() || p.inputs.is_some() || p.robot.is_some() {
                    crate::System::new(self.configured(s.clone(), p))?;
                }
            }
        }
        Ok(())
    }

    /// `scenario` with the settings, the robot and the input set of planner configuration
    /// `p`, where it gives them (another robot than the scenario's brings its own default
    /// input set unless `p` names one).
    pub fn configured(&self, mut scenario: Scenario, p: &PlannerConfig) -> Scenario {
        if let Some(settings) = p.planner {
            scenario.planner = settings;
        }
        if let Some(robot) = &p.robot {
            let robot = match robot {
                RobotSource::File(f) if f.is_relative() => RobotSource::File(self.base.join(f)),
                other => other.clone(),
            };
            if robot != scenario.robot {
                scenario.inputs = None;
            }
            scenario.robot = robot;
            scenario.robots.clear();
        }
        if let Some(inputs) = &p.inputs {
            scenario.inputs = Some(match inputs {
                InputSource::File(f) if f.is_relative() => InputSource::File(self.base.join(f)),
                other => other.clone(),
            });
        }
        scenario
    }

    /// Scenario `i`, read from its file.
    pub fn scenario(&self, i: usize) -> Result<Scenario, ScenarioError> {
        Scenario::load(self.base.join(&self.scenarios[i]))
    }

    /// A file-name label of scenario `i`: its file stem.
    pub fn scenario_label(&self, i: usize) -> String {
        self.scenarios[i]
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| format!("scenario{i}"))
    }

    /// Every run, scenario-major, then planner, then seed.
    pub fn runs(&self) -> Vec<RunKey> {
        let mut out = Vec::new();
        for scenario in 0..self.scenarios.len() {
            for planner in 0..self.planners.len() {
                for seed in self.seeds.first..self.seeds.first + self.seeds.count {
                    out.push(RunKey { scenario, planner, seed });
                }
            }
        }
        out
    }

    /// The value the sweep sets for planner parameter `name`, if it sets one.
    pub fn setting(&self, name: &str) -> Option<Value> {
        self.settings.iter().rev().find(|(n, _)| *n == name).map(|&(_, v)| v)
    }

    /// The sweep's time limit per run, s, if it sets one.
    pub fn time_limit(&self) -> Option<f64> {
        match self.setting("time_limit")? {
            Value::Float(t) => Some(t),
            Value::Int(n) => Some(n as f64),
            _ => None,
        }
    }

    /// The sweep's value of a count parameter (`max_iterations`, `max_rollouts`), if it sets
    /// one.
    pub fn count(&self, name: &str) -> Option<usize> {
        match self.setting(name)? {
            Value::Int(n) => Some(n as usize),
            _ => None,
        }
    }

    /// Runs at once on a machine with `cores` cores.
    pub fn parallel_runs(&self, cores: usize) -> usize {
        if self.jobs > 0 { self.jobs } else { (cores / self.threads_per_run).max(1) }
    }
}

/// The fields of a sweep file besides the planner parameters.
const SPEC_FIELDS: &[&str] = &["name", "scenarios", "planners", "seeds", "threads_per_run", "jobs"];

/// Every field a sweep file may have: its own and the declared planner parameters.
const ALL_FIELDS: [&str; SPEC_FIELDS.len() + mtran_rrt::PARAMS.len()] = {
    let mut all = [""; SPEC_FIELDS.len() + mtran_rrt::PARAMS.len()];
    let mut i = 0;
    while i < all.len() {
        all[i] = if i < SPEC_FIELDS.len() { SPEC_FIELDS[i] } else { mtran_rrt::PARAMS[i - SPEC_FIELDS.len()].name };
        i += 1;
    }
    all
};

impl<'de> Deserialize<'de> for BenchSpec {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::{Error, MapAccess, Visitor};
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = BenchSpec;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a sweep: name, scenarios, planners, seeds, and planner parameters")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<BenchSpec, A::Error> {
                let (mut name, mut scenarios, mut planners, mut seeds) = (None, None, None, None);
                let (mut settings, mut threads_per_run, mut jobs) = (Vec::new(), 1, 0);
                while let Some(key) = map.next_key::<String>()? {
                    match key.as_str() {
                        "name" => name = Some(map.next_value()?),
                        "scenarios" => scenarios = Some(map.next_value()?),
                        "planners" => planners = Some(map.next_value()?),
                        "seeds" => seeds = Some(map.next_value()?),
                        "threads_per_run" => threads_per_run = map.next_value()?,
                        "jobs" => jobs = map.next_value()?,
                        other => {
                            let Some(p) = mtran_rrt::settings::param(other) else {
                                return Err(A::Error::unknown_field(other, &ALL_FIELDS));
                            };
                            use mtran_rrt::settings::table::Type;
                            let v = match p.ty {
                                Type::Int => map.next_value::<Option<u64>>()?.map(Value::Int),
                                Type::Float => map.next_value::<Option<f64>>()?.map(Value::Float),
                                Type::Bool => map.next_value::<Option<bool>>()?.map(Value::Bool),
                                Type::Kind => map.next_value::<Option<mtran_rrt::PlannerKind>>()?.map(Value::Kind),
                            };
                            if let Some(v) = v {
                                settings.push((p.name, v));
                            }
                        }
                    }
                }
                Ok(BenchSpec {
                    name: name.ok_or_else(|| A::Error::missing_field("name"))?,
                    scenarios: scenarios.ok_or_else(|| A::Error::missing_field("scenarios"))?,
                    planners: planners.ok_or_else(|| A::Error::missing_field("planners"))?,
                    seeds: seeds.ok_or_else(|| A::Error::missing_field("seeds"))?,
                    settings,
                    threads_per_run,
                    jobs,
                    base: PathBuf::new(),
                })
            }
        }
        d.deserialize_struct("BenchSpec", SPEC_FIELDS, V)
    }
}

impl Serialize for BenchSpec {
    /// The sweep's fields, and each planner parameter it sets under its own name.
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("name", &self.name)?;
        m.serialize_entry("scenarios", &self.scenarios)?;
        m.serialize_entry("planners", &self.planners)?;
        m.serialize_entry("seeds", &self.seeds)?;
        for &(name, v) in &self.settings {
            match v {
                Value::Int(n) => m.serialize_entry(name, &n)?,
                Value::Float(x) => m.serialize_entry(name, &x)?,
                Value::Bool(b) => m.serialize_entry(name, &b)?,
                Value::Kind(k) => m.serialize_entry(name, &k)?,
            }
        }
        m.serialize_entry("threads_per_run", &self.threads_per_run)?;
        m.serialize_entry("jobs", &self.jobs)?;
        m.end()
    }
}
