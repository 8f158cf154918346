//! The sweep's tidy CSV (one row per run) and its Markdown summary (per scenario and planner:
//! success rate, median and quartiles of time, rollouts and path steps).

use super::{BenchSpec, RunRecord};
use std::fmt::Write as _;

/// The CSV columns, in order.
const COLUMNS: &str = "scenario,planner,seed,solved,status,stop,goal_distance,time,wall_time,propagation_time,iterations,rollouts,graph_states,path_steps,solution_length,replay_confirmed,reconfigurations,bond_changes";

/// `runs.csv`: a header and one row per record.
pub fn csv(records: &[&RunRecord]) -> String {
    let mut o = String::from(COLUMNS);
    o.push('\n');
    for r in records {
        let _ = writeln!(
            o,
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
            r.scenario,
            r.planner,
            r.seed,
            r.solved,
            r.status,
            r.stop.as_deref().unwrap_or(""),
            r.goal_distance,
            r.time,
            r.wall_time,
            r.propagation_time,
            r.iterations,
            r.rollouts,
            r.graph_states,
            r.path_steps,
            r.solution_length,
            r.replay_confirmed,
            r.reconfigurations,
            r.bond_changes
        );
    }
    o
}

/// The `q` quantile (linear between order statistics) of `v`, `None` if empty.
fn quantile(v: &[f64], q: f64) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let pos = q * (s.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    Some(s[lo] + (s[hi] - s[lo]) * (pos - lo as f64))
}

/// "median (q1-q3)" of `v`, or "-".
fn spread(v: &[f64], digits: usize) -> String {
    match (quantile(v, 0.5), quantile(v, 0.25), quantile(v, 0.75)) {
        (Some(m), Some(a), Some(b)) => format!("{m:.digits$} ({a:.digits$}-{b:.digits$})"),
        _ => "-".into(),
    }
}

/// `summary.md`: per scenario and planner the success rate over the runs, and the median and
/// quartiles of planning time, rollouts and path steps over the solved runs.
pub fn summary_markdown(spec: &BenchSpec, records: &[&RunRecord]) -> String {
    let mut o = String::new();
    let _ = writeln!(o, "## Sweep `{}`\n", spec.name);
    let _ = writeln!(
        o,
        "Seeds {}..{}; per run: time limit {}, iteration limit {}, rollout budget {}, {} thread(s). \
         Time, rollouts and path steps: median (quartiles) over the solved runs; goal distance: \
         median (quartiles) of where the unsolved runs ended, u.\n",
        spec.seeds.first,
        spec.seeds.first + spec.seeds.count - 1,
        spec.time_limit().map_or("the scenario's".into(), |t| format!("{t} s")),
        spec.count("max_iterations").map_or("the scenario's".into(), |t| t.to_string()),
        spec.count("max_rollouts").map_or("the scenario's".into(), |t| t.to_string()),
        spec.threads_per_run
    );
    let _ =
        writeln!(o, "| scenario | planner | solved | time (s) | rollouts | path steps | goal distance, unsolved (u) |");
    let _ = writeln!(o, "|---|---|---|---|---|---|---|");
    let mut pairs: Vec<(&str, &str)> = Vec::new();
    for r in records {
        if !pairs.contains(&(r.scenario.as_str(), r.planner.as_str())) {
            pairs.push((&r.scenario, &r.planner));
        }
    }
    for (scenario, planner) in pairs {
        let runs: Vec<&&RunRecord> =
            records.iter().filter(|r| r.scenario == scenario && r.planner == planner).collect();
        let solved: Vec<&&RunRecord> = runs.iter().copied().filter(|r| r.solved).collect();
        let col = |f: fn(&RunRecord) -> f64| solved.iter().map(|r| f(r)).collect::<Vec<f64>>();
        let missed: Vec<f64> = runs.iter().filter(|r| !r.solved).map(|r| r.goal_distance).collect();
        let _ = writeln!(
            o,
            "| {scenario} | {planner} | {}/{} | {} | {} | {} | {} |",
            solved.len(),
            runs.len(),
            spread(&col(|r| r.time), 1),
            spread(&col(|r| r.rollouts as f64), 0),
            spread(&col(|r| r.path_steps as f64), 0),
            spread(&missed, 1)
        );
    }
    o
}

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn quantiles_interpolate_between_order_statistics() {
        let v = [4.0, 1.0, 3.0, 2.0];
        assert_eq!(quantile(&v, 0.5), Some(2.5));
        assert_eq!(quantile(&v, 0.25), Some(1.75));
        assert_eq!(quantile(&v, 1.0), Some(4.0));
        assert_eq!(quantile(&[], 0.5), None);
    }
}
