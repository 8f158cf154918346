//! A long-running fuzzer on stable Rust for the entry points a user's files reach: scenario
//! files (read, checked, built, the robot settled), robot descriptions and input sets. Each
//! case is the shipped file with a few random edits (tokens, bad numbers, random bytes),
//! drawn from a seeded generator; a panic is caught, printed with its seed and case number,
//! and counted.
//!
//! ```text
//! cargo run --release -p mtran --example fuzz -- [--seconds 600] [--seed 1]
//! ```
//! Exit code 1 if any case panicked.

#[path = "../tests/common/mutate.rs"]
mod mutate;

use clap::Parser;
use mtran::{Scenario, Start, System};
use mtran_core::input_set::{InputSet, TABLE1_RON};
use mtran_core::robot::{NINE_MODULE_RON, Robot, RobotDescription};
use mutate::{Edit, TOKENS, mutate};
use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::process::ExitCode;
use std::time::{Duration, Instant};

/// Fuzz the scenario, robot and input-set readers for a while.
#[derive(Parser, Debug)]
struct Args {
    /// How long to run, s.
    #[arg(long, default_value_t = 60.0)]
    seconds: f64,
    /// Seed of the case generator.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

/// 1 to 5 random edits: a token, a random `f64`, or random printable bytes.
fn edits(rng: &mut impl Rng) -> Vec<Edit> {
    (0..rng.random_range(1..=5))
        .map(|_| {
            let insert = match rng.random_range(0..3) {
                0 => TOKENS[rng.random_range(0..TOKENS.len())].to_string(),
                1 => format!("{:?}", f64::from_bits(rng.random())),
                _ => (0..rng.random_range(0..8)).map(|_| char::from(rng.random_range(32u8..127))).collect(),
            };
            (rng.random_range(0.0..=1.0), rng.random_range(0..24), insert)
        })
        .collect()
}

fn main() -> ExitCode {
    let args = Args::parse();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig11_obstacle_front.ron");
    let fig11 = std::fs::read_to_string(path).expect("the shipped fig11 scenario");
    // Quiet panics: each is reported once below, with its case.
    std::panic::set_hook(Box::new(|_| {}));
    let t0 = Instant::now();
    let limit = Duration::from_secs_f64(args.seconds);
    let (mut cases, mut built, mut settled, mut panics) = (0u64, 0u64, 0u64, 0u64);
    let mut slowest = Duration::ZERO;
    while t0.elapsed() < limit {
        let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
        rng.set_stream(cases);
        let kind = cases % 3;
        let text = mutate([&fig11[..], NINE_MODULE_RON, TABLE1_RON][kind as usize], &edits(&mut rng));
        let tc = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| match kind {
            0 => {
                let Ok(system) = Scenario::from_ron(&text, "fuzz.ron").and_then(System::new) else {
                    return (false, false);
                };
                (true, system.start(Start::Scenario).is_ok())
            }
            1 => (RobotDescription::from_ron(&text, "fuzz.ron").and_then(Robot::new).is_ok(), false),
            _ => (InputSet::from_ron(&text, "fuzz.ron").is_ok(), false),
        }));
        slowest = slowest.max(tc.elapsed());
        match outcome {
            Ok((b, s)) => {
                built += u64::from(b);
                settled += u64::from(s);
            }
            Err(_) => {
                panics += 1;
                eprintln!("PANIC: seed {} case {cases}:\n{text}\n", args.seed);
            }
        }
        cases += 1;
    }
    println!(
        "{cases} cases in {:.0} s ({} scenarios, robots and input sets each): {built} valid, {settled} scenarios settled, \
         {panics} panics; slowest case {:.2} s",
        t0.elapsed().as_secs_f64(),
        cases.div_ceil(3),
        slowest.as_secs_f64()
    );
    if panics == 0 { ExitCode::SUCCESS } else { ExitCode::from(1) }
}
