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

mod params;
mod serde_flat;
pub mod table;

pub use table::{PARAMS, Param, Section, Value, param};

/// Every setting of a planning run, in sections: which planner (`kind`) and the step's
/// duration (`dt`), read by both; the [`Limits`] every planner stops by (`termination`); the
/// RRT's own ([`RrtSettings`]) and the model planner's own ([`ModelSettings`]).
///
/// Each parameter is declared once, in [`table::PARAMS`], with its name, section, default,
/// range and doc: [`PlannerSettings::default`] and [`PlannerSettings::validate`] are made
/// from it, and so are the `plan` command's flags, Python's keyword arguments and a sweep's
/// overrides.
///
/// This is also the `planner` section of a scenario file, written flat
/// (`planner: (kind: Rrt, seed: 1, candidates: 6)`) or in sections
/// (`planner: (termination: (seed: 1), rrt: (candidates: 6))`, as `plan.json` shows it);
/// unknown fields are errors. The defaults are the settings measured best on the shipped
/// M-TRAN problems (`BENCHMARKS.md`); [`PlannerSettings::paper`] gives the paper's planner.
/// Check a value with [`PlannerSettings::validate`] before planning.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct PlannerSettings {
    /// Which planner runs (default: [`PlannerKind::Model`]).
    pub kind: PlannerKind,
    /// Duration each input is held for, s.
    pub dt: f64,
    /// When a run stops, and how it runs.
    pub termination: Limits,
    /// The RRT's own parameters.
    pub rrt: RrtSettings,
    /// The model planner's own parameters.
    pub model: ModelSettings,
}

/// The termination section: the limits every planner stops at, the seed and the threads
/// (docs and ranges in [`table::PARAMS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Limits {
    /// Iteration limit (RRT extensions; model planner executions).
    pub max_iterations: usize,
    /// Physics rollout budget.
    pub max_rollouts: usize,
    /// Limit on the vertices of the tree.
    pub max_nodes: usize,
    /// Wall-time limit, s.
    pub time_limit: f64,
    /// The seed every random choice derives from.
    pub seed: u64,
    /// Worker threads (0: one per core).
    pub threads: usize,
}

/// The RRT's section ([`crate::Rrt`]; docs and ranges in [`table::PARAMS`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RrtSettings {
    /// Candidate inputs tried per extension (`K`).
    pub candidates: usize,
    /// Probability of steering toward the goal.
    pub goal_bias: f64,
    /// Weight of one unit of position in the metric ([`crate::Se2Bounds::position_weight`]).
    pub position_weight: f64,
    /// Weight of the heading embedding ([`crate::Se2Bounds::heading_weight`]).
    pub heading_weight: f64,
    /// Candidates chosen by the learned input model (0: all at random).
    pub guided: usize,
    /// Add every valid candidate to the tree.
    pub keep_all: bool,
    /// Dynamic-domain radius, key units (0: off).
    pub dynamic_domain: f64,
    /// Greedy connect steps per iteration (0: off).
    pub connect: usize,
}

/// The model planner's section ([`crate::model::ModelPlanner`]; docs and ranges in
/// [`table::PARAMS`]). Its fixed constants, and why they are fixed, are in
/// [`crate::model`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ModelSettings {
    /// The weight of weighted A*; 0 derives it from the motion model's steps
    /// ([`crate::model::derived_weight`]).
    pub weight: f64,
    /// Clearance kept from walls on top of each step's spread, u.
    pub margin: f64,
    /// Repair distance, u.
    pub replan_distance: f64,
    /// Repair heading, degrees.
    pub replan_heading_deg: f64,
    /// The most lattice states one search expands.
    pub max_expansions: usize,
    /// Lattice cell across the plane (also the heuristic grid's cell).
    pub cell: f64,
    /// Lattice cell of heading, degrees.
    pub heading_cell_deg: f64,
    /// The share of the goal's tolerances the search aims at (grown where no pose of it
    /// holds the robot: `ModelPlanner`'s aim).
    pub goal_shrink: f64,
    /// What switching input costs on top of the step, in steps.
    pub switch_cost: f64,
    /// Searches in a row that may end short of the goal before heading for a waypoint.
    pub max_unreached: usize,
    /// Discarded steps in a row that do not count toward `max_unreached`.
    pub max_escapes: usize,
    /// The margin a search that ran out short of its target is repeated with (and every
    /// search after one that needed it).
    pub narrow_margin: f64,
    /// Whether the searches toward the goal are priced by the heading-aware grid too.
    pub pose_heuristic: bool,
    /// Whether the heading-aware grid prices each way by how fast the robot's steps move
    /// along it in the robot's own frame (else by its fastest step in any direction).
    pub directional: bool,
    /// Steps back to an earlier executed state, where nothing leads on, per run.
    pub max_backtracks: usize,
    /// How far ahead along the grid's way a waypoint is put.
    pub waypoint_ahead: f64,
    /// How close the robot must come to a waypoint.
    pub waypoint_tolerance: f64,
    /// How far from walls the way to the waypoints keeps.
    pub route_clearance: f64,
    /// Executed steps without progress toward the goal after which a run stops as stuck.
    pub stuck_steps: usize,
    /// Seconds without progress toward the goal after which a run stops as stuck.
    pub stuck_seconds: f64,
    /// Whether, where nothing the model trusts leads on, the walk plans on with the steps
    /// valid in all their samples whatever their spread.
    pub untrusted: bool,
    /// The most physics rollouts one physics search may spend (0: none is run).
    pub physics_rollouts: usize,
    /// The physics search's budget where `physics_rollouts` is 0 and the model trusts few of
    /// its held steps ([`crate::model::UNTRUSTED_HOLD_SHARE`]; 0: none is run there either).
    pub untrusted_physics_rollouts: usize,
    /// Executed steps without progress after which the walk runs a physics search.
    pub physics_after: usize,
    /// Seconds without progress after which the walk runs a physics search.
    pub physics_after_seconds: f64,
    /// The weight of a second walk from the start once the first has reached the goal,
    /// kept where its path is shorter (0, or not below the first walk's weight: none).
    pub improve_weight: f64,
}

