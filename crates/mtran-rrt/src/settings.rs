//! The planner's settings: one definition, with the ranges they are checked against.

use crate::roles::Termination;
use serde::{Deserialize, Serialize};
use std::time::Duration;
use thiserror::Error;

/// Every setting of a planning run: the algorithm (`dt`, `candidates`, `goal_bias`, `guided`,
/// `keep_all`, `dynamic_domain`, `connect`), the metric of the plane
/// (`position_weight`, `heading_weight`, see [`crate::Se2Bounds`]), the limits
/// (`max_iterations`, `time_limit`) and the run (`seed`, `threads`).
///
/// This is also the `planner` section of a scenario file: unknown fields are errors. The
/// defaults are the settings measured best on the shipped M-TRAN problems (`BENCHMARKS.md`);
/// [`PlannerSettings::paper`] gives the paper's planner. Check a value with
/// [`PlannerSettings::validate`] before planning.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Duration each input is held for, s. Range: `(0, inf)`.
    pub dt: f64,
    /// Candidate inputs tried per extension (`K`); all of them when the set has `K` or fewer.
    /// Range: at least 1.
    pub candidates: usize,
    /// Probability of steering toward the goal instead of a uniform sample. The default, 0.3,
    /// did well on both shipped problems (`BENCHMARKS.md`): fig11 7/10 (best 0.4: 9/10), fig12
    /// 4/10 with connect 5 (the best; 0.4: 2/10). The paper used 0.05. Range: `[0, 1]`.
    pub goal_bias: f64,
    /// Weight of one unit of position in the metric ([`crate::Se2Bounds::position_weight`]).
    /// Range: `[0, inf)`.
    pub position_weight: f64,
    /// Weight of the heading embedding, `w` in `(w cos Theta, w sin Theta)`
    /// ([`crate::Se2Bounds::heading_weight`]). Range: `[0, inf)`.
    pub heading_weight: f64,
    /// Iteration limit. Range: at least 1.
    pub max_iterations: usize,
    /// Wall-time limit, s. Range: `(0, inf)`.
    pub time_limit: f64,
    /// The seed every random choice derives from.
    pub seed: u64,
    /// Worker threads for the candidate propagations (0: one per core). The planner always
    /// runs them in a pool of its own, never rayon's global one, and the result does not
    /// depend on the count.
    pub threads: usize,
    /// How many of the `K` candidates are chosen by the learned input model instead of at
    /// random: the inputs whose average motion so far, made from the nearest vertex, is
    /// predicted to end nearest the target (see [`crate::Rrt`]). 0 draws them all at random, as
    /// the paper does; at least one is always drawn at random. Range: 0, or less than
    /// `candidates`. The defaults of this and the three settings below are the ones measured
    /// best on fig11 (`BENCHMARKS.md`).
    pub guided: usize,
    /// Add every valid candidate to the tree (`true`), not only the one ending nearest the
    /// target.
    pub keep_all: bool,
    /// Dynamic domain (Yershova et al., 2005), in key units: a vertex whose candidates were
    /// all invalid is from then on extended only toward targets within this distance of it;
    /// targets beyond it are drawn again. It stops a vertex pressed against an obstacle from
    /// winning the Voronoi region behind the obstacle over and over. 0 turns it off (the
    /// paper's planner). Range: `[0, inf)`.
    pub dynamic_domain: f64,
    /// Connect (RRT-Connect's greedy extension, kinodynamic): after an extension, extend the
    /// new vertex toward the same target again, up to this many more times, while each step
    /// ends nearer the target. 0 extends once per iteration (the paper's planner).
    pub connect: usize,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            dt: 2.0,
            candidates: 8,
            goal_bias: 0.3,
            position_weight: 1.0,
            heading_weight: 3.0,
            max_iterations: 2000,
            time_limit: 300.0,
            seed: 0,
            threads: 0,
            guided: 4,
            keep_all: true,
            dynamic_domain: 3.0,
            connect: 5,
        }
    }
}

/// A setting outside its range: which, its value, and what is allowed.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("planner setting {name} = {value}: {why}")]
pub struct SettingError {
    /// The setting's name, as in a scenario file.
    pub name: &'static str,
    /// Its value.
    pub value: f64,
    /// What is allowed.
    pub why: &'static str,
}

impl PlannerSettings {
    /// The paper's planner: goal bias 0.05, every candidate at random, only the candidate
    /// nearest the target kept, no dynamic domain, no connect; the other settings as the
    /// defaults.
    pub fn paper() -> Self {
        Self { goal_bias: 0.05, guided: 0, keep_all: false, dynamic_domain: 0.0, connect: 0, ..Self::default() }
    }

    /// Checks every setting against its range (see the fields); the first one outside it is
    /// the error.
    pub fn validate(&self) -> Result<(), SettingError> {
        let bad = |name, value: f64, why| Err(SettingError { name, value, why });
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return bad("dt", self.dt, "must be positive");
        }
        if self.candidates == 0 {
            return bad("candidates", 0.0, "must be at least 1");
        }
        if self.guided > 0 && self.guided >= self.candidates {
            return bad("guided", self.guided as f64, "must be less than candidates (one is always random)");
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return bad("goal_bias", self.goal_bias, "must be in [0, 1]");
        }
        if self.max_iterations == 0 {
            return bad("max_iterations", 0.0, "must be positive");
        }
        if !(self.time_limit.is_finite() && self.time_limit > 0.0) {
            return bad("time_limit", self.time_limit, "must be positive");
        }
        for (name, v) in [
            ("position_weight", self.position_weight),
            ("heading_weight", self.heading_weight),
            ("dynamic_domain", self.dynamic_domain),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v, "must be non-negative");
            }
        }
        Ok(())
    }

    /// The limits as a termination condition: `max_iterations` or `time_limit`, whichever
    /// comes first (add a cancel flag with [`Termination::or_cancel`]).
    pub fn termination(&self) -> Termination {
        Termination::iterations(self.max_iterations).or_time(Duration::from_secs_f64(self.time_limit))
    }

    /// The number of worker threads: `threads`, or one per core when it is 0.
    pub fn worker_threads(&self) -> usize {
        match self.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_and_the_paper_are_valid_and_each_range_is_checked() {
        PlannerSettings::default().validate().unwrap();
        PlannerSettings::paper().validate().unwrap();
        let cases: [(PlannerSettings, &str); 9] = [
            (PlannerSettings { dt: 0.0, ..Default::default() }, "dt"),
            (PlannerSettings { dt: f64::NAN, ..Default::default() }, "dt"),
            (PlannerSettings { candidates: 0, ..Default::default() }, "candidates"),
            (PlannerSettings { guided: 8, ..Default::default() }, "guided"),
            (PlannerSettings { goal_bias: 1.5, ..Default::default() }, "goal_bias"),
            (PlannerSettings { max_iterations: 0, ..Default::default() }, "max_iterations"),
            (PlannerSettings { time_limit: -5.0, ..Default::default() }, "time_limit"),
            (PlannerSettings { heading_weight: -1.0, ..Default::default() }, "heading_weight"),
            (PlannerSettings { dynamic_domain: f64::INFINITY, ..Default::default() }, "dynamic_domain"),
        ];
        for (s, name) in cases {
            let e = s.validate().unwrap_err();
            assert_eq!(e.name, name, "{e}");
            assert!(e.to_string().starts_with(&format!("planner setting {name} = ")), "{e}");
        }
    }
}
