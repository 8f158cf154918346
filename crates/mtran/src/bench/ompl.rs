//! OMPL's benchmark log (the format of `ompl::tools::Benchmark`, which OMPL's
//! `ompl_benchmark_statistics.py` reads into an SQLite database for Planner Arena).

use super::{BenchSpec, RunRecord};
use std::fmt::Write as _;

/// The per-run properties of the log, as `(name with type, value of a record)`: OMPL's own
/// (`time`, `solved`, `status`, `solution length`, `graph states`, ...) and mtran's
/// (`rollouts`, `path steps`, `replay confirmed`, ...).
pub const OMPL_RUN_PROPERTIES: [&str; 12] = [
    "time REAL",
    "solved BOOLEAN",
    "status ENUM",
    "approximate solution BOOLEAN",
    "solution difference REAL",
    "solution length REAL",
    "graph states INTEGER",
    "iterations INTEGER",
    "rollouts INTEGER",
    "path steps INTEGER",
    "replay confirmed BOOLEAN",
    "propagation time REAL",
];

/// OMPL's status enum, in its order: the index is what a run's `status` holds.
const STATUS: [&str; 9] = [
    "unknown status",
    "invalid start",
    "invalid goal",
    "unrecognized goal type",
    "timeout",
    "approximate solution",
    "exact solution",
    "crash",
    // mtran's own, after OMPL's: no progress toward the goal for too long.
    "stuck",
];

fn status_index(status: &str) -> usize {
    match status {
        "invalid_start" => 1,
        "invalid_goal" => 2,
        "timeout" => 4,
        "approximate" => 5,
        "exact" => 6,
        "stuck" => 8,
        _ => 0,
    }
}

/// A real as OMPL's reader wants it: `nan` and `inf` (read as missing) for non-finite values.
fn real(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        "inf".into()
    } else {
        format!("{v}")
    }
}

fn values(r: &RunRecord) -> [String; 12] {
    let b = |v: bool| if v { "1".to_string() } else { "0".to_string() };
    [
        real(r.time),
        b(r.solved),
        status_index(&r.status).to_string(),
        b(r.status == "approximate"),
        real(r.goal_distance),
        real(r.solution_length),
        r.graph_states.to_string(),
        r.iterations.to_string(),
        r.rollouts.to_string(),
        r.path_steps.to_string(),
        b(r.replay_confirmed),
        real(r.propagation_time),
    ]
}

/// The log of one scenario (`name`, whose own time limit is `time_limit` s) of `spec`: the
/// experiment header, then per planner configuration its settings as common properties and
/// one line per run of `records` (of this scenario, in run order). `total_seconds` is the
/// time the sweep took.
pub fn ompl_log(spec: &BenchSpec, name: &str, time_limit: f64, records: &[&RunRecord], total_seconds: f64) -> String {
    let mut o = String::new();
    let host = std::env::var("HOSTNAME")
        .ok()
        .or_else(|| std::fs::read_to_string("/etc/hostname").ok())
        .map(|h| h.trim().replace(char::is_whitespace, "_"))
        .filter(|h| !h.is_empty())
        .unwrap_or_else(|| "localhost".into());
    let _ = writeln!(o, "mtran version {}", env!("CARGO_PKG_VERSION"));
    // OMPL keeps only the last word of the experiment's name.
    let _ = writeln!(o, "Experiment {}_{}", spec.name.replace(char::is_whitespace, "_"), name);
    let _ = writeln!(o, "Running on {host}");
    // When the log was written (the sweep may have run over several invocations).
    let _ = writeln!(o, "Starting at {}", humantime::format_rfc3339_seconds(std::time::SystemTime::now()));
    let _ = writeln!(o, "<<<|");
    let _ = writeln!(o, "mtran sweep {} on scenario {name}", spec.name);
    let or_own = |v: Option<usize>| v.map_or("the scenario's".to_string(), |n| n.to_string());
    let _ = writeln!(
        o,
        "seeds {}..{}; limits per run: time {} s, iterations {}, rollouts {}; {} thread(s) per run",
        spec.seeds.first,
        spec.seeds.first + spec.seeds.count - 1,
        spec.time_limit().unwrap_or(time_limit),
        or_own(spec.count("max_iterations")),
        or_own(spec.count("max_rollouts")),
        spec.threads_per_run
    );
    let _ = writeln!(o, "|>>>");
    let _ = writeln!(o, "{} is the random seed", spec.seeds.first);
    let _ = writeln!(o, "{} seconds per run", spec.time_limit().unwrap_or(time_limit));
    // No memory limit is enforced.
    let _ = writeln!(o, "0 MB per run");
    let _ = writeln!(o, "{} runs per planner", spec.seeds.count);
    let _ = writeln!(o, "{total_seconds} seconds spent to collect the data");
    let _ = writeln!(o, "1 enum type");
    let _ = writeln!(o, "status|{}", STATUS.join("|"));
    let _ = writeln!(o, "{} planners", spec.planners.len());
    for p in &spec.planners {
        let _ = writeln!(o, "control_{}", p.name);
        match &p.planner {
            Some(s) => {
                // Every declared parameter but the run's own (seed, threads), by name.
                let mut common: Vec<(&str, String)> = mtran_rrt::PARAMS
                    .iter()
                    .filter(|p| !matches!(p.name, "seed" | "threads"))
                    .map(|p| {
                        let text = match (p.get)(s) {
                            mtran_rrt::Value::Float(x) => serde_json::Value::from(x).to_string(),
                            v => v.to_string(),
                        };
                        (p.name, text)
                    })
                    .collect();
                common.sort();
                let _ = writeln!(o, "{} common properties", common.len());
                for (k, v) in common {
                    let _ = writeln!(o, "{k} = {v}");
                }
            }
            None => {
                let _ = writeln!(o, "1 common properties");
                let _ = writeln!(o, "settings = the scenario's own");
            }
        }
        let _ = writeln!(o, "{} properties for each run", OMPL_RUN_PROPERTIES.len());
        for prop in OMPL_RUN_PROPERTIES {
            let _ = writeln!(o, "{prop}");
        }
        let runs: Vec<&&RunRecord> = records.iter().filter(|r| r.planner == p.name).collect();
        let _ = writeln!(o, "{} runs", runs.len());
        for r in runs {
            for v in values(r) {
                let _ = write!(o, "{v}; ");
            }
            o.push('\n');
        }
        let _ = writeln!(o, ".");
    }
    o
}
