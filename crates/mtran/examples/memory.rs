//! Memory per tree node: plans a scenario for a number of iterations and reports the growth
//! of the resident set over the tree's vertices, beside the size of their states.
//!
//! ```text
//! cargo run --release -p mtran --example memory -- [SCENARIO] [--iterations 30] [--seed 8]
//! ```
//! (Linux: reads `/proc/self/statm`.)

use clap::Parser;
use mtran::{Overrides, Scenario, Start, System};
use std::path::PathBuf;

/// Measure the memory a planning tree takes per node.
#[derive(Parser, Debug)]
struct Args {
    /// The scenario.
    #[arg(default_value = "scenarios/fig11_obstacle_front.ron")]
    scenario: PathBuf,
    /// Iterations to plan.
    #[arg(long, default_value_t = 30)]
    iterations: usize,
    /// Seed.
    #[arg(long, default_value_t = 8)]
    seed: u64,
}

/// The resident set, bytes.
fn rss() -> usize {
    let statm = std::fs::read_to_string("/proc/self/statm").expect("Linux /proc");
    let pages: usize = statm.split_whitespace().nth(1).and_then(|v| v.parse().ok()).expect("statm");
    pages * 4096
}

fn main() {
    let args = Args::parse();
    let system =
        System::new(Scenario::load(&args.scenario).unwrap_or_else(|e| panic!("{e}"))).unwrap_or_else(|e| panic!("{e}"));
    let start = system.start(Start::Scenario).unwrap_or_else(|e| panic!("{e}"));
    let overrides = Overrides::default()
        .with("seed", args.seed)
        .and_then(|o| o.with("max_iterations", args.iterations))
        .and_then(|o| o.with("threads", 2))
        .unwrap_or_else(|e| panic!("{e}"));
    // Warm up: the thread pool, the allocator's arenas, one rollout per thread.
    let _ = system.plan(start.clone(), &overrides.clone().with("max_iterations", 1).unwrap(), &mut |_| {});
    let before = rss();
    let (solution, data) = system.plan(start, &overrides, &mut |_| {}).unwrap_or_else(|e| panic!("{e}"));
    let after = rss();
    let n = data.vertices.len();
    let state_bytes: usize = data.vertices.iter().map(|v| v.state.state.approx_bytes()).sum();
    let vertex = std::mem::size_of_val(&data.vertices[0]);
    println!(
        "{}: {} iterations, {n} nodes, {} rollouts; resident set grew {:.1} MB = {:.0} bytes per node \
         (states {:.0} bytes per node, a vertex {vertex} bytes inline)",
        system.scenario.name,
        solution.iterations,
        solution.rollouts,
        (after.saturating_sub(before)) as f64 / 1e6,
        after.saturating_sub(before) as f64 / n as f64,
        state_bytes as f64 / n as f64,
    );
}
