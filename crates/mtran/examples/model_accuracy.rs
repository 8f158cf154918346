//! How well the motion model predicts physics, and which start context predicts best.
//!
//! ```text
//! cargo run --release -p mtran --example model_accuracy -- [--inputs 20] [--previous 5] [--histories 4] [--seed 1]
//! ```
//! Draws `--inputs` inputs `i` of Table I; for each, `--previous` previous inputs `p` (of any
//! stance), and for each `p`, `--histories` earlier inputs `h`. Each trial runs `h`, then `p`,
//! then `i` (2 s each) from the settled start, and measures the step of `i` in the robot's
//! frame. It is predicted four ways:
//! - **model**: the shipped model's entry for `i` from the stance of `p` (built from other
//!   histories, so it never saw the trial);
//! - **stance**: the mean of the other trials of `i` after a `p` of the same stance;
//! - **phase**: the same, restricted to trials whose oscillator phase at the boundary lies in
//!   the same quarter turn (falls back to **stance** where there is none);
//! - **previous input**: the mean of the other trials of `i` after the same `p`.
//!
//! Prints the median and 90th percentile of the position error (u) and heading error (deg)
//! of each, and of the step itself (what predicting no motion would miss). Then the held
//! gait: for each input `i`, `--histories` trials of `h`, `i`, `i` (the second `i` is the
//! step), predicted by the model's repeat entry of `i` and by its stance entry.

use clap::Parser;
use mtran::model::{MotionModel, model_simulator, wrap_deg};
use mtran::mtran_core::params::CoherentParams;
use mtran::mtran_sim::{RolloutOptions, SimState, Simulator};
use mtran::{Scenario, Start, System};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;

/// Command-line arguments.
#[derive(Parser)]
struct Args {
    /// Inputs `i` drawn.
    #[arg(long, default_value_t = 20)]
    inputs: usize,
    /// Previous inputs `p` per input.
    #[arg(long, default_value_t = 5)]
    previous: usize,
    /// Earlier inputs `h` per previous input.
    #[arg(long, default_value_t = 4)]
    histories: usize,
    /// Seed of the draws.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

struct Trial {
    i: usize,
    p: usize,
    stance: u64,
    phase_bin: i64,
    motion: [f64; 3],
    valid: bool,
}

fn quantiles(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    let q = |f: f64| v[((v.len() - 1) as f64 * f).round() as usize];
    (q(0.5), q(0.9))
}

fn error(a: [f64; 3], b: [f64; 3]) -> (f64, f64) {
    ((a[0] - b[0]).hypot(a[1] - b[1]), wrap_deg(a[2] - b[2]).abs())
}

fn mean(ms: &[[f64; 3]]) -> Option<[f64; 3]> {
    if ms.is_empty() {
        return None;
    }
    let n = ms.len() as f64;
    let t0 = ms[0][2];
    Some([
        ms.iter().map(|m| m[0]).sum::<f64>() / n,
        ms.iter().map(|m| m[1]).sum::<f64>() / n,
        wrap_deg(t0 + ms.iter().map(|m| wrap_deg(m[2] - t0)).sum::<f64>() / n),
    ])
}

fn main() {
    let args = Args::parse();
    let system = System::new(Scenario::builtin_default()).unwrap();
    let model = MotionModel::builtin().unwrap().expect("a shipped model");
    let sim = model_simulator(system.sim.robot(), *system.sim.config()).unwrap();
    let inputs = &system.inputs;
    let start = system.start(Start::Scenario).unwrap().state;
    let plan = trial_plan(&args, inputs.len());
    let t0 = std::time::Instant::now();
    let trials = run_trials(&sim, &start, inputs, &plan);
    println!("{} trials ({} rollouts) in {:.0} s", trials.len(), trials.len() * 3, t0.elapsed().as_secs_f64());
    let ok: Vec<&Trial> = trials.iter().filter(|t| t.valid).collect();
    let mut errs = context_errors(&ok, &model, inputs);
    println!("{} valid trials, {} predicted by all", ok.len(), errs[0].1.len());
    errs.extend(held_gait_errors(&args, &sim, &start, inputs, &model));
    println!("| predictor | position error median, u | p90 | heading error median, deg | p90 |");
    println!("|---|---|---|---|---|");
    for (name, p, h) in errs {
        let ((pm, p9), (hm, h9)) = (quantiles(p), quantiles(h));
        println!("| {name} | {pm:.3} | {p9:.3} | {hm:.2} | {h9:.2} |");
    }
}

/// The trials `(h, p, i)` drawn: `--inputs` inputs `i`, `--previous` inputs `p` for each,
/// `--histories` inputs `h` for each `p`.
fn trial_plan(args: &Args, n_inputs: usize) -> Vec<(usize, usize, usize)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed);
    let mut plan = Vec::new();
    for _ in 0..args.inputs {
        let i = rng.random_range(0..n_inputs);
        for _ in 0..args.previous {
            let p = rng.random_range(0..n_inputs);
            for _ in 0..args.histories {
                plan.push((rng.random_range(0..n_inputs), p, i));
            }
        }
    }
    plan
}

