//! Nearest-neighbour queries at 1k, 10k and 100k nodes, and the planner's own cost per
//! iteration with a free propagator (everything but the rollouts), with the paper's settings
//! and with the shipped M-TRAN ones.
//!
//! `cargo bench -p mtran-rrt --bench rrt`

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use mtran_rrt::*;
use rand::{RngExt, SeedableRng};

fn nearest(c: &mut Criterion) {
    let b = Se2Bounds::new([-6.0, -12.0], [24.0, 12.0], 1.0, 3.0);
    let mut g = c.benchmark_group("nearest");
    for n in [1_000usize, 10_000, 100_000] {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
        let mut tree = NearestTree::new();
        for i in 0..n {
            tree.add(
                &b.key_of(rng.random_range(-6.0..24.0), rng.random_range(-12.0..12.0), rng.random_range(-180.0..180.0)),
                i,
            );
        }
        let queries: Vec<Key<4>> = (0..1024)
            .map(|_| {
                b.key_of(rng.random_range(-6.0..24.0), rng.random_range(-12.0..12.0), rng.random_range(-180.0..180.0))
            })
            .collect();
        let mut q = 0;
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |bch, _| {
            bch.iter(|| {
                q = (q + 1) % queries.len();
                tree.nearest(&queries[q])
            })
        });
    }
    g.finish();
}

/// A goal region no state is in, steered toward its key.
struct Unreachable(Key<4>);

impl<S> Goal<S, 4> for Unreachable {
    fn is_satisfied(&self, _state: &S, _key: &Key<4>) -> bool {
        false
    }
    fn distance(&self, _state: &S, key: &Key<4>) -> f64 {
        dist2(key, &self.0).sqrt()
    }
    fn target(&self) -> Key<4> {
        self.0
    }
}

fn planner_overhead(c: &mut Criterion) {
    let bounds = Se2Bounds::new([-6.0, -12.0], [24.0, 12.0], 1.0, 3.0);
    let pose = |s: &[f64; 3]| (s[0], s[1], s[2]);
    let space = Se2Space::new(bounds, pose);
    let inputs: Vec<[f64; 3]> =
        (0..2160).map(|i| [(i % 7) as f64 * 0.1 - 0.3, (i % 5) as f64 * 0.1 - 0.2, (i % 11) as f64 - 5.0]).collect();
    let free =
        |s: &[f64; 3], u: &[f64; 3], _dt: f64| Outcome { state: [s[0] + u[0], s[1] + u[1], s[2] + u[2]], valid: true };
    // Steered toward (18, 0, 0) and never reached, so every run lasts its iteration limit.
    let goal = Unreachable(bounds.key_of(18.0, 0.0, 0.0));
    let paper = PlannerSettings {
        dt: 2.0,
        termination: mtran_rrt::settings::Limits { seed: 3, threads: 1, ..PlannerSettings::paper().termination },
        rrt: mtran_rrt::settings::RrtSettings { candidates: 8, goal_bias: 0.05, ..PlannerSettings::paper().rrt },
        ..PlannerSettings::paper()
    };
    let rrt = Rrt::new(&space, &inputs, &free, &goal).settings(paper);
    let mut g = c.benchmark_group("planner");
    g.sample_size(10);
    g.bench_function("10k_iterations_free_propagator", |b| {
        b.iter(|| rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(10_000)))
    });
    // The shipped M-TRAN settings: guided 4 (ranking every tried input), keep_all, dynamic
    // domain, connect 5; 1000 iterations (up to 6 extensions each).
    let shipped = Rrt::new(&space, &inputs, &free, &goal).settings(PlannerSettings {
        rrt: mtran_rrt::settings::RrtSettings {
            guided: 4,
            keep_all: true,
            dynamic_domain: 3.0,
            connect: 5,
            ..paper.rrt
        },
        ..paper
    });
    g.bench_function("1k_iterations_free_propagator_shipped_settings", |b| {
        b.iter(|| {
            let (sol, data) = shipped.solve([0.0, 0.0, 0.0], &Termination::iterations(1_000));
            (sol.rollouts, data.vertices.len())
        })
    });
    let (sol, data) = shipped.solve([0.0, 0.0, 0.0], &Termination::iterations(1_000));
    println!("planner/shipped settings, 1k iterations: {} rollouts, {} vertices", sol.rollouts, data.vertices.len());
    g.finish();
}

criterion_group!(benches, nearest, planner_overhead);
criterion_main!(benches);
