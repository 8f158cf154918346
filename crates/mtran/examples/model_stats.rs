//! What the shipped motion model says about the robot's steps: per context, the length of a
//! step (the mean of its samples) and the fastest turn, and whether every sample is valid.
//! Prints the figures of BENCHMARKS.md's motion model table.
//!
//! `cargo run --release -p mtran --example model_stats [-- MODEL.mtm]`
//! (default: the shipped `crates/mtran/data/nine_module_table1.mtm`)

use mtran::model::MotionModel;
use std::path::PathBuf;

fn percentile(sorted: &[f64], p: f64) -> f64 {
    sorted[((sorted.len() - 1) as f64 * p).round() as usize]
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/nine_module_table1.mtm"));
    let model = match MotionModel::read(&path) {
        Ok(m) => m,
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(2);
        }
    };
    println!(
        "model {:016x}: {} contexts x {} inputs, {} rollouts, built in {:.0} s",
        model.key.0,
        model.situations.len(),
        model.inputs,
        model.build_rollouts,
        model.build_seconds
    );
    for (c, ctx) in model.situations.iter().enumerate() {
        let (mut lengths, mut turns, mut samples, mut valid) = (Vec::new(), Vec::new(), 0, 0);
        for i in 0..model.inputs {
            let e = model.entry(c, i);
            samples += e.samples.len();
            valid += e.samples.iter().filter(|s| s.valid).count();
            if let Some(p) = e.prediction() {
                lengths.push(p.motion[0].hypot(p.motion[1]));
                turns.push(p.motion[2].abs());
            }
        }
        lengths.sort_by(f64::total_cmp);
        turns.sort_by(f64::total_cmp);
        println!(
            "{}: step length median {:.2} u, 90th percentile {:.2} u, longest {:.2} u; fastest turn {:.1} deg per step; {valid}/{samples} samples valid",
            ctx.name,
            percentile(&lengths, 0.5),
            percentile(&lengths, 0.9),
            lengths.last().copied().unwrap_or(0.0),
            turns.last().copied().unwrap_or(0.0),
        );
    }
}