/// Runs each trial `(h, p, i)` of `plan`: `h`, `p`, then `i`, 2 s each, from `start`.
fn run_trials(
    sim: &Simulator,
    start: &SimState,
    inputs: &[CoherentParams],
    plan: &[(usize, usize, usize)],
) -> Vec<Trial> {
    plan.par_iter()
        .map(|&(h, p, i)| {
            let a = sim.rollout(start, &inputs[h], 2.0, &RolloutOptions::default()).unwrap();
            let b = sim.rollout(&a.end, &inputs[p], 2.0, &RolloutOptions::default()).unwrap();
            let c = sim.rollout(&b.end, &inputs[i], 2.0, &RolloutOptions::default()).unwrap();
            let (f, l, t) = c.displacement();
            let phase = b.end.phases[0].rem_euclid(std::f64::consts::TAU);
            Trial {
                i,
                p,
                stance: inputs[p].stance().key(),
                phase_bin: (phase / std::f64::consts::FRAC_PI_2) as i64,
                motion: [f, l, t],
                valid: a.is_valid() && b.is_valid() && c.is_valid(),
            }
        })
        .collect()
}

/// The errors (position, heading) of each predictor on the valid trials `ok` that every
/// predictor can predict, the step itself (predicting no motion) first.
fn context_errors(
    ok: &[&Trial],
    model: &MotionModel,
    inputs: &[CoherentParams],
) -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
    let mut errs: Vec<(&'static str, Vec<f64>, Vec<f64>)> =
        ["none (the step itself)", "model (stance, shipped)", "stance", "phase", "previous input"]
            .iter()
            .map(|n| (*n, Vec::new(), Vec::new()))
            .collect();
    for (k, t) in ok.iter().enumerate() {
        let others = |f: &dyn Fn(&Trial) -> bool| -> Vec<[f64; 3]> {
            ok.iter().enumerate().filter(|(j, o)| *j != k && o.i == t.i && f(o)).map(|(_, o)| o.motion).collect()
        };
        let ctx = model.situation_after(&inputs[t.p]).unwrap();
        let preds = [
            Some([0.0, 0.0, 0.0]),
            model.entry(ctx, t.i).prediction().map(|p| p.motion),
            mean(&others(&|o| o.stance == t.stance)),
            mean(&others(&|o| o.stance == t.stance && o.phase_bin == t.phase_bin))
                .or_else(|| mean(&others(&|o| o.stance == t.stance))),
            mean(&others(&|o| o.p == t.p)),
        ];
        // Only trials every predictor can predict, so that all are compared on the same.
        if preds.iter().any(Option::is_none) {
            continue;
        }
        for (e, p) in errs.iter_mut().zip(preds) {
            let (dp, dh) = error(t.motion, p.unwrap());
            e.1.push(dp);
            e.2.push(dh);
        }
    }
    errs
}

/// The held gait: `--inputs` x `--previous` inputs `i`, each after `--histories` inputs `h`
/// (`h`, `i`, `i`, the second `i` the step), and the errors of predicting it by nothing, by
/// the model's stance entry of `i` and by its repeat entry.
fn held_gait_errors(
    args: &Args,
    sim: &Simulator,
    start: &SimState,
    inputs: &[CoherentParams],
    model: &MotionModel,
) -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
    let mut errs = Vec::new();
    let held: Vec<(usize, usize)> = {
        let mut v = Vec::new();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(args.seed ^ 0x4845_4c44);
        for _ in 0..args.inputs * args.previous {
            let i = rng.random_range(0..inputs.len());
            for _ in 0..args.histories {
                v.push((rng.random_range(0..inputs.len()), i));
            }
        }
        v
    };
    let held_steps: Vec<Option<[f64; 3]>> = held
        .par_iter()
        .map(|&(h, i)| {
            let a = sim.rollout(start, &inputs[h], 2.0, &RolloutOptions::default()).unwrap();
            let b = sim.rollout(&a.end, &inputs[i], 2.0, &RolloutOptions::default()).unwrap();
            let c = sim.rollout(&b.end, &inputs[i], 2.0, &RolloutOptions::default()).unwrap();
            let (f, l, t) = c.displacement();
            (a.is_valid() && b.is_valid() && c.is_valid()).then_some([f, l, t])
        })
        .collect();
    let ctx_of = |i: usize| model.situation_after(&inputs[i]).unwrap();
    for (name, pred) in [
        (
            "held gait: none (the step itself)",
            &(|_i: usize| Some([0.0, 0.0, 0.0])) as &dyn Fn(usize) -> Option<[f64; 3]>,
        ),
        ("held gait: model stance entry", &|i| model.entry(ctx_of(i), i).prediction().map(|p| p.motion)),
        ("held gait: model repeat entry", &|i| model.repeats[i].prediction().map(|p| p.motion)),
    ] {
        let (mut p, mut h) = (Vec::new(), Vec::new());
        for (&(_, i), m) in held.iter().zip(&held_steps) {
            if let (Some(m), Some(q)) = (m, pred(i)) {
                let (dp, dh) = error(*m, q);
                p.push(dp);
                h.push(dh);
            }
        }
        errs.push((name, p, h));
    }
    errs
}
