//! The model planner's benchmark: every shipped scenario over ten seeds with the one default
//! setting, and beside it the planner shipped before it (the RRT with its tuned settings) on
//! fig11 and fig12, on the same machine in the same run.
//!
//! ```text
//! cargo run --release -p mtran-benches --bin model_bench -- [--seeds 10] [--baseline-seeds 5]
//!     [--baseline-limit 120] [--time-limit 120] [--only NAME,NAME] [--csv FILE]
//! ```
//! Prints one line per run, then per scenario: runs solved (exact and confirmed by the
//! replay), the median of physics rollouts per path step, of path steps and of wall time
//! (the model load and the replay inside every timing); then, for fig11 and fig12, the wall
//! time ratio of the baseline to the model planner (a baseline run that fails counts as its
//! limit) and the ratio of their path lengths; and whether the model planner's paths are the
//! same for 1, 2 and 8 threads. The runs go to `--csv` as well.

use clap::Parser;
use mtran::mtran_rrt::PlannerKind;
use mtran::{Overrides, PlanRun, Scenario, Start, System};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Command-line arguments.
#[derive(Parser)]
struct Args {
    /// Seeds of the model planner per scenario (1..=N).
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// Seeds of the baseline per scenario (1..=N); 0 skips it.
    #[arg(long, default_value_t = 5)]
    baseline_seeds: u64,
    /// Wall-time limit of a baseline run, s.
    #[arg(long, default_value_t = 120.0)]
    baseline_limit: f64,
    /// Wall-time limit of a model-planner run, s.
    #[arg(long, default_value_t = 120.0)]
    time_limit: f64,
    /// Only these scenarios (file stems, comma-separated).
    #[arg(long)]
    only: Option<String>,
    /// Where the runs are written as CSV.
    #[arg(long, default_value = "out/model_bench.csv")]
    csv: PathBuf,
    /// The input set the model planner plans with instead of each scenario's (`table1`,
    /// `evolved`, `table1_evolved` or a file), for a comparison with the baseline on the
    /// same set (the baseline files name Table I).
    #[arg(long, value_name = "NAME|FILE")]
    inputs: Option<String>,
    /// Skip the check that 1, 2 and 8 threads give the same paths.
    #[arg(long)]
    no_thread_check: bool,
}

/// The shipped scenarios it runs (file stems under `scenarios/`).
const SCENARIOS: [&str; 8] = [
    "fig11_obstacle_front",
    "fig12_under_obstacle",
    "open_field",
    "wall_offset",
    "slalom",
    "gap",
    "tunnel",
    "turn_beside",
];

/// One run's figures.
#[derive(Clone, Debug)]
struct Run {
    /// The scenario's name (`_rrt` appended for a baseline file).
    scenario: String,
    /// `model` or `rrt`.
    planner: &'static str,
    /// The planner's seed.
    seed: u64,
    /// Solved exactly and confirmed by the replay.
    solved: bool,
    /// The planner's status (`exact`, `approximate`, `stuck`, ...).
    status: &'static str,
    /// Physics rollouts while planning.
    rollouts: usize,
    /// Steps of the path.
    steps: usize,
    /// Wall time, s: the model load, the planning and the replay.
    seconds: f64,
    /// The model planner's searches repeated from a state that left the plan (0 for the RRT).
    repairs: usize,
    /// The model planner's waypoints headed for after searches ran out (0 for the RRT).
    waypoints: usize,
    /// The model planner's executed steps discarded as invalid in physics (0 for the RRT).
    discarded: usize,
    /// The replay's distance from the goal.
    goal_distance: f64,
    /// The path's inputs, for the check that thread counts agree.
    path: Vec<usize>,
}

