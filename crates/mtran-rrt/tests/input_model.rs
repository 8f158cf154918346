//! The learned input model (`guided`) and `keep_all`: what they promise and what they buy.

use crate::unicycle::*;
use mtran_rrt::*;

/// 400 inputs, most of them slow: 20 speeds from 0.05 to 1.5 times 20 turn rates.
fn many_inputs() -> Vec<Input> {
    let mut v = Vec::new();
    for i in 0..20 {
        let s = 0.05 + 1.45 * (i as f64 / 19.0).powi(3);
        for j in 0..20 {
            v.push([s, -90.0 + 180.0 * j as f64 / 19.0]);
        }
    }
    v
}

fn plan_with(inputs: &[Input], settings: PlannerSettings, iterations: usize) -> (Solution, PlannerData<State>) {
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let g = goal();
    let goal = Se2Goal::new(g, &BOUNDS, pose);
    let validity = |s: &State| !hits(s);
    let rrt = Rrt::new(&space, inputs, &propagate, &goal).validity(&validity).settings(settings);
    rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(iterations))
}

fn settings(seed: u64, guided: usize, keep_all: bool) -> PlannerSettings {
    let paper = PlannerSettings::paper();
    PlannerSettings {
        dt: 1.0,
        termination: Limits { seed, threads: 1, ..paper.termination },
        rrt: RrtSettings {
            candidates: 8,
            goal_bias: 0.1,
            guided,
            keep_all,
            dynamic_domain: 0.0,
            connect: 0,
            ..paper.rrt
        },
        ..paper
    }
}

#[test]
fn se2_motion_is_in_the_start_frame_and_apply_inverts_it() {
    let bounds = Se2Bounds::new([-50.0, -50.0], [50.0, 50.0], 1.0, 2.0);
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(bounds, pose);
    let from = [1.0, 2.0, 90.0];
    let to = [1.0, 5.0, 120.0];
    // Facing +Y, moving 3 along +Y is 3 forward; the turn is +30 deg.
    let m = space.motion(&from, &to);
    assert!((m[0] - 3.0).abs() < 1e-12 && m[1].abs() < 1e-12, "{m:?}");
    assert!((m[3].atan2(m[2]).to_degrees() - 30.0).abs() < 1e-9);
    let k = space.apply(&from, &m);
    let want = bounds.key_of(to[0], to[1], to[2]);
    assert!(dist2(&k, &want) < 1e-20);
    // The same motion from a state facing -X moves along -X.
    let k = space.apply(&[0.0, 0.0, 180.0], &m);
    let (x, y, t) = bounds.pose_of(&k);
    assert!((x + 3.0).abs() < 1e-9 && y.abs() < 1e-9 && (t.rem_euclid(360.0) - 210.0).abs() < 1e-9, "{x} {y} {t}");
}

/// Walks along X from the origin to a goal 30 u ahead (within 0.5 u): `(speed, turn rate)`
/// inputs, always valid, with `settings` (dt 1 s, goal bias 1, one thread, as given).
fn walk_to_30(inputs: &[Input], settings: PlannerSettings, iterations: usize) -> (Solution, PlannerData<State>) {
    let bounds = Se2Bounds::new([-5.0, -5.0], [35.0, 5.0], 1.0, 1.0);
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(bounds, pose);
    let g = PoseGoal { position: [30.0, 0.0], heading_deg: 0.0, position_tolerance: 0.5, heading_tolerance_deg: 180.0 };
    let goal = Se2Goal::new(g, &bounds, pose);
    let walk =
        |s: &State, u: &Input, dt: f64| Outcome { state: [s[0] + u[0] * dt, s[1], s[2] + u[1] * dt], valid: true };
    let settings = PlannerSettings {
        dt: 1.0,
        termination: mtran_rrt::settings::Limits { threads: 1, ..settings.termination },
        rrt: mtran_rrt::settings::RrtSettings { goal_bias: 1.0, ..settings.rrt },
        ..settings
    };
    let rrt = Rrt::new(&space, inputs, &walk, &goal).settings(settings);
    rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(iterations))
}

