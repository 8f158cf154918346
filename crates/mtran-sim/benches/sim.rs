//! Physics speed: simulated seconds per wall second for the nine-module robot walking (fig6),
//! and the wall time of one 2 s planner rollout including the state restore.
//!
//! `cargo bench -p mtran-sim --bench sim`

use criterion::{Criterion, criterion_group, criterion_main};
use mtran_core::prelude::*;
use mtran_sim::{Pose2, SimConfig, Simulator};

fn bench(c: &mut Criterion) {
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).unwrap();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0).unwrap();
    let fig6 = CoherentParams::preset("fig6").unwrap();
    let walking = sim.rollout(&start, &fig6, 2.0).unwrap().end;
    let mut g = c.benchmark_group("nine_module");
    g.sample_size(10);
    g.bench_function("rollout_2s_fig6_with_restore", |b| b.iter(|| sim.rollout(&walking, &fig6, 2.0).unwrap()));
    g.finish();
    // The same figure as simulated seconds per wall second, printed for BENCHMARKS.md.
    let t = std::time::Instant::now();
    let n = 5;
    for _ in 0..n {
        std::hint::black_box(sim.rollout(&walking, &fig6, 2.0).unwrap());
    }
    let per = t.elapsed().as_secs_f64() / n as f64;
    println!("fig6 walking: {:.1} simulated s per wall s (one core), {:.1} ms per 2 s rollout", 2.0 / per, per * 1e3);
}

criterion_group!(benches, bench);
criterion_main!(benches);
