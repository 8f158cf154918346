//! `generate`: write a set of checked problems of one family, drawn from a seed, as scenario
//! files.
//!
//! ```text
//! cargo run --release --bin generate -- --family walls|boxes|corridors|gap|overhead|mixed
//!     --count N --seed S --out DIR
//! ```
//! Problem `i` of the set comes from the seed and `i` alone (`mtran::generate`); each is
//! checked before it is written (a free start, a goal region that holds the robot, a way for
//! its narrowest stance and one for its whole footprint, turns included), and the draws
//! rejected are counted by reason. Exit code 0: written;
//! 2: bad arguments or a family that cannot be drawn.

use clap::Parser;
use mtran::cli::fail;
use mtran::generate::{Family, generate, write};
use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Write a set of generated, checked problems.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The family: walls, boxes, corridors, gap, overhead or mixed.
    #[arg(long)]
    family: String,
    /// How many problems (1..=100000).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    count: u64,
    /// The seed of the set.
    #[arg(long)]
    seed: u64,
    /// The folder to write `<family>_<seed>_<i>.ron` into.
    #[arg(long)]
    out: PathBuf,
}

fn main() -> ExitCode {
    let args = Args::parse();
    let family = match Family::from_name(&args.family) {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    let set = match generate(family, args.count as usize, args.seed) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    if let Err(e) = write(&set, family, args.seed, &args.out) {
        return fail(format!("cannot write {}: {e}", args.out.display()));
    }
    let mut why: BTreeMap<&str, usize> = BTreeMap::new();
    for r in &set.rejected {
        *why.entry(r.text()).or_default() += 1;
    }
    let reasons: Vec<String> = why.iter().map(|(w, n)| format!("{n} ({w})")).collect();
    eprintln!(
        "{} {} problems written to {}; {} draws rejected{}{}",
        set.scenarios.len(),
        family.name(),
        args.out.display(),
        set.rejected.len(),
        if reasons.is_empty() { "" } else { ": " },
        reasons.join(", ")
    );
    ExitCode::SUCCESS
}
