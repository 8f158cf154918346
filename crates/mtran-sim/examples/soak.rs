//! Physics soak: every Table I input from each of the three stances, and random parameters
//! from the settled robot and from random earlier states; no panic, and every blow-up
//! flagged as an invalid rollout. Prints the counts.
//!
//! `cargo run --release -p mtran-sim --example soak -- [RANDOM_CASES] [SEED]` (defaults 1000, 1)
//!
//! Random parameters: `alpha + |beta|` within the joints' +-90 deg, `phi` within +-180 deg,
//! `omega` in 60-360 deg/s. Half of the random cases start from the settled robot, half from
//! the end of an earlier random case (a moving robot in another posture). Rollouts run in
//! parallel; each case is seeded by its index.

use mtran_core::prelude::*;
use mtran_sim::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::panic::{AssertUnwindSafe, catch_unwind};

/// How one case ended: `valid`, an invalid kind, or `panic`.
fn outcome(sim: &Simulator, state: &SimState, p: &CoherentParams, seconds: f64) -> (String, Option<SimState>) {
    match catch_unwind(AssertUnwindSafe(|| sim.rollout(state, p, seconds, &RolloutOptions::default()))) {
        Ok(Ok(r)) => (r.invalid.map_or("valid".to_string(), |i| format!("{i:?}")), Some(r.end)),
        Ok(Err(e)) => (format!("error: {e}"), None),
        Err(_) => ("panic".to_string(), None),
    }
}

fn random_params(rng: &mut ChaCha8Rng) -> CoherentParams {
    let mut alpha = [0.0; 6];
    let mut beta = [0.0; 6];
    for k in 0..6 {
        beta[k] = rng.random_range(-90.0..=90.0);
        alpha[k] = rng.random_range(0.0..=(90.0 - f64::abs(beta[k])));
    }
    let phi = std::array::from_fn(|_| rng.random_range(-180.0..=180.0));
    CoherentParams::new(alpha, beta, phi, rng.random_range(60.0..=360.0)).expect("finite")
}

fn count(tally: &mut BTreeMap<String, usize>, outcomes: impl IntoIterator<Item = String>) {
    for o in outcomes {
        *tally.entry(o).or_default() += 1;
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let random: usize = args.next().map_or(1000, |s| s.parse().expect("RANDOM_CASES is a count"));
    let seed: u64 = args.next().map_or(1, |s| s.parse().expect("SEED is a number"));
    let t0 = std::time::Instant::now();
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).expect("default model");
    let settled = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).expect("settles");
    let set = InputSet::table1();
    // One start per stance of Table I: the settled robot after 2 s of the stance's first input.
    let mut stances: Vec<(u64, CoherentParams)> = Vec::new();
    for p in set.iter() {
        if !stances.iter().any(|(k, _)| *k == p.stance().key()) {
            stances.push((p.stance().key(), p));
        }
    }
    let starts: Vec<SimState> = stances
        .iter()
        .map(|(_, p)| sim.rollout(&settled, p, 2.0, &RolloutOptions::default()).expect("a stance start").end)
        .collect();
    let mut tally = BTreeMap::new();
    for start in &starts {
        let o: Vec<String> =
            (0..set.len()).into_par_iter().map(|i| outcome(&sim, start, &set.get(i).unwrap(), 2.0).0).collect();
        count(&mut tally, o);
    }
    let table1 = tally.clone();
    // Random parameters: first from the settled robot, then from where those ended.
    let first: Vec<(String, Option<SimState>)> = (0..random / 2)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(i as u64);
            outcome(&sim, &settled, &random_params(&mut rng), 2.0)
        })
        .collect();
    let ends: Vec<SimState> = first.iter().filter_map(|(_, s)| s.clone()).collect();
    let second: Vec<String> = (random / 2..random)
        .into_par_iter()
        .map(|i| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            rng.set_stream(i as u64);
            let from = &ends[rng.random_range(0..ends.len())];
            outcome(&sim, from, &random_params(&mut rng), 2.0).0
        })
        .collect();
    let mut random_tally = BTreeMap::new();
    count(&mut random_tally, first.into_iter().map(|(o, _)| o).chain(second));
    println!("Table I from {} stances ({} rollouts of 2 s): {table1:?}", starts.len(), starts.len() * set.len());
    println!("random parameters ({random} rollouts of 2 s, seed {seed}): {random_tally:?}");
    println!("{:.0} s wall", t0.elapsed().as_secs_f64());
    let panics = table1.get("panic").copied().unwrap_or(0) + random_tally.get("panic").copied().unwrap_or(0);
    assert_eq!(panics, 0, "rollouts panicked");
}
