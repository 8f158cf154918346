//! Building a motion model by physics rollouts: the start states of each context (seeded
//! random histories, recorded in the model), then every (context, input) entry from them, in
//! parallel on a pool of its own, in a fixed order, so the model does not depend on the
//! thread count.

use super::{Entry, ModelError, ModelKey, MotionModel, PREP_SEED, SAMPLES, START_SITUATION, Situation};
use crate::system::SETTLE_SECONDS;
use mtran_core::params::CoherentParams;
use mtran_core::robot::Robot;
use mtran_sim::{Pose2, Rollout, RolloutOptions, SimConfig, SimError, SimState, Simulator};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// Headings (degrees) at which the start context's samples are settled.
const START_HEADINGS: [f64; SAMPLES] = [0.0, 120.0, -120.0];

/// Draws of a history input before a stance is given up as unreachable.
const HISTORY_TRIES: usize = 200;

/// Progress of a build: entries done of all.
#[derive(Clone, Copy, Debug)]
pub struct BuildProgress {
    /// Entries done.
    pub done: usize,
    /// All entries.
    pub total: usize,
}

/// The contexts of a model of `inputs` with their histories: the start, settled at
/// [`SAMPLES`] headings, and per stance [`SAMPLES`] histories of two inputs of that stance,
/// drawn from [`PREP_SEED`] among the inputs whose rollout from the settled start (and then
/// from the first input's end) is valid.
pub fn histories(sim: &Simulator, inputs: &[CoherentParams], dt: f64) -> Result<Vec<Situation>, ModelError> {
    histories_until(sim, inputs, dt, &|| false)
}

/// A rollout of a build: [`Simulator::rollout`] until `stop()`, its cancellation the build's.
fn roll(
    sim: &Simulator,
    state: &SimState,
    input: &CoherentParams,
    dt: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Rollout, ModelError> {
    sim.rollout(state, input, dt, &RolloutOptions::until(stop)).map_err(|e| match e {
        SimError::Cancelled => ModelError::Cancelled,
        e => e.into(),
    })
}

/// [`histories`] that gives up ([`ModelError::Cancelled`]) at the first physics step at
/// which `stop()` is true.
fn histories_until(
    sim: &Simulator,
    inputs: &[CoherentParams],
    dt: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Situation>, ModelError> {
    let mut contexts = vec![Situation {
        name: "start".into(),
        stance_key: None,
        histories: START_HEADINGS.iter().map(|&h| vec![h]).collect(),
    }];
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, SETTLE_SECONDS, None)?;
    let mut rng = ChaCha8Rng::seed_from_u64(PREP_SEED);
    for (name, key) in MotionModel::stances_of(inputs) {
        let of_stance: Vec<usize> = (0..inputs.len()).filter(|&i| inputs[i].stance().key() == key).collect();
        let mut hist = Vec::new();
        for _ in 0..SAMPLES {
            let mut h = Vec::new();
            let mut state = start.clone();
            for _ in 0..2 {
                let mut found = None;
                for _ in 0..HISTORY_TRIES {
                    let i = of_stance[rng.random_range(0..of_stance.len())];
                    let r = roll(sim, &state, &inputs[i], dt, stop)?;
                    if r.is_valid() {
                        found = Some((i, r.end));
                        break;
                    }
                }
                let (i, end) = found.ok_or_else(|| ModelError::NoHistory(name.clone()))?;
                h.push(i as f64);
                state = end;
            }
            hist.push(h);
        }
        contexts.push(Situation { name, stance_key: Some(key), histories: hist });
    }
    Ok(contexts)
}

/// The start states of every context, made by running its recorded histories.
pub fn prep_states(
    sim: &Simulator,
    inputs: &[CoherentParams],
    contexts: &[Situation],
    dt: f64,
) -> Result<Vec<Vec<SimState>>, ModelError> {
    prep_states_until(sim, inputs, contexts, dt, &|| false)
}

/// [`prep_states`] that gives up ([`ModelError::Cancelled`]) at the first physics step at
/// which `stop()` is true.
fn prep_states_until(
    sim: &Simulator,
    inputs: &[CoherentParams],
    contexts: &[Situation],
    dt: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Vec<SimState>>, ModelError> {
    contexts
        .iter()
        .enumerate()
        .map(|(c, ctx)| {
            ctx.histories
                .iter()
                .map(|h| {
                    if c == START_SITUATION {
                        return Ok(sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: h[0] }, SETTLE_SECONDS, None)?);
                    }
                    let mut state = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, SETTLE_SECONDS, None)?;
                    for &i in h {
                        let i = i as usize;
                        let p = inputs.get(i).ok_or_else(|| ModelError::NoHistory(ctx.name.clone()))?;
                        state = roll(sim, &state, p, dt, stop)?.end;
                    }
                    Ok(state)
                })
                .collect()
        })
        .collect()
}

