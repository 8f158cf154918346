//! One case of the planning fuzz (shared by `tests/plan_fuzz.rs` and
//! `examples/plan_fuzz.rs`): a generated problem planned with random settings within their
//! declared ranges, and the checks every run must pass.

use mtran::generate::{Family, generate};
use mtran::mtran_rrt::{PARAMS, PlannerKind, PlannerStatus, Value};
use mtran::{Overrides, Start, System};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// What one case came to.
#[derive(Debug)]
pub struct Case {
    /// The problem's name.
    pub name: String,
    /// The settings drawn, by name.
    pub settings: Vec<(&'static str, Value)>,
    /// The status.
    pub status: &'static str,
    /// Solved and confirmed.
    pub solved: bool,
    /// Wall time of the run.
    pub seconds: f64,
}

/// Draws a value of parameter `name` within a sub-range of its declared range that keeps a
/// case short.
fn value(rng: &mut ChaCha8Rng, name: &str) -> Option<Value> {
    Some(match name {
        "weight" => Value::Float(rng.random_range(1.5..=20.0)),
        "margin" => Value::Float(rng.random_range(0.0..=0.6)),
        "replan_distance" => Value::Float(rng.random_range(0.05..=1.0)),
        "replan_heading_deg" => Value::Float(rng.random_range(2.0..=40.0)),
        "max_expansions" => Value::Int(rng.random_range(200..=20_000)),
        "goal_shrink" => Value::Float(rng.random_range(0.3..=1.0)),
        "switch_cost" => Value::Float(rng.random_range(0.0..=3.0)),
        "max_unreached" => Value::Int(rng.random_range(0..=8)),
        "max_escapes" => Value::Int(rng.random_range(0..=20)),
        "waypoint_ahead" => Value::Float(rng.random_range(1.0..=8.0)),
        "route_clearance" => Value::Float(rng.random_range(0.0..=3.0)),
        "stuck_steps" => Value::Int(rng.random_range(5..=100)),
        "threads" => Value::Int(rng.random_range(1..=3)),
        "improve_weight" => Value::Float(rng.random_range(0.0..=8.0)),
        _ => return None,
    })
}

/// Case `i` of the fuzz from `seed`: a problem of a family drawn from the seed, at most
/// `max_iterations` executions and `time_limit` s, random settings for the model planner
/// (or, every fourth case, the RRT with 4 candidates, no connect and a third of the
/// iterations). Panics (the test's failure) where a check fails.
pub fn case(seed: u64, i: u64, max_iterations: usize, time_limit: f64) -> Case {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(i);
    let family = Family::ALL[rng.random_range(0..Family::ALL.len())];
    let scenario = generate(family, 1, seed.wrapping_mul(1000) + i).expect("a problem").scenarios.remove(0);
    let name = scenario.name.clone();
    let system = System::new(scenario).expect("a generated problem is valid");
    let mut o = Overrides::default();
    let mut drawn = Vec::new();
    for p in PARAMS {
        if rng.random_bool(0.5) {
            if let Some(v) = value(&mut rng, p.name) {
                o.set(p.name, v).unwrap();
                drawn.push((p.name, v));
            }
        }
    }
    let mut max_iterations = max_iterations;
    if i % 4 == 3 {
        o.set("kind", PlannerKind::Rrt).unwrap();
        o.set("candidates", 4usize).unwrap();
        o.set("guided", 2usize).unwrap();
        o.set("connect", 0usize).unwrap();
        drawn.push(("kind", Value::Kind(PlannerKind::Rrt)));
        max_iterations = (max_iterations / 3).max(1);
    }
    o.set("max_iterations", max_iterations).unwrap();
    o.set("time_limit", time_limit).unwrap();
    o.set("seed", rng.random_range(0..1000u64)).unwrap();
    let settings = system.settings(&o).unwrap_or_else(|e| panic!("{name}: drawn settings refused: {e}"));
    let start = system.start(Start::Seeded(&settings)).expect("a checked start settles");
    let t0 = Instant::now();
    let run = system.run(start, &o, &mut |_| {}).unwrap_or_else(|e| panic!("{name}: {e}"));
    let seconds = t0.elapsed().as_secs_f64();
    let s = &run.solution;
    // The limits hold: iterations, and the time limit within one step's physics (a 2 s step
    // simulates in well under a second) and the replay.
    assert!(s.iterations <= max_iterations, "{name}: {} iterations", s.iterations);
    assert!(s.elapsed <= Duration::from_secs_f64(time_limit + 5.0), "{name}: planned {:?}", s.elapsed);
    // Counts add up: every vertex but the start is a rollout that joined; every refused step
    // is on record; the path is a chain from the start.
    let steps = run.data.vertices.len() - 1;
    if settings.kind == PlannerKind::Model {
        assert!(s.rollouts >= steps + run.data.discarded.len(), "{name}: {} rollouts, {steps} steps", s.rollouts);
        assert_eq!(run.data.count("discarded"), Some(run.data.discarded.len()), "{name}");
    }
    assert_eq!(s.path.first(), Some(&0), "{name}");
    for w in s.path.windows(2) {
        assert_eq!(run.data.vertices[w[1]].parent, Some(w[0]), "{name}: the path is a chain");
    }
    // An exact plan replays to the goal touching nothing; anything else says how far it got.
    match s.status {
        PlannerStatus::Exact => assert!(run.replay.confirms(), "{name}: exact but the replay says {:?}", run.replay),
        PlannerStatus::Approximate { distance } | PlannerStatus::Stuck { distance } => {
            assert!(distance.is_finite() && distance >= 0.0, "{name}")
        }
        _ => {}
    }
    if let PlannerStatus::Stuck { .. } = s.status {
        assert!(s.reason.is_some(), "{name}: a stuck run says why");
    }
    Case { name, settings: drawn, status: s.status.name(), solved: run.solved(), seconds }
}
