//! What [`learn`](super::learn) writes: the report, the input set file, and the saved results
//! of finished steps that a rerun resumes from.

use super::stances::FoundStance;
use super::{Behaviour, LearnError, LearnSettings, TaskResult};
use mtran_core::params::CoherentParams;
use mtran_core::robot::Robot;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// One input of the learned set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnedInput {
    /// Its name in the set: `"STANCE BEHAVIOUR"`.
    pub name: String,
    /// The stance's name.
    pub stance: String,
    /// The behaviour.
    pub behaviour: Behaviour,
    /// The parameters.
    pub params: CoherentParams,
    /// Its fitness in the search.
    pub fitness: f64,
    /// Its motion per planner step from start states the search never saw (u, or degrees
    /// for a turn).
    pub per_step: f64,
    /// The same at the fine physics step.
    pub per_step_fine: f64,
}

/// What [`learn`](super::learn) found and measured (`learn.json`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnReport {
    /// The robot's name.
    pub robot: String,
    /// The settings (threads aside, the fingerprint covers them).
    pub settings: LearnSettings,
    /// A hash of the robot's description and the settings but `threads` and `behaviours`:
    /// saved steps are reused only under the same fingerprint. Each saved step is one stance
    /// or one stance and behaviour, whose search does not depend on the others learned beside
    /// it (its random streams come from its stance and behaviour), so a run that adds a
    /// behaviour reuses the searches it shares with the run before.
    pub fingerprint: String,
    /// The stances kept.
    pub stances: Vec<FoundStance>,
    /// The inputs that passed, in the set's order.
    pub inputs: Vec<LearnedInput>,
    /// The stances and behaviours left out, and why.
    pub left_out: Vec<(String, String)>,
    /// The saved steps of an earlier run this run reused (`stances`, `flat-forward`, ...).
    pub resumed: Vec<String>,
    /// Physics rollouts in all (stances, searches, checks, the model; a reused step counts
    /// the rollouts it took when it ran).
    pub rollouts: usize,
    /// Of them, the motion model's.
    pub model_rollouts: usize,
    /// The motion model's key (`plan` looks for `models/<key>.mtm`).
    pub model_key: String,
    /// Wall seconds per phase (`stances`, `inputs`, `model`, `total`) of this run; a resumed
    /// phase counts only what this run did.
    pub seconds: BTreeMap<String, f64>,
}

impl LearnReport {
    /// An empty report for `robot` and `settings`.
    pub fn new(robot: &Robot, settings: &LearnSettings) -> Self {
        use std::hash::Hasher;
        let mut keyed = settings.clone();
        keyed.threads = 0;
        keyed.behaviours.clear();
        let material = format!("{}\n{:?}", robot.description().to_ron(), keyed);
        let mut h = fnv::FnvHasher::default();
        h.write(material.as_bytes());
        Self {
            robot: robot.name().into(),
            settings: settings.clone(),
            fingerprint: format!("{:016x}", h.finish()),
            stances: Vec::new(),
            inputs: Vec::new(),
            left_out: Vec::new(),
            resumed: Vec::new(),
            rollouts: 0,
            model_rollouts: 0,
            model_key: String::new(),
            seconds: BTreeMap::new(),
        }
    }

    /// Adds one stance and behaviour's result.
    pub(super) fn add(&mut self, stance: &FoundStance, behaviour: Behaviour, r: TaskResult) {
        let name = format!("{} {}", stance.name, behaviour.name());
        match r.input {
            Some(params) => self.inputs.push(LearnedInput {
                name,
                stance: stance.name.clone(),
                behaviour,
                params,
                fitness: r.fitness,
                per_step: r.per_step,
                per_step_fine: r.per_step_fine,
            }),
            None => self.left_out.push((name, r.why_not.unwrap_or_else(|| "no candidate".into()))),
        }
    }

    /// The input set file: one alternative per input, named `"STANCE BEHAVIOUR"`, every
    /// parameter of the robot in one row, with a header saying what each input is.
    pub fn input_set_ron(&self) -> String {
        let mut s = format!(
            "// The learned input set of robot `{}`: one input per stance and behaviour, found by `learn`\n\
             // (seed {}, {} generations, omega {} deg/s; learn.json has the figures). Degrees and\n\
             // degrees per second. Input N of the set is the Nth alternative:\n",
            self.robot, self.settings.seed, self.settings.generations, self.settings.omega
        );
        for (k, i) in self.inputs.iter().enumerate() {
            s.push_str(&format!("//   {k}: {} ({:.2} {} per step)\n", i.name, i.per_step, i.behaviour.unit()));
        }
        if self.inputs.iter().any(|i| i.behaviour.is_low()) {
            s.push_str(&format!(
                "// the low crawls keep under {} u when held (`learn --low-height`)\n",
                self.settings.low_height
            ));
        }
        for st in &self.stances {
            s.push_str(&format!(
                "// stance {}: offsets {:?}, reference {:.2} u high, {} blocks on the ground\n",
                st.name,
                st.offsets,
                st.reference_height,
                st.contacts.len()
            ));
        }
        s.push_str("InputSet(\n    axes: [\n        (name: \"learned\", choices: Union([\n");
        for i in &self.inputs {
            let names: Vec<String> = i.params.space().names().map(|n| format!("\"{n}\"")).collect();
            let values: Vec<String> = i.params.values().iter().map(|v| format!("{v}")).collect();
            s.push_str(&format!(
                "            (axes: [(name: \"{}\", choices: Tied(params: [{}], values: [[{}]]))]),\n",
                i.name,
                names.join(", "),
                values.join(", ")
            ));
        }
        s.push_str("        ])),\n    ],\n)\n");
        s
    }
}

#[derive(Serialize, Deserialize)]
struct Saved<T> {
    fingerprint: String,
    value: T,
}

/// The value saved under `key` in `out/progress/` with this fingerprint (and `true`), or
/// `make()`'s, saved there at once (and `false`).
pub(super) fn cached<T: Serialize + DeserializeOwned>(
    out: &Path,
    key: &str,
    fingerprint: &str,
    make: impl FnOnce() -> Result<T, LearnError>,
) -> Result<(T, bool), LearnError> {
    let path = out.join("progress").join(format!("{key}.json"));
    if let Ok(text) = std::fs::read_to_string(&path) {
        if let Ok(saved) = serde_json::from_str::<Saved<T>>(&text) {
            if saved.fingerprint == fingerprint {
                return Ok((saved.value, true));
            }
        }
    }
    let value = make()?;
    let saved = Saved { fingerprint: fingerprint.to_string(), value };
    let text = serde_json::to_string_pretty(&saved).expect("plain data");
    std::fs::write(&path, text).map_err(|source| LearnError::Io { path: path.clone(), source })?;
    Ok((saved.value, false))
}
