//! The planner's settings: one definition, with the ranges they are checked against.

use crate::roles::Termination;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};
use thiserror::Error;

/// Which planner runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum PlannerKind {
    /// Weighted A* on a lattice of the motion model's steps ([`crate::lattice`]), each step
    /// of the path executed in the real propagator and the search repeated from where that
    /// leaves the plan (physics in the loop). The default. Reads `dt`, `weight`, `margin`,
    /// `replan_distance`, `replan_heading_deg`, `max_expansions` and the limits;
    /// `max_iterations` bounds the propagations (executed steps, discarded ones included).
    #[default]
    Model,
    /// The kinodynamic RRT ([`crate::Rrt`]): every candidate step a propagation. Reads the
    /// settings from `dt` to `connect` and the limits.
    Rrt,
}

/// Every setting of a planning run: which planner (`kind`), the algorithm (`dt`, `candidates`, `goal_bias`, `guided`,
/// `keep_all`, `dynamic_domain`, `connect`), the metric of the plane
/// (`position_weight`, `heading_weight`, see [`crate::Se2Bounds`]), the limits
/// (`max_iterations`, `max_nodes`, `time_limit`) and the run (`seed`, `threads`).
///
/// This is also the `planner` section of a scenario file: unknown fields are errors. The
/// defaults are the settings measured best on the shipped M-TRAN problems (`BENCHMARKS.md`);
/// [`PlannerSettings::paper`] gives the paper's planner. Check a value with
/// [`PlannerSettings::validate`] before planning.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Which planner runs (default: [`PlannerKind::Model`]).
    pub kind: PlannerKind,
    /// Duration each input is held for, s. Range: `(0, 60]`.
    pub dt: f64,
    /// Candidate inputs tried per extension (`K`); all of them when the set has `K` or fewer.
    /// Range: `1..=65536`.
    pub candidates: usize,
    /// Probability of steering toward the goal instead of a uniform sample. The default, 0.3,
    /// did well on both shipped problems (`BENCHMARKS.md`): fig11 7/10 (best 0.4: 9/10), fig12
    /// 4/10 with connect 5 (the best; 0.4: 2/10). The paper used 0.05. Range: `[0, 1]`.
    pub goal_bias: f64,
    /// Weight of one unit of position in the metric ([`crate::Se2Bounds::position_weight`]).
    /// Range: `(0, 1000]`.
    pub position_weight: f64,
    /// Weight of the heading embedding, `w` in `(w cos Theta, w sin Theta)`
    /// ([`crate::Se2Bounds::heading_weight`]). Range: `[0, 1000]`.
    pub heading_weight: f64,
    /// Iteration limit. Range: `1..=100000000`.
    pub max_iterations: usize,
    /// Physics rollout budget: planning stops once this many propagations were made (checked
    /// before each iteration and each connect step, so an RRT batch of `candidates` may end
    /// past it by less than one batch; for the model planner a propagation is an iteration).
    /// Range: `1..=100000000`.
    pub max_rollouts: usize,
    /// Limit on the vertices of the tree (about 1.8 KB each for the nine-module
    /// robot, `BENCHMARKS.md`): planning stops cleanly once the tree has this many. The
    /// model planner's tree is its executed steps (the start and each step kept); its
    /// searches are bounded by `max_expansions`. Range: `1..=100000000`.
    pub max_nodes: usize,
    /// Wall-time limit, s. Range: `(0, 604800]` (a week). The planner and its propagations
    /// stop within one propagation step of it (see [`Termination::or_deadline`]).
    pub time_limit: f64,
    /// The seed every random choice derives from.
    pub seed: u64,
    /// Worker threads for the candidate propagations (0: one per core). The planner always
    /// runs them in a pool of its own, never rayon's global one, and the result does not
    /// depend on the count. Range: `0..=256` (more than the machine has is allowed).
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
    /// paper's planner). Range: `[0, 1000000]`.
    pub dynamic_domain: f64,
    /// Connect (RRT-Connect's greedy extension, kinodynamic): after an extension, extend the
    /// new vertex toward the same target again, up to this many more times, while each step
    /// ends nearer the target. 0 extends once per iteration (the paper's planner). Range:
    /// `0..=10000`.
    pub connect: usize,
    /// Model planner: the weight of weighted A* (`f = g + weight * h`); 1 is plain A*
    /// (shortest paths, slowest search), larger searches greedier. The heuristic prices the
    /// way at the fastest step's pace, several times what a path keeps up over a detour, so
    /// the default (8) is about that ratio for the shipped input set (`BENCHMARKS.md`).
    /// Range: `[1, 100]`.
    pub weight: f64,
    /// Model planner: clearance kept from walls on top of each step's own spread, u (the
    /// drift the physics may show before the search is repeated). Range: `[0, 10]`.
    pub margin: f64,
    /// Model planner: repeat the search when the executed step ends farther than this from
    /// where the plan put it, u; within the spread of the step's samples in the model beyond
    /// this, the rest of the plan is moved to where the robot is instead, if it still keeps
    /// clear of the obstacles from there. Range: `(0, 100]`.
    pub replan_distance: f64,
    /// Model planner: repeat the search when the executed step's heading differs from the
    /// plan's by more than this, degrees (within the step's heading spread beyond this, the
    /// plan is moved as for `replan_distance`). Range: `(0, 180]`.
    pub replan_heading_deg: f64,
    /// Model planner: the most lattice states one search expands (a search that runs out
    /// returns the way to the state nearest the goal). Range: `1..=100000000`.
    pub max_expansions: usize,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            kind: PlannerKind::Model,
            dt: 2.0,
            candidates: 8,
            goal_bias: 0.3,
            position_weight: 1.0,
            heading_weight: 3.0,
            max_iterations: 2000,
            max_rollouts: MAX_ITERATIONS,
            max_nodes: 1_000_000,
            time_limit: 300.0,
            seed: 0,
            threads: 0,
            guided: 4,
            keep_all: true,
            dynamic_domain: 3.0,
            connect: 5,
            weight: 8.0,
            margin: 0.3,
            replan_distance: 0.3,
            replan_heading_deg: 10.0,
            max_expansions: 50_000,
        }
    }
}

