//! The planning fuzz for as long as asked: generated problems of every family planned with
//! random settings within their ranges, every run checked (limits held, counts adding up, an
//! exact plan replaying to the goal touching nothing; `tests/common/plan_fuzz.rs`). A failed
//! check is caught, printed with its seed and case number, and counted.
//!
//! ```text
//! cargo run --release -p mtran --example plan_fuzz -- [--seconds 600] [--seed 1]
//!     [--max-iterations 200] [--time-limit 60]
//! ```
//! Exit code 1 if any case failed.

#[path = "../tests/common/plan_fuzz.rs"]
mod plan_fuzz;

use clap::Parser;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::process::ExitCode;
use std::time::Instant;

/// Fuzz the planner on generated problems for a while.
#[derive(Parser, Debug)]
struct Args {
    /// How long to run, s.
    #[arg(long, default_value_t = 600.0)]
    seconds: f64,
    /// The seed of the cases.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Executions (RRT: a third of them as iterations) per case.
    #[arg(long, default_value_t = 200)]
    max_iterations: usize,
    /// Time limit per case, s.
    #[arg(long, default_value_t = 60.0)]
    time_limit: f64,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let t0 = Instant::now();
    let (mut failed, mut by_status, mut solved, mut slowest) = (0, BTreeMap::new(), 0, 0.0f64);
    let mut i = 0;
    while t0.elapsed().as_secs_f64() < args.seconds {
        match catch_unwind(AssertUnwindSafe(|| plan_fuzz::case(args.seed, i, args.max_iterations, args.time_limit))) {
            Ok(c) => {
                *by_status.entry(c.status).or_insert(0) += 1;
                solved += usize::from(c.solved);
                slowest = slowest.max(c.seconds);
                println!("case {i}: {} {} ({:.1} s) {:?}", c.name, c.status, c.seconds, c.settings);
            }
            Err(_) => {
                failed += 1;
                println!("case {i} (seed {}): FAILED", args.seed);
            }
        }
        i += 1;
    }
    println!(
        "{i} cases in {:.0} s: {failed} failed, {solved} solved, by status {by_status:?}, slowest {slowest:.1} s",
        t0.elapsed().as_secs_f64()
    );
    if failed > 0 { ExitCode::FAILURE } else { ExitCode::SUCCESS }
}