/// A walker with 100 inputs of which one goes 1 u forward and the rest shuffle about 0.1 u.
/// Always steering to a goal 30 u ahead, the planner that learns which input does what finds
/// the fast one and keeps choosing it; drawing 4 of 100 at random finds it 4% of the time.
#[test]
fn guided_candidates_learn_the_fast_input() {
    let inputs: Vec<Input> =
        (0..100).map(|i| if i == 37 { [1.0, 0.0] } else { [0.1 * ((i % 7) as f64 - 3.0) / 3.0, 0.0] }).collect();
    let iterations = |guided: usize| {
        let settings = PlannerSettings {
            termination: mtran_rrt::settings::Limits { seed: 9, ..PlannerSettings::paper().termination },
            rrt: mtran_rrt::settings::RrtSettings { candidates: 4, guided, ..PlannerSettings::paper().rrt },
            ..PlannerSettings::paper()
        };
        let (sol, data) = walk_to_30(&inputs, settings, 5000);
        assert_eq!(sol.status, PlannerStatus::Exact, "guided {guided}");
        let fast = sol.path[1..].iter().filter(|&&v| data.vertices[v].input == Some(37)).count();
        let first = data.vertices.iter().position(|v| v.input == Some(37)).expect("the fast input was found");
        let after_first = data.vertices[first..].iter().all(|v| v.input == Some(37));
        (sol.iterations, fast, after_first)
    };
    let (random, _, _) = iterations(0);
    let (guided, fast, after_first) = iterations(1);
    println!("iterations to the goal: random {random}, guided {guided} ({fast} fast steps)");
    // Once tried, the fast input is the guided pick, and the extension it makes, every time.
    assert!(after_first, "every vertex after the fast input's first is the fast input");
    assert!(fast >= 25, "the path uses the fast input {fast} times");
    assert!(guided <= 30 + 100, "guided took {guided} iterations");
    assert!(random >= 4 * guided, "random took {random} iterations, guided {guided}");
}

#[test]
fn guided_and_keep_all_trees_do_not_depend_on_threads() {
    let inputs = many_inputs();
    for (g, all) in [(4, false), (0, true), (3, true)] {
        let (s1, d1) = plan_with(&inputs, settings(5, g, all), 300);
        let (s2, d2) = plan_with(
            &inputs,
            PlannerSettings {
                termination: mtran_rrt::settings::Limits { threads: 3, ..(settings(5, g, all)).termination },
                ..settings(5, g, all)
            },
            300,
        );
        assert_eq!(d1, d2, "guided {g}, keep_all {all}");
        assert_eq!(s1.path, s2.path);
    }
}

/// With `keep_all`, every valid candidate of every batch becomes a vertex (and nothing else
/// does): the tree has exactly one vertex per valid rollout besides the start, each a
/// rollout of its edge; without it, one per extension that had a valid candidate.
#[test]
fn keep_all_adds_every_valid_candidate() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let inputs = many_inputs();
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let goal = Se2Goal::new(goal(), &BOUNDS, pose);
    let run = |keep_all: bool| {
        let valid = AtomicUsize::new(0);
        let counting = |s: &State, u: &Input, dt: f64| {
            let o = propagate(s, u, dt);
            if o.valid {
                valid.fetch_add(1, Ordering::Relaxed);
            }
            o
        };
        let rrt = Rrt::new(&space, &inputs, &counting, &goal).settings(settings(2, 3, keep_all));
        let (sol, data) = rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(40));
        (sol, data, valid.load(Ordering::Relaxed))
    };
    let (sol, data, valid) = run(true);
    assert!(sol.rollouts > valid, "some candidates hit a disc ({valid} of {} valid)", sol.rollouts);
    assert_eq!(data.vertices.len(), 1 + valid, "one vertex per valid rollout");
    for (i, v) in data.vertices.iter().enumerate().skip(1) {
        let p = &data.vertices[v.parent.unwrap()];
        let o = propagate(&p.state, &inputs[v.input.unwrap()], 1.0);
        assert!(o.valid && o.state == v.state, "vertex {i} is a valid rollout of its edge");
    }
    let (one, data, _) = run(false);
    assert_eq!(data.vertices.len(), 1 + one.iterations - one.trapped, "one vertex per untrapped extension");
}