/// Plans the scenario file at `path` once with this seed, wall-time limit and thread count.
fn run(path: &Path, seed: u64, limit: f64, threads: Option<usize>, inputs: Option<&str>) -> Run {
    let mut scenario = Scenario::load(path).expect("a shipped scenario");
    if let Some(i) = inputs {
        scenario.inputs = Some(mtran::scenario::InputSource::from_arg(i));
    }
    let name = scenario.name.clone();
    let system = System::new(scenario).expect("a valid scenario");
    let mut overrides = Overrides::default().with("seed", seed).unwrap().with("time_limit", limit).unwrap();
    if let Some(t) = threads {
        overrides.set("threads", t).unwrap();
    }
    let t0 = std::time::Instant::now();
    let settings = system.settings(&overrides).expect("valid settings");
    let start = system.start(Start::Seeded(&settings)).expect("a valid start");
    let r = system.run(start, &overrides, &mut |_| {}).expect("plans");
    let seconds = t0.elapsed().as_secs_f64();
    let fp = r.replay.final_pose;
    let (goal_distance, _) = system.goal.errors(fp[0], fp[1], fp[2]);
    Run {
        scenario: name,
        planner: if settings.kind == PlannerKind::Model { "model" } else { "rrt" },
        seed,
        solved: r.solved(),
        status: r.solution.status.name(),
        rollouts: r.solution.rollouts,
        steps: r.path_inputs().len(),
        seconds,
        repairs: count(&r, "repairs"),
        waypoints: count(&r, "waypoints"),
        discarded: count(&r, "discarded"),
        goal_distance,
        path: r.path_inputs(),
    }
}

/// The planner's own count `name` of the run (`PlannerData::counts`; 0 if it reports none,
/// as the RRT).
fn count(r: &PlanRun, name: &str) -> usize {
    r.data.counts.iter().find(|(n, _)| n == name).map_or(0, |&(_, v)| v)
}

/// The median of `v` (NaN when empty).
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 { v[n / 2] } else { (v[n / 2 - 1] + v[n / 2]) / 2.0 }
}

/// Prints one run's line.
fn print_run(r: &Run) {
    println!(
        "{:22} {:5} seed {:2}: {:8} {:4} rollouts {:3} steps ({:.2}x) {:6.1} s  repairs {:2} waypoints {:2} discarded {:2} goal distance {:.2}",
        r.scenario,
        r.planner,
        r.seed,
        if r.solved { "solved" } else { r.status },
        r.rollouts,
        r.steps,
        r.rollouts as f64 / r.steps.max(1) as f64,
        r.seconds,
        r.repairs,
        r.waypoints,
        r.discarded,
        r.goal_distance
    );
}

/// Prints a scenario's table row for these runs of one planner; returns the medians of
/// wall time (an unsolved run counting as `limit`) and of path steps.
fn summary(name: &str, runs: &[&Run], limit: f64) -> (f64, f64) {
    let solved: Vec<&&Run> = runs.iter().filter(|r| r.solved).collect();
    let ratio = median(solved.iter().map(|r| r.rollouts as f64 / r.steps.max(1) as f64).collect());
    let steps = median(solved.iter().map(|r| r.steps as f64).collect());
    // An unsolved run counts as taking its limit.
    let time = median(runs.iter().map(|r| if r.solved { r.seconds } else { r.seconds.max(limit) }).collect());
    println!(
        "| {name} | {} | {}/{} | {ratio:.2} | {steps:.0} | {time:.1} |",
        runs.first().map_or("", |r| r.planner),
        solved.len(),
        runs.len()
    );
    (time, steps)
}