/// The longest `dt`, s: a minute holds one input for dozens of oscillator periods.
const MAX_DT: f64 = 60.0;
/// The most candidates per extension.
const MAX_CANDIDATES: usize = 65_536;
/// The highest iteration limit.
const MAX_ITERATIONS: usize = 100_000_000;
/// The highest node limit.
const MAX_NODES: usize = 100_000_000;
/// The longest time limit, s (a week).
const MAX_TIME_LIMIT: f64 = 604_800.0;
/// The most worker threads (more than the machine has is allowed: the result does not
/// depend on the count).
const MAX_THREADS: usize = 256;
/// The largest metric weight.
const MAX_WEIGHT: f64 = 1000.0;
/// The largest dynamic-domain radius.
const MAX_DOMAIN: f64 = 1_000_000.0;
/// The most connect steps per iteration.
const MAX_CONNECT: usize = 10_000;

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
        Self {
            kind: PlannerKind::Rrt,
            goal_bias: 0.05,
            guided: 0,
            keep_all: false,
            dynamic_domain: 0.0,
            connect: 0,
            ..Self::default()
        }
    }

    /// Checks every setting against its range (see the fields); the first one outside it is
    /// the error, naming the setting, its value and the range.
    pub fn validate(&self) -> Result<(), SettingError> {
        let bad = |name, value: f64, why| Err(SettingError { name, value, why });
        let within = |v: f64, lo: f64, hi: f64| v.is_finite() && v > lo && v <= hi;
        if !within(self.dt, 0.0, MAX_DT) {
            return bad("dt", self.dt, "must be in (0, 60] s");
        }
        if !(1..=MAX_CANDIDATES).contains(&self.candidates) {
            return bad("candidates", self.candidates as f64, "must be in 1..=65536");
        }
        if self.guided > 0 && self.guided >= self.candidates {
            return bad("guided", self.guided as f64, "must be 0 or less than candidates (one is always random)");
        }
        if !(0.0..=1.0).contains(&self.goal_bias) {
            return bad("goal_bias", self.goal_bias, "must be in [0, 1]");
        }
        if !(1..=MAX_ITERATIONS).contains(&self.max_iterations) {
            return bad("max_iterations", self.max_iterations as f64, "must be in 1..=100000000");
        }
        if !(1..=MAX_ITERATIONS).contains(&self.max_rollouts) {
            return bad("max_rollouts", self.max_rollouts as f64, "must be in 1..=100000000");
        }
        if !(1..=MAX_NODES).contains(&self.max_nodes) {
            return bad("max_nodes", self.max_nodes as f64, "must be in 1..=100000000");
        }
        if !within(self.time_limit, 0.0, MAX_TIME_LIMIT) {
            return bad("time_limit", self.time_limit, "must be in (0, 604800] s (a week)");
        }
        if self.threads > MAX_THREADS {
            return bad("threads", self.threads as f64, "must be in 0..=256 (0: one per core)");
        }
        if !within(self.position_weight, 0.0, MAX_WEIGHT) {
            return bad("position_weight", self.position_weight, "must be in (0, 1000]");
        }
        if !(self.heading_weight.is_finite() && (0.0..=MAX_WEIGHT).contains(&self.heading_weight)) {
            return bad("heading_weight", self.heading_weight, "must be in [0, 1000]");
        }
        if !(self.dynamic_domain.is_finite() && (0.0..=MAX_DOMAIN).contains(&self.dynamic_domain)) {
            return bad("dynamic_domain", self.dynamic_domain, "must be in [0, 1000000]");
        }
        if self.connect > MAX_CONNECT {
            return bad("connect", self.connect as f64, "must be in 0..=10000");
        }
        if !(self.weight.is_finite() && (1.0..=100.0).contains(&self.weight)) {
            return bad("weight", self.weight, "must be in [1, 100]");
        }
        if !(self.margin.is_finite() && (0.0..=10.0).contains(&self.margin)) {
            return bad("margin", self.margin, "must be in [0, 10] u");
        }
        if !within(self.replan_distance, 0.0, 100.0) {
            return bad("replan_distance", self.replan_distance, "must be in (0, 100] u");
        }
        if !within(self.replan_heading_deg, 0.0, 180.0) {
            return bad("replan_heading_deg", self.replan_heading_deg, "must be in (0, 180] deg");
        }
        if !(1..=MAX_ITERATIONS).contains(&self.max_expansions) {
            return bad("max_expansions", self.max_expansions as f64, "must be in 1..=100000000");
        }
        Ok(())
    }

    /// The moment the time limit ends for a run that starts at `start`.
    pub fn deadline(&self, start: Instant) -> Instant {
        start + Duration::from_secs_f64(self.time_limit)
    }

    /// The limits as a termination condition: `max_iterations`, or `deadline` (see
    /// [`PlannerSettings::deadline`]; a propagator can stop its own work at the same instant),
    /// whichever comes first. Add a cancel flag with [`Termination::or_cancel`].
    pub fn termination(&self, deadline: Instant) -> Termination {
        Termination::iterations(self.max_iterations).or_deadline(deadline)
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
        let cases: [(PlannerSettings, &str); 18] = [
            (PlannerSettings { max_nodes: 0, ..Default::default() }, "max_nodes"),
            (PlannerSettings { dt: 0.0, ..Default::default() }, "dt"),
            (PlannerSettings { dt: f64::NAN, ..Default::default() }, "dt"),
            (PlannerSettings { dt: 1e9, ..Default::default() }, "dt"),
            (PlannerSettings { candidates: 0, ..Default::default() }, "candidates"),
            (PlannerSettings { candidates: 100_000_000, ..Default::default() }, "candidates"),
            (PlannerSettings { guided: 8, ..Default::default() }, "guided"),
            (PlannerSettings { goal_bias: 1.5, ..Default::default() }, "goal_bias"),
            (PlannerSettings { max_iterations: 0, ..Default::default() }, "max_iterations"),
            (PlannerSettings { time_limit: -5.0, ..Default::default() }, "time_limit"),
            (PlannerSettings { time_limit: 1e308, ..Default::default() }, "time_limit"),
            (PlannerSettings { threads: 100_000, ..Default::default() }, "threads"),
            (PlannerSettings { position_weight: 0.0, ..Default::default() }, "position_weight"),
            (PlannerSettings { heading_weight: -1.0, ..Default::default() }, "heading_weight"),
            (PlannerSettings { heading_weight: f64::INFINITY, ..Default::default() }, "heading_weight"),
            (PlannerSettings { dynamic_domain: f64::INFINITY, ..Default::default() }, "dynamic_domain"),
            (PlannerSettings { dynamic_domain: -1.0, ..Default::default() }, "dynamic_domain"),
            (PlannerSettings { connect: 1_000_000, ..Default::default() }, "connect"),
        ];
        // The edges of each range are allowed: more threads than cores, the longest step.
        for ok in [
            PlannerSettings { threads: 256, dt: 60.0, candidates: 65_536, time_limit: 604_800.0, ..Default::default() },
            PlannerSettings { heading_weight: 0.0, dynamic_domain: 0.0, connect: 0, guided: 0, ..Default::default() },
        ] {
            ok.validate().unwrap();
        }
        for (s, name) in cases {
            let e = s.validate().unwrap_err();
            assert_eq!(e.name, name, "{e}");
            assert!(e.to_string().starts_with(&format!("planner setting {name} = ")), "{e}");
            assert!(e.why.starts_with("must be"), "{e}: names the range");
        }
    }
}
