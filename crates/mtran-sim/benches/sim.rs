//! Physics speed: simulated seconds per wall second for the nine-module robot walking (fig6),
//! and the wall time of one 2 s planner rollout including the state restore.
//!
//! `cargo bench -p mtran-sim --bench sim`

use criterion::{Criterion, criterion_group, criterion_main};
use mtran_core::prelude::*;
use mtran_sim::{Pose2, RolloutOptions, SimConfig, Simulator};

/// The model before its step was made coarser: the accuracy reference's settings at
/// 1/300 s (BENCHMARKS.md), measured in the same run for the speed-up.
fn previous_model() -> SimConfig {
    SimConfig { dt: 1.0 / 300.0, ..SimConfig::reference() }
}

/// A simulator of `config` and the robot walking fig6 after 2 s from settled.
fn walking(config: SimConfig) -> (Simulator, mtran_sim::SimState, CoherentParams) {
    let sim = Simulator::new(Robot::nine_module(), config, vec![], None).unwrap();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let fig6 = CoherentParams::preset("fig6").unwrap();
    let walking = sim.rollout(&start, &fig6, 2.0, &RolloutOptions::default()).unwrap().end;
    (sim, walking, fig6)
}

/// Wall seconds of one 2 s rollout (best of 5 after one warm-up).
fn per_rollout(sim: &Simulator, state: &mtran_sim::SimState, params: &CoherentParams) -> f64 {
    std::hint::black_box(sim.rollout(state, params, 2.0, &RolloutOptions::default()).unwrap());
    (0..5)
        .map(|_| {
            let t = std::time::Instant::now();
            std::hint::black_box(sim.rollout(state, params, 2.0, &RolloutOptions::default()).unwrap());
            t.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn bench(c: &mut Criterion) {
    let (sim, walking_state, fig6) = walking(SimConfig::default());
    let mut g = c.benchmark_group("nine_module");
    g.sample_size(10);
    g.bench_function("rollout_2s_fig6_with_restore", |b| {
        b.iter(|| sim.rollout(&walking_state, &fig6, 2.0, &RolloutOptions::default()).unwrap())
    });
    g.finish();
    // The same figure as simulated seconds per wall second, and against the previous model in
    // the same run, printed for BENCHMARKS.md.
    let now = per_rollout(&sim, &walking_state, &fig6);
    let (old_sim, old_state, _) = walking(previous_model());
    let before = per_rollout(&old_sim, &old_state, &fig6);
    println!("fig6 walking: {:.1} simulated s per wall s (one core), {:.1} ms per 2 s rollout", 2.0 / now, now * 1e3);
    println!(
        "previous model (1/300 s, 1 stabilisation sweep): {:.1} simulated s per wall s, {:.1} ms per 2 s rollout; \
         the model is {:.2}x as fast",
        2.0 / before,
        before * 1e3,
        before / now
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
