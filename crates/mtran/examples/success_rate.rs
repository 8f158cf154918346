//! Success rate and wall time of the RRT on a scenario over several seeds.
//!
//! ```text
//! cargo run --release -p mtran --example success_rate -- SCENARIO [--seeds 10] [--time-limit 120]
//!     [--candidates K] [--guided G] [--keep-all true|false] [--dynamic-domain R] [--connect N]
//!     [--goal-bias P] [--heading-weight W] [--first-seed 1] [--threads 2]
//! ```
//! Plans the scenario once per seed (1..=N by default) with the given limits (overriding the
//! scenario's planner settings where given) and prints one line per run and a summary: how many runs were
//! solved (exact, and the replay confirmed it), the median wall time (unsolved runs count as
//! taking longer than the limit), and how the time splits between rollouts and the rest.

use clap::Parser;
use mtran::{Overrides, Scenario, Start, System};

/// Command-line arguments.
#[derive(Parser)]
struct Args {
    /// The scenario file.
    scenario: std::path::PathBuf,
    /// Number of seeds (1..=N).
    #[arg(long, default_value_t = 10)]
    seeds: u64,
    /// Wall-time limit per run, s.
    #[arg(long, default_value_t = 120.0)]
    time_limit: f64,
    /// Candidates per extension.
    #[arg(long)]
    candidates: Option<usize>,
    /// Candidates chosen by the learned input model.
    #[arg(long)]
    guided: Option<usize>,
    /// Add every valid candidate to the tree.
    #[arg(long)]
    keep_all: Option<bool>,
    /// Dynamic-domain radius, u.
    #[arg(long)]
    dynamic_domain: Option<f64>,
    /// Connect steps.
    #[arg(long)]
    connect: Option<usize>,
    /// Goal bias.
    #[arg(long)]
    goal_bias: Option<f64>,
    /// Heading weight of the metric.
    #[arg(long)]
    heading_weight: Option<f64>,
    /// The first seed: runs use seeds FIRST..FIRST+N.
    #[arg(long, default_value_t = 1)]
    first_seed: u64,
    /// Threads.
    #[arg(long, default_value_t = 2)]
    threads: usize,
}

/// Overrides a scenario setting when the option was given.
fn set<T>(setting: &mut T, option: Option<T>) {
    if let Some(v) = option {
        *setting = v;
    }
}

fn main() {
    let args = Args::parse();
    let mut scenario = Scenario::load(&args.scenario).unwrap_or_else(|e| panic!("{e}"));
    let p = &mut scenario.planner;
    // This measures the RRT (the model planner has its own benchmark, `model_bench`).
    p.kind = mtran::mtran_rrt::PlannerKind::Rrt;
    set(&mut p.rrt.candidates, args.candidates);
    set(&mut p.rrt.guided, args.guided);
    set(&mut p.rrt.keep_all, args.keep_all);
    set(&mut p.rrt.dynamic_domain, args.dynamic_domain);
    set(&mut p.rrt.connect, args.connect);
    set(&mut p.rrt.goal_bias, args.goal_bias);
    set(&mut p.rrt.heading_weight, args.heading_weight);
    let p = scenario.planner;
    println!(
        "{}: K = {}, guided {}, keep all {}, dynamic domain {}, connect {}, goal bias {}, weights {} / {}, limit {} s, {} threads",
        scenario.name,
        p.rrt.candidates,
        p.rrt.guided,
        p.rrt.keep_all,
        p.rrt.dynamic_domain,
        p.rrt.connect,
        p.rrt.goal_bias,
        p.rrt.position_weight,
        p.rrt.heading_weight,
        args.time_limit,
        args.threads
    );
    let system = System::new(scenario).unwrap_or_else(|e| panic!("{e}"));
    let start = system.start(Start::Scenario).unwrap_or_else(|e| panic!("{e}"));
    let (mut solved, mut times, mut physics, mut total) = (0, Vec::new(), 0.0, 0.0);
    for seed in args.first_seed..args.first_seed + args.seeds {
        // No iteration limit but the highest allowed: the time limit ends a run.
        let overrides = Overrides::default()
            .with("seed", seed)
            .and_then(|o| o.with("threads", args.threads))
            .and_then(|o| o.with("time_limit", args.time_limit))
            .and_then(|o| o.with("max_iterations", 100_000_000))
            .unwrap_or_else(|e| panic!("{e}"));
        let mut best = f64::INFINITY;
        let run =
            system.run(start.clone(), &overrides, &mut |pr| best = pr.best_distance).unwrap_or_else(|e| panic!("{e}"));
        let ok = run.solved();
        solved += usize::from(ok);
        let wall = run.solution.elapsed.as_secs_f64();
        times.push(if ok { wall } else { f64::INFINITY });
        physics += run.solution.propagation_time.as_secs_f64();
        total += wall;
        let under = run.steps_under_overhead(&system);
        let under = if under.is_empty() {
            String::new()
        } else {
            format!("  under overhead: {} steps, {} flat", under.len(), under.iter().filter(|u| u.flat).count())
        };
        println!(
            "seed {seed:3}: {:12} {:6.1} s  iterations {:5}  nodes {:5}  best distance {:6.2}  path {} steps{under}",
            run.solution.status.name(),
            wall,
            run.solution.iterations,
            run.data.vertices.len(),
            best,
            run.path_inputs().len()
        );
    }
    times.sort_by(f64::total_cmp);
    let n = times.len();
    let median = if n % 2 == 1 { times[n / 2] } else { (times[n / 2 - 1] + times[n / 2]) / 2.0 };
    let median = if median.is_finite() { format!("{median:.1} s") } else { format!("> {} s", args.time_limit) };
    println!(
        "solved {solved}/{n}; median wall time {median}; {:.0}% of the time in rollouts",
        100.0 * physics / total.max(1e-9)
    );
}