/// Prints, for fig11 and fig12, the wall-time ratio of the baseline to the model planner on
/// the same seeds and the ratio of their path steps (`medians`: per scenario and planner, the
/// medians of wall time and path steps).
fn print_ratios(
    chosen: &[&str],
    runs: &[Run],
    medians: &std::collections::HashMap<(String, &'static str), (f64, f64)>,
    args: &Args,
) {
    println!();
    for name in chosen.iter().filter(|n| n.starts_with("fig1")) {
        let (Some(m), Some(b)) = (medians.get(&(name.to_string(), "model")), medians.get(&(name.to_string(), "rrt")))
        else {
            continue;
        };
        // Same seeds for both: the model planner's first `baseline_seeds` runs.
        let same: Vec<&Run> = runs
            .iter()
            .filter(|r| r.planner == "model" && r.scenario == *name && r.seed <= args.baseline_seeds)
            .collect();
        let (mt, _) = summary(&format!("{name} (seeds 1-{})", args.baseline_seeds), &same, args.time_limit);
        println!(
            "{name}: wall time ratio baseline / model {:.1}x (medians {:.1} s / {:.1} s, seeds 1-{}); path steps model / baseline {:.2} ({:.0} / {:.0})",
            b.0 / mt,
            b.0,
            mt,
            args.baseline_seeds,
            m.1 / b.1,
            m.1,
            b.1
        );
    }
}

/// Runs the benchmark (see the crate's doc).
fn main() {
    let args = Args::parse();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let only: Option<Vec<String>> = args.only.as_ref().map(|s| s.split(',').map(str::to_string).collect());
    let chosen: Vec<&str> =
        SCENARIOS.iter().copied().filter(|s| only.as_ref().is_none_or(|o| o.iter().any(|x| x == s))).collect();
    let mut runs: Vec<Run> = Vec::new();
    let t0 = std::time::Instant::now();
    for name in &chosen {
        let path = root.join("scenarios").join(format!("{name}.ron"));
        for seed in 1..=args.seeds {
            let r = run(&path, seed, args.time_limit, None, args.inputs.as_deref());
            print_run(&r);
            runs.push(r);
        }
    }
    let model_seconds = t0.elapsed().as_secs_f64();
    let t1 = std::time::Instant::now();
    for name in chosen.iter().filter(|n| n.starts_with("fig1")) {
        let path = root.join("benches/baseline").join(format!("{name}_rrt.ron"));
        for seed in 1..=args.baseline_seeds {
            let r = run(&path, seed, args.baseline_limit, None, None);
            print_run(&r);
            runs.push(r);
        }
    }
    let baseline_seconds = t1.elapsed().as_secs_f64();
    println!();
    println!("| scenario | planner | solved | rollouts per step | path steps | wall time, s (median) |");
    println!("|---|---|---|---|---|---|");
    let mut medians = std::collections::HashMap::new();
    for name in &chosen {
        for planner in ["model", "rrt"] {
            let these: Vec<&Run> =
                runs.iter().filter(|r| r.planner == planner && r.scenario.trim_end_matches("_rrt") == *name).collect();
            if !these.is_empty() {
                let limit = if planner == "rrt" { args.baseline_limit } else { args.time_limit };
                medians.insert((name.to_string(), planner), summary(name, &these, limit));
            }
        }
    }
    print_ratios(&chosen, &runs, &medians, &args);
    println!("model planner runs: {model_seconds:.0} s; baseline runs: {baseline_seconds:.0} s");
    if !args.no_thread_check {
        let path = root.join("scenarios/fig11_obstacle_front.ron");
        let paths: Vec<Vec<usize>> =
            [1, 2, 8].iter().map(|&t| run(&path, 3, args.time_limit, Some(t), args.inputs.as_deref()).path).collect();
        println!(
            "fig11 seed 3 with 1, 2 and 8 threads: {}",
            if paths.windows(2).all(|w| w[0] == w[1]) { "identical paths" } else { "PATHS DIFFER" }
        );
    }
    if let Some(dir) = args.csv.parent() {
        let _ = std::fs::create_dir_all(dir);
    }
    let mut f = std::fs::File::create(&args.csv).expect("csv");
    writeln!(f, "scenario,planner,seed,solved,status,rollouts,steps,seconds,repairs,waypoints,discarded,goal_distance")
        .unwrap();
    for r in &runs {
        writeln!(
            f,
            "{},{},{},{},{},{},{},{:.3},{},{},{},{:.3}",
            r.scenario,
            r.planner,
            r.seed,
            r.solved,
            r.status,
            r.rollouts,
            r.steps,
            r.seconds,
            r.repairs,
            r.waypoints,
            r.discarded,
            r.goal_distance
        )
        .unwrap();
    }
    println!("runs written to {}", args.csv.display());
}