impl Default for PlannerSettings {
    /// Every parameter at its declared default ([`table::PARAMS`]).
    fn default() -> Self {
        let mut s = PlannerSettings {
            kind: PlannerKind::Model,
            dt: 0.0,
            termination: Limits {
                max_iterations: 0,
                max_rollouts: 0,
                max_nodes: 0,
                time_limit: 0.0,
                seed: 0,
                threads: 0,
            },
            rrt: RrtSettings {
                candidates: 0,
                goal_bias: 0.0,
                position_weight: 0.0,
                heading_weight: 0.0,
                guided: 0,
                keep_all: false,
                dynamic_domain: 0.0,
                connect: 0,
            },
            model: ModelSettings {
                weight: 0.0,
                margin: 0.0,
                replan_distance: 0.0,
                replan_heading_deg: 0.0,
                max_expansions: 0,
                cell: 0.0,
                heading_cell_deg: 0.0,
                goal_shrink: 0.0,
                switch_cost: 0.0,
                max_unreached: 0,
                max_escapes: 0,
                narrow_margin: 0.0,
                pose_heuristic: false,
                directional: false,
                max_backtracks: 0,
                waypoint_ahead: 0.0,
                waypoint_tolerance: 0.0,
                route_clearance: 0.0,
                stuck_steps: 0,
                stuck_seconds: 0.0,
                untrusted: false,
                physics_rollouts: 0,
                untrusted_physics_rollouts: 0,
                physics_after: 0,
                physics_after_seconds: 0.0,
                improve_weight: 0.0,
            },
        };
        for p in PARAMS {
            (p.set)(&mut s, p.default.value());
        }
        s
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
    pub why: String,
}

impl PlannerSettings {
    /// The paper's planner: goal bias 0.05, every candidate at random, only the candidate
    /// nearest the target kept, no dynamic domain, no connect; the other settings as the
    /// defaults.
    pub fn paper() -> Self {
        let d = Self::default();
        Self {
            kind: PlannerKind::Rrt,
            rrt: RrtSettings { goal_bias: 0.05, guided: 0, keep_all: false, dynamic_domain: 0.0, connect: 0, ..d.rrt },
            ..d
        }
    }

    /// Checks every setting against its declared range ([`table::PARAMS`]), then the one
    /// rule between two settings (`guided` below `candidates`, one candidate is always
    /// random); the first one outside is the error, naming the setting, its value and the
    /// range.
    pub fn validate(&self) -> Result<(), SettingError> {
        for p in PARAMS {
            let v = (p.get)(self);
            if !p.accepts(v) {
                let value = match v {
                    Value::Int(n) => n as f64,
                    Value::Float(x) => x,
                    _ => f64::NAN,
                };
                return Err(SettingError { name: p.name, value, why: p.range_text() });
            }
        }
        if self.rrt.guided > 0 && self.rrt.guided >= self.rrt.candidates {
            let why = "must be 0 or less than candidates (one is always random)".to_string();
            return Err(SettingError { name: "guided", value: self.rrt.guided as f64, why });
        }
        Ok(())
    }

    /// The value of the parameter called `name`, if there is one.
    pub fn get(&self, name: &str) -> Option<Value> {
        param(name).map(|p| (p.get)(self))
    }