/// One entry: `input` rolled out for `dt` from each start state in `preps`.
pub fn entry_of(sim: &Simulator, preps: &[SimState], input: &CoherentParams, dt: f64) -> Result<Entry, ModelError> {
    entry_until(sim, preps, input, dt, &|| false)
}

/// [`entry_of`] that gives up ([`ModelError::Cancelled`]) at the first physics step at
/// which `stop()` is true.
fn entry_until(
    sim: &Simulator,
    preps: &[SimState],
    input: &CoherentParams,
    dt: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Entry, ModelError> {
    let mut entry = Entry { samples: Vec::with_capacity(preps.len()), rects: Vec::new(), corners: Vec::new() };
    for s in preps {
        entry.add(&roll(sim, s, input, dt, stop)?);
    }
    Ok(entry)
}

/// The repeat entry of `input`: from each start state in `preps` (those of the input's own
/// stance), `input` held for `dt`, then for `dt` again; the second step is the sample (the
/// gait in its steady state).
pub fn repeat_of(sim: &Simulator, preps: &[SimState], input: &CoherentParams, dt: f64) -> Result<Entry, ModelError> {
    repeat_until(sim, preps, input, dt, &|| false)
}

/// [`repeat_of`] that gives up ([`ModelError::Cancelled`]) at the first physics step at
/// which `stop()` is true.
fn repeat_until(
    sim: &Simulator,
    preps: &[SimState],
    input: &CoherentParams,
    dt: f64,
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Entry, ModelError> {
    let mut entry = Entry { samples: Vec::with_capacity(preps.len()), rects: Vec::new(), corners: Vec::new() };
    for s in preps {
        let first = roll(sim, s, input, dt, stop)?;
        entry.add(&if first.is_valid() { roll(sim, &first.end, input, dt, stop)? } else { first });
    }
    Ok(entry)
}

/// The stance entries of every input ([`entry_of`]) from every context's start states
/// (`preps`, one list per context), context by context, in input order, on `pool`.
fn entries_of_all(
    sim: &Simulator,
    inputs: &[CoherentParams],
    preps: &[Vec<SimState>],
    dt: f64,
    pool: &rayon::ThreadPool,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Entry>, ModelError> {
    let n = inputs.len();
    pool.install(|| {
        (0..preps.len() * n)
            .into_par_iter()
            .map(|e| {
                let entry = entry_until(sim, &preps[e / n], &inputs[e % n], dt, stop)?;
                progress();
                Ok(entry)
            })
            .collect()
    })
}

/// The repeat entries of every input ([`repeat_of`]), in input order, on `pool`.
#[allow(clippy::too_many_arguments)] // the build's own state, passed through
pub fn repeats_of(
    sim: &Simulator,
    inputs: &[CoherentParams],
    contexts: &[Situation],
    preps: &[Vec<SimState>],
    dt: f64,
    pool: &rayon::ThreadPool,
    progress: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<Vec<Entry>, ModelError> {
    let keys: Vec<Option<u64>> = contexts.iter().map(|c| c.stance_key).collect();
    pool.install(|| {
        (0..inputs.len())
            .into_par_iter()
            .map(|i| {
                let key = inputs[i].stance().key();
                let c = keys.iter().position(|k| *k == Some(key)).expect("every stance has a context");
                let e = repeat_until(sim, &preps[c], &inputs[i], dt, stop)?;
                progress();
                Ok(e)
            })
            .collect()
    })
}

/// Extends `base`, a model of the first `base.inputs` inputs of `inputs` (same robot,
/// physics and `dt`), to all of `inputs`: the base's contexts, histories and entries are kept
/// as they are, and only the added inputs' entries and repeat entries are rolled out, from
/// the same start states (so every entry re-simulates bit for bit, as in a model built
/// whole). Every added input's stance must already be a context of `base`. Threads,
/// `progress` and `stop` as in [`build_model`]; the result is the same for any thread
/// count. A model built whole would draw other histories (they are drawn among the set's
/// inputs), so the two are equally valid models of the set, not the same file.
#[allow(clippy::too_many_arguments)] // build_model's arguments and the base
pub fn extend_model(
    base: &MotionModel,
    robot: &Robot,
    inputs: &[CoherentParams],
    physics: SimConfig,
    dt: f64,
    threads: usize,
    progress: &(dyn Fn(BuildProgress) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<MotionModel, ModelError> {
    let t0 = Instant::now();
    let old = base.inputs;
    let prefix_key = ModelKey::of(robot, &inputs[..old.min(inputs.len())], &physics, dt);
    if old > inputs.len() || base.key != prefix_key || base.dt != dt {
        return Err(ModelError::NotAPrefix { base: base.key, inputs: old, expected: prefix_key });
    }
    let added = &inputs[old..];
    for (j, p) in added.iter().enumerate() {
        if base.situation_after(p).is_none() {
            let stance = p.stance().name();
            return Err(ModelError::NewStance {
                input: old + j,
                stance: stance.trim_start_matches("stance ").to_string(),
            });
        }
    }
    let sim = model_simulator(robot, physics)?;
    let preps = prep_states_until(&sim, inputs, &base.situations, dt, stop)?;
    let (nc, na) = (base.situations.len(), added.len());
    let total = nc * na + na;
    let done = AtomicUsize::new(0);
    let tick = || progress(BuildProgress { done: done.fetch_add(1, Ordering::Relaxed) + 1, total });
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| ModelError::Pool(e.to_string()))?;
    let fresh = entries_of_all(&sim, added, &preps, dt, &pool, &tick, stop)?;
    let fresh_repeats = repeats_of(&sim, added, &base.situations, &preps, dt, &pool, &tick, stop)?;
    let n = inputs.len();
    let mut entries = Vec::with_capacity(nc * n);
    for c in 0..nc {
        entries.extend_from_slice(&base.entries[c * old..(c + 1) * old]);
        entries.extend_from_slice(&fresh[c * na..(c + 1) * na]);
    }
    let mut repeats = base.repeats.clone();
    repeats.extend(fresh_repeats);
    let history_rollouts: usize = base.situations.iter().skip(1).map(|c| c.histories.len() * 2).sum();
    Ok(MotionModel {
        key: ModelKey::of(robot, inputs, &physics, dt),
        dt,
        inputs: n,
        situations: base.situations.clone(),
        entries,
        repeats,
        build_seconds: base.build_seconds + t0.elapsed().as_secs_f64(),
        build_rollouts: base.build_rollouts + nc * na * SAMPLES + na * SAMPLES * 2 + history_rollouts,
    })
}

/// The simulator a model is built in: the robot on open ground, no obstacles, no bounds.
pub fn model_simulator(robot: &Robot, physics: SimConfig) -> Result<Simulator, ModelError> {
    Ok(Simulator::new(robot.clone(), physics, Vec::new(), None)?)
}

/// Builds the motion model of `robot` with `inputs` under `physics`, steps of `dt` s: every
/// (context, input) entry by [`SAMPLES`] rollouts, on `threads` workers (0: one per core);
/// `progress` is called as entries finish; `stop` (a cancel flag, a deadline, or both) is
/// asked before every physics step, and the build gives up ([`ModelError::Cancelled`]) at
/// the first step at which it is true. The result is the same for any thread count.
pub fn build_model(
    robot: &Robot,
    inputs: &[CoherentParams],
    physics: SimConfig,
    dt: f64,
    threads: usize,
    progress: &(dyn Fn(BuildProgress) + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<MotionModel, ModelError> {
    let t0 = Instant::now();
    let sim = model_simulator(robot, physics)?;
    let contexts = histories_until(&sim, inputs, dt, stop)?;
    let preps = prep_states_until(&sim, inputs, &contexts, dt, stop)?;
    let n = inputs.len();
    let total = contexts.len() * n;
    let all = total + n;
    let done = AtomicUsize::new(0);
    let pool =
        rayon::ThreadPoolBuilder::new().num_threads(threads).build().map_err(|e| ModelError::Pool(e.to_string()))?;
    let tick = || progress(BuildProgress { done: done.fetch_add(1, Ordering::Relaxed) + 1, total: all });
    let entries = entries_of_all(&sim, inputs, &preps, dt, &pool, &tick, stop)?;
    let repeats = repeats_of(&sim, inputs, &contexts, &preps, dt, &pool, &tick, stop)?;
    let history_rollouts: usize = contexts.iter().skip(1).map(|c| c.histories.len() * 2).sum();
    Ok(MotionModel {
        key: ModelKey::of(robot, inputs, &physics, dt),
        dt,
        inputs: n,
        situations: contexts,
        entries,
        repeats,
        build_seconds: t0.elapsed().as_secs_f64(),
        build_rollouts: total * SAMPLES + n * SAMPLES * 2 + history_rollouts,
    })
}
