//! End-to-end planning: one plan of fig11 at a fixed seed and iteration budget, and the
//! rate of candidate rollouts with 1 and 2 threads (parallel efficiency); and the model
//! planner's search alone (no physics): fig11 with the default input set, one weighted A*
//! search of the lattice from the start to the goal at weight 1 and at weight 4, each capped
//! at 100,000 expansions (the work is the same on every machine: it prints the expansions).
//!
//! `cargo bench -p mtran --bench plan [-- model_search]`. Besides criterion's timings it
//! prints rollouts per second for each thread count and the efficiency of 2 threads against
//! 1, and expansions per second of the search.

use criterion::{Criterion, criterion_group, criterion_main};
use mtran::{Overrides, Scenario, Start, System};
use std::path::Path;
use std::time::Instant;

fn system() -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../benches/baseline/fig11_obstacle_front_rrt.ron");
    System::new(Scenario::load(path).expect("shipped scenario")).expect("valid scenario")
}

fn overrides(threads: usize, iterations: usize) -> Overrides {
    Overrides::default()
        .with("seed", 1)
        .and_then(|o| o.with("threads", threads))
        .and_then(|o| o.with("time_limit", 3600.0))
        .and_then(|o| o.with("max_iterations", iterations))
        .expect("declared parameters")
}

fn plan(c: &mut Criterion) {
    let system = system();
    let start = system.start(Start::Scenario).expect("start");
    let mut g = c.benchmark_group("plan");
    g.sample_size(10);
    // 2 iterations at the scenario's settings (K = 8 candidates per extension, up to 1 + connect
    // extensions per iteration), then the replay.
    g.bench_function("fig11_seed1_2_iterations_2_threads", |b| {
        b.iter(|| system.run(start.clone(), &overrides(2, 2), &mut |_| {}).expect("valid overrides"))
    });
    let run = system.run(start.clone(), &overrides(2, 2), &mut |_| {}).expect("valid overrides");
    println!(
        "plan/fig11_seed1_2_iterations: {} rollouts, {} nodes, path {} steps",
        run.solution.rollouts,
        run.data.vertices.len(),
        run.path_inputs().len()
    );
    g.finish();

    let mut rates = Vec::new();
    for threads in [1, 2] {
        let t0 = Instant::now();
        let run = system.run(start.clone(), &overrides(threads, 3), &mut |_| {}).expect("valid overrides");
        let planning = run.solution.elapsed.as_secs_f64();
        let rate = run.solution.rollouts as f64 / planning;
        println!(
            "plan/rollouts_per_second threads={threads}: {rate:.2} ({} rollouts in {planning:.1} s, {:.1} s with replay)",
            run.solution.rollouts,
            t0.elapsed().as_secs_f64()
        );
        rates.push(rate);
    }
    println!("plan/parallel_efficiency 2 threads: {:.0}%", 100.0 * rates[1] / (2.0 * rates[0]));
}

fn model_search(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig11_obstacle_front.ron");
    let system = System::new(Scenario::load(path).expect("shipped scenario")).expect("valid scenario");
    let overrides = Overrides::default().with("seed", 1).expect("a declared parameter");
    let settings = system.settings(&overrides).expect("valid settings");
    let start = system.start(Start::Seeded(&settings)).expect("start").pose.array();
    let model = system.motion_model(&overrides, None, &|_| {}).expect("the shipped model");
    let planner = system.model_planner(model, settings).expect("a model planner");
    let mut g = c.benchmark_group("model_search");
    g.sample_size(10);
    for weight in [1.0, 4.0] {
        let r = planner.model_path(start, weight, 100_000, &|| false);
        let t0 = Instant::now();
        planner.model_path(start, weight, 100_000, &|| false);
        println!(
            "model_search/fig11_weight{weight}: {} expansions, reached {}, {} steps, {:.0} expansions/s",
            r.expansions,
            r.reached,
            r.steps,
            r.expansions as f64 / t0.elapsed().as_secs_f64()
        );
        g.bench_function(format!("fig11_weight{weight}_100k_expansions"), |b| {
            b.iter(|| planner.model_path(start, weight, 100_000, &|| false))
        });
    }
    g.finish();
}

criterion_group!(benches, plan, model_search);
criterion_main!(benches);