    /// Sets the parameter called `name` to `value` (not yet checked against its range: see
    /// [`PlannerSettings::validate`]); an error names an unknown parameter or a value of
    /// the wrong type.
    pub fn set(&mut self, name: &str, value: Value) -> Result<(), String> {
        let p = param(name).ok_or_else(|| format!("no planner setting is called {name:?}"))?;
        let fits = matches!(
            (p.ty, value),
            (table::Type::Int, Value::Int(_))
                | (table::Type::Float, Value::Float(_) | Value::Int(_))
                | (table::Type::Bool, Value::Bool(_))
                | (table::Type::Kind, Value::Kind(_))
        );
        if !fits {
            return Err(format!("planner setting {name} takes a value of type {:?}, not {value}", p.ty));
        }
        (p.set)(self, value);
        Ok(())
    }

    /// The moment the time limit ends for a run that starts at `start`.
    pub fn deadline(&self, start: Instant) -> Instant {
        start + Duration::from_secs_f64(self.termination.time_limit)
    }

    /// The limits as a termination condition: `max_iterations`, or `deadline` (see
    /// [`PlannerSettings::deadline`]; a propagator can stop its own work at the same instant),
    /// whichever comes first. Add a cancel flag with [`Termination::or_cancel`].
    pub fn termination(&self, deadline: Instant) -> Termination {
        Termination::iterations(self.termination.max_iterations).or_deadline(deadline)
    }

    /// The number of worker threads: `threads`, or one per core when it is 0.
    pub fn worker_threads(&self) -> usize {
        match self.termination.threads {
            0 => std::thread::available_parallelism().map_or(1, |n| n.get()),
            n => n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::table::{Range, Type};
    use super::*;

    /// A value just outside `r` (below its lowest, or above its highest when the lowest is
    /// the type's own).
    fn outside(p: &Param, r: Range) -> Vec<Value> {
        let mut out = Vec::new();
        let below = if r.min_open { r.min } else { r.min - if p.ty == Type::Int { 1.0 } else { 1e-9 } };
        let above =
            if r.max_open { r.max } else { r.max + if p.ty == Type::Int { 1.0 } else { 1e-6 * r.max.max(1.0) } };
        for x in [below, above] {
            match p.ty {
                Type::Int if x >= 0.0 && x < u64::MAX as f64 => out.push(Value::Int(x as u64)),
                Type::Float => out.push(Value::Float(x)),
                _ => {}
            }
        }
        if p.ty == Type::Float {
            out.push(Value::Float(f64::NAN));
        }
        out
    }

    #[test]
    fn defaults_and_the_paper_are_valid_and_each_declared_range_is_checked() {
        PlannerSettings::default().validate().unwrap();
        PlannerSettings::paper().validate().unwrap();
        for p in PARAMS {
            let d = PlannerSettings::default();
            assert_eq!((p.get)(&d), p.default.value(), "{}: the default is the declared one", p.name);
            let Some(r) = p.range else { continue };
            for v in outside(p, r) {
                let mut s = d;
                s.set(p.name, v).unwrap();
                let e = s.validate().unwrap_err();
                assert_eq!(e.name, p.name, "{e}");
                assert_eq!(e.why, p.range_text(), "{e}: names the declared range");
                assert!(e.to_string().starts_with(&format!("planner setting {} = ", p.name)), "{e}");
            }
        }
        // The edges of each range are allowed: more threads than cores, the longest step.
        let mut edge = PlannerSettings::default();
        for (name, v) in [("threads", Value::Int(256)), ("dt", Value::Float(60.0)), ("candidates", Value::Int(65_536))]
        {
            edge.set(name, v).unwrap();
        }
        edge.validate().unwrap();
        let mut guided = PlannerSettings::default();
        guided.rrt.guided = guided.rrt.candidates;
        assert_eq!(guided.validate().unwrap_err().name, "guided");
    }

    #[test]
    fn every_field_of_every_section_is_declared_once() {
        let json = leaf_fields(&PlannerSettings::default());
        let mut names: Vec<&str> = PARAMS.iter().map(|p| p.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), PARAMS.len(), "no name declared twice");
        assert_eq!(json, PARAMS.len(), "as many fields as declared parameters");
    }

    /// The number of leaf fields the settings serialise to.
    fn leaf_fields(s: &PlannerSettings) -> usize {
        struct Count(usize);
        impl std::fmt::Write for Count {
            fn write_str(&mut self, t: &str) -> std::fmt::Result {
                self.0 += t.matches(':').count();
                Ok(())
            }
        }
        // Debug output has one `name: value` per field and one per section.
        let mut c = Count(0);
        std::fmt::write(&mut c, format_args!("{s:?}")).unwrap();
        c.0 - 3
    }
}