/// With `connect`, one iteration keeps extending toward its target while it gets nearer: the
/// walker of the test above reaches the goal 30 u away in a few iterations, each many steps.
#[test]
fn connect_extends_toward_one_target_many_times() {
    let inputs: Vec<Input> = vec![[1.0, 0.0], [0.5, 0.0], [-0.5, 0.0], [0.0, 90.0]];
    let run = |connect: usize| {
        let settings = PlannerSettings {
            termination: mtran_rrt::settings::Limits { seed: 3, ..PlannerSettings::paper().termination },
            rrt: mtran_rrt::settings::RrtSettings { candidates: 4, connect, ..PlannerSettings::paper().rrt },
            ..PlannerSettings::paper()
        };
        walk_to_30(&inputs, settings, 1000)
    };
    let (once, _) = run(0);
    let (sol, data) = run(100);
    assert_eq!(once.status, PlannerStatus::Exact);
    assert_eq!(once.iterations, 30, "one step per iteration, each the 1 u input");
    assert_eq!(sol.status, PlannerStatus::Exact);
    assert_eq!(sol.iterations, 1, "one iteration connects all the way");
    assert_eq!(sol.path.len(), 31);
    assert!(sol.path[1..].iter().all(|&v| data.vertices[v].input == Some(0)));
}

/// The walker under a low ceiling: from x = 10 to 20 its fast input (1 u per step) is invalid
/// and a slower one (0.4 u) passes. With the ceiling's neighbourhood as a context, the model
/// learns there that the fast input fails and stops proposing it, while it keeps using it
/// before and after the ceiling.
#[test]
fn guided_candidates_stop_proposing_an_input_that_fails_in_a_context() {
    use std::sync::atomic::{AtomicUsize, Ordering};
    let inputs: Vec<Input> = (0..100)
        .map(|i| match i {
            37 => [1.0, 0.0],
            12 => [0.4, 0.0],
            _ => [0.1 * ((i % 7) as f64 - 3.0) / 3.0, 0.0],
        })
        .collect();
    let bounds = Se2Bounds::new([-5.0, -5.0], [35.0, 5.0], 1.0, 1.0);
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(bounds, pose);
    let g = PoseGoal { position: [30.0, 0.0], heading_deg: 0.0, position_tolerance: 0.5, heading_tolerance_deg: 180.0 };
    let goal = Se2Goal::new(g, &bounds, pose);
    let near = |s: &State| (9.0..=21.0).contains(&s[0]);
    let fast_near = AtomicUsize::new(0);
    let walk = |s: &State, u: &Input, dt: f64| {
        let x = s[0] + u[0] * dt;
        let fast = u[0] > 0.5;
        if fast && near(s) {
            fast_near.fetch_add(1, Ordering::Relaxed);
        }
        Outcome { state: [x, s[1], s[2]], valid: !(fast && (10.0..=20.0).contains(&x)) }
    };
    let context = |s: &State| u64::from(near(s));
    let settings = PlannerSettings {
        dt: 1.0,
        termination: mtran_rrt::settings::Limits { seed: 4, threads: 1, ..PlannerSettings::paper().termination },
        rrt: mtran_rrt::settings::RrtSettings {
            candidates: 4,
            goal_bias: 1.0,
            guided: 1,
            ..PlannerSettings::paper().rrt
        },
        ..PlannerSettings::paper()
    };
    let rrt = Rrt::new(&space, &inputs, &walk, &goal).context(&context).settings(settings);
    let (sol, data) = rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(5000));
    assert_eq!(sol.status, PlannerStatus::Exact);
    let path: Vec<usize> = sol.path[1..].iter().map(|&v| data.vertices[v].input.unwrap()).collect();
    let slow_steps = path.iter().filter(|&&i| i == 12).count();
    let fast_steps = path.iter().filter(|&&i| i == 37).count();
    let tries = fast_near.load(Ordering::Relaxed);
    println!(
        "{} iterations, path: {fast_steps} fast, {slow_steps} slow steps; fast input tried {tries} times near the ceiling",
        sol.iterations
    );
    // The ceiling is crossed with the slow input (23 steps of 0.4 u with this seed) and the
    // rest mostly with the fast one.
    assert!(slow_steps >= 20, "{slow_steps} slow steps");
    assert!(fast_steps >= 10, "{fast_steps} fast steps");
    // Near the ceiling the guided pick would be the fast input at almost every extension (its
    // mean motion is the largest): 80 times with this seed when failures are not counted.
    // Once it has failed there more often than not, only the random draws (3 of 100 per
    // extension) bring it up.
    assert!(
        tries <= 8,
        "the fast input was rolled out {tries} times near the ceiling in {} iterations",
        sol.iterations
    );
}
