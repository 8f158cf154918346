//! `plan.json` (status, seed, settings, the path, counts, timings, replay) and `tree.json`
//! (vertex poses and edges with their inputs).

use super::PlanRun;
use crate::system::System;
use mtran_rrt::PlannerStatus;

impl PlanRun {
    /// The content of `plan.json`.
    pub fn plan_json(&self, system: &System) -> serde_json::Value {
        let steps: Vec<_> = self
            .solution
            .path
            .iter()
            .skip(1)
            .map(|&v| {
                let vx = &self.data.vertices[v];
                serde_json::json!({
                    "input_index": vx.input,
                    "params": vx.input.map(|i| system.inputs[i]),
                    "pose": [vx.state.pose.x, vx.state.pose.y, vx.state.pose.theta_deg],
                })
            })
            .collect();
        let s = &self.solution;
        let n_steps = self.path_inputs().len();
        serde_json::json!({
            "scenario": system.scenario.name,
            "status": s.status.name(),
            "goal_distance": match s.status {
                PlannerStatus::Approximate { distance } | PlannerStatus::Stuck { distance } => Some(distance),
                _ => None,
            },
            "reason": s.reason,
            "seed": self.seed,
            "settings": self.settings,
            "start": [self.start.pose.x, self.start.pose.y, self.start.pose.theta_deg],
            "path": steps,
            "counts": self.counts_json(),
            "discarded": self.discarded_json(),
            "timings": {"wall_seconds": self.wall_seconds, "planning_seconds": s.elapsed.as_secs_f64(),
                        "propagation_seconds": s.propagation_time.as_secs_f64(),
                        "path_sim_seconds": n_steps as f64 * system.scenario.planner.dt},
            "replay": self.replay,
            "under_overhead": self.steps_under_overhead(system),
        })
    }

    /// The `counts` of `plan.json`: iterations, nodes, physics rollouts made to plan (the
    /// replay and a model build not counted), trapped extensions; for the model planner also
    /// searches, repairs, lattice expansions, model edges tried, discarded steps, primitives
    /// and waypoints headed for.
    pub fn counts_json(&self) -> serde_json::Value {
        let s = &self.solution;
        let mut c = serde_json::json!({"iterations": s.iterations, "nodes": self.data.vertices.len(), "rollouts": s.rollouts, "trapped": s.trapped});
        if let Some(obj) = c.as_object_mut() {
            for (name, v) in &self.data.counts {
                obj.insert(name.clone(), (*v).into());
            }
        }
        c
    }

    /// The steps executed and refused (the model planner's), each with where it started,
    /// its input and why physics refused it (`touched obstacle 2`, `left the bounds`,
    /// `tipped over`, `the physics blew up`).
    pub fn discarded_json(&self) -> serde_json::Value {
        let d = &self.data;
        serde_json::Value::Array(
            d.discarded
                .iter()
                .map(|x| {
                    let p = d.vertices[x.from].state.pose;
                    serde_json::json!({"from": [p.x, p.y, p.theta_deg], "input_index": x.input, "reason": x.reason})
                })
                .collect(),
        )
    }

    /// The content of `tree.json`: vertex poses `[X, Y, Theta]` and edges with their inputs.
    pub fn tree_json(&self) -> serde_json::Value {
        let d = &self.data;
        serde_json::json!({
            "vertices": d.vertices.iter().map(|v| [v.state.pose.x, v.state.pose.y, v.state.pose.theta_deg]).collect::<Vec<_>>(),
            "edges": d.edges().map(|(p, c, i)| serde_json::json!({"parent": p, "child": c, "input": i})).collect::<Vec<_>>(),
        })
    }
}
