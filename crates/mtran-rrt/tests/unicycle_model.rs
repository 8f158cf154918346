//! The model planner on a system that is not M-TRAN: the unicycle of
//! `examples/unicycle_model.rs`, run here as a test.

#[path = "../examples/unicycle_model.rs"]
mod example;

use example::{Unicycle, plan, plan_with, planner, planner_through};
use mtran_rrt::model::{BoxObstacle, Execution, StepExecutor, Verdict};
use mtran_rrt::{Events, Planner, PlannerSettings, PlannerStatus, Termination};

#[test]
fn the_model_planner_gets_the_unicycle_round_the_wall_repairing_and_discarding_on_the_way() {
    let (unicycle, planned) = plan(7);
    let (solution, data) = (&planned.solution, &planned.data);
    println!("{:?} {} executions, counts {:?}", solution.status, solution.rollouts, data.counts);
    assert_eq!(solution.status, PlannerStatus::Exact);
    let count = |name: &str| data.count(name).expect("a model planner count");
    // Every discard is a repair; the slip forces at least one more: a step that drifted
    // past the replan tolerances and its spread.
    assert!(count("repairs") > count("discarded"), "the slip forces a repair: {:?}", data.counts);
    assert!(count("discarded") >= 1, "the rough patch the planner does not know refuses a step");
    assert_eq!(data.discarded.len(), count("discarded"), "each discarded step is on record");
    assert!(data.discarded.iter().all(|d| d.reason == "stuck in rough ground"), "{:?}", data.discarded);
    // None of them joined the path (the unicycle's execution is deterministic, so the same
    // step from the same vertex would be refused again).
    for d in &data.discarded {
        let on_path = solution.path.windows(2).any(|e| e[0] == d.from && data.vertices[e[1]].input == Some(d.input));
        assert!(!on_path, "a refused step joined the path: {d:?}");
    }
    // A discarded step never joins the path, yet it was an execution: the path has fewer
    // steps than executions were made.
    let steps = solution.path.len() - 1;
    assert!(solution.rollouts > steps, "{} executions for {steps} path steps", solution.rollouts);
    // Executing the path's inputs again from the start, step by step, gives the same states,
    // each step valid, and ends in the goal region: the path is what was executed.
    let mut at = data.vertices[0].state;
    for &v in &solution.path[1..] {
        let input = data.vertices[v].input.expect("a path step has an input");
        match unicycle.execute(&at, input, 2.0, &|| false) {
            Execution::Done { state, verdict: Verdict::Valid, .. } => {
                assert_eq!(state, data.vertices[v].state);
                at = state;
            }
            other => panic!("step to vertex {v} no longer valid: {:?}", matches!(other, Execution::Done { .. })),
        }
    }
    assert!(at.x > 10.5, "ends near the goal: {at:?}");
}

#[test]
fn the_unicycles_plan_is_reproducible() {
    let (_, a) = plan(3);
    let (_, b) = plan(3);
    assert_eq!(a.solution.path, b.solution.path);
    assert_eq!(a.data.vertices, b.data.vertices);
}

#[test]
fn a_unicycle_whose_wheels_spin_stops_as_stuck_with_the_reason_and_its_best_path() {
    // Its model was learned moving; executed, it turns on the spot and gets nowhere.
    // Searched greedily (its derived weight is 1: all its steps are about as fast), so that
    // each search is quick and the rule on executed steps, not the one on seconds, is what
    // stops it.
    let mut settings = PlannerSettings::default();
    settings.model.weight = 8.0;
    let stalled = Unicycle { stalled: true, ..Unicycle::new(7) };
    let (_, planned) = plan_with(stalled, settings);
    let s = &planned.solution;
    let steps = settings.model.stuck_steps;
    assert!(matches!(s.status, PlannerStatus::Stuck { .. }), "{:?} after {} executions", s.status, s.rollouts);
    assert_eq!(s.stop, Some(mtran_rrt::Stop::Stuck));
    assert!(
        s.rollouts >= steps && s.rollouts < 200,
        "stopped at {} executions, the limit is 200: {:?}",
        s.rollouts,
        s.reason
    );
    let why = s.reason.as_deref().expect("a reason");
    assert!(why.contains("no progress") && why.contains("stuck_steps"), "{why}");
    // Its path ends at the vertex nearest the goal (here the start: it never moved).
    assert_eq!(s.path, vec![0], "{why}");
    // The moving unicycle is never stuck on the same problem.
    let (_, moving) = plan(7);
    assert_eq!(moving.solution.status, PlannerStatus::Exact);
}

#[test]
fn the_default_weight_is_derived_from_the_models_steps_and_a_set_one_is_kept() {
    use mtran_rrt::lattice::Primitive;
    use mtran_rrt::model::derived_weight;
    // Lengths 1, 1, 2, 2 and 8: the pace is the 75th percentile, 2; the fastest step 8.
    let p = |len: f64| Primitive { input: 0, next: 1, motion: [len, 0.0, 0.0], cost: 2.0 };
    let ps: Vec<Primitive> = [1.0, 1.0, 2.0, 2.0, 8.0].into_iter().map(p).collect();
    assert_eq!(derived_weight(ps.iter(), 8.0), 4.0);
    // Never below plain A*, and a model with no steps searches plainly.
    assert_eq!(derived_weight(ps.iter().take(2), 0.5), 1.0);
    assert_eq!(derived_weight(std::iter::empty(), 8.0), 1.0);
    let unicycle = Unicycle::new(7);
    let derived = planner(&unicycle, PlannerSettings::default());
    assert_eq!(PlannerSettings::default().model.weight, 0.0, "derived unless set");
    let w = derived.weight();
    assert!((1.0..=100.0).contains(&w), "{w}");
    let mut settings = PlannerSettings::default();
    settings.model.weight = 3.0;
    assert_eq!(planner(&unicycle, settings).weight(), 3.0);
}

#[test]
fn plain_a_star_on_the_model_finds_a_path_no_longer_than_a_greedier_search() {
    let unicycle = Unicycle::new(7);
    let p = planner(&unicycle, PlannerSettings::default());
    let plain = p.model_path([0.0, 0.0, 0.0], 1.0, 2_000_000, &|| false);
    let greedy = p.model_path([0.0, 0.0, 0.0], 8.0, 2_000_000, &|| false);
    println!("plain {plain:?}, greedy {greedy:?}");
    assert!(plain.reached && greedy.reached && !plain.stopped);
    // 11 u to the goal region (within 1 u of (12, 0)), at most 3 u per step.
    assert!(plain.steps >= 4, "{plain:?}");
    assert!(plain.duration <= greedy.duration, "{plain:?} against {greedy:?}");
    assert!(plain.expansions >= greedy.expansions, "plain A* expands more: {plain:?} against {greedy:?}");
    assert_eq!(plain.duration, plain.steps as f64 * 2.0);
    // Stopped at once, it says so and has not reached.
    let stopped = p.model_path([0.0, 0.0, 0.0], 1.0, 2_000_000, &|| true);
    assert!(stopped.stopped && !stopped.reached, "{stopped:?}");
}

#[test]
fn a_step_that_toppled_is_not_tried_again() {
    // The fast left turn (1.5 u/s, 45 deg/s: the planner's path takes it three times past
    // x = 1 when it does not topple) topples the unicycle once it is past x = 1: unfit,
    // which the model learns. It is tried once; the plan goes on with the other inputs.
    let fastest = Unicycle::new(7).inputs.iter().position(|&i| i == [1.5, 45.0]).expect("the fast left turn");
    let unicycle = Unicycle { topples: Some((fastest, 1.0)), ..Unicycle::new(7) };
    let (_, planned) = plan_with(unicycle, PlannerSettings::default());
    let (solution, data) = (&planned.solution, &planned.data);
    let toppled: Vec<_> = data.discarded.iter().filter(|d| d.reason == "toppled").collect();
    println!("{:?}, {} executions, toppled {toppled:?}", solution.status, solution.rollouts);
    assert_eq!(toppled.len(), 1, "the toppling step is tried once: {toppled:?}");
    assert_eq!(solution.status, PlannerStatus::Exact);
    let path_inputs: Vec<_> = solution.path[1..].iter().map(|&v| data.vertices[v].input).collect();
    let after = solution.path.iter().position(|&v| data.vertices[v].state.x >= 1.0).expect("the path passes x = 1");
    assert!(
        solution.path[after..].iter().skip(1).all(|&v| data.vertices[v].input != Some(fastest)),
        "the toppling input from where it topples: {path_inputs:?}"
    );
}

#[test]
fn a_wall_across_the_whole_field_is_said_at_once() {
    // The wall made as long as the field is high: no way round it on the heuristic's grid.
    let mut unicycle = Unicycle::new(7);
    unicycle.world.obstacles[0].size[1] = 40.0;
    let (_, planned) = plan_with(unicycle, PlannerSettings::default());
    let s = &planned.solution;
    assert!(matches!(s.status, PlannerStatus::Stuck { .. }), "{:?}", s.status);
    assert_eq!(s.rollouts, 0, "nothing executed");
    let why = s.reason.as_deref().expect("a reason");
    assert!(why.contains("no way to the goal"), "{why}");
    assert_eq!(planned.data.count("searches"), Some(0), "nothing searched: {:?}", planned.data.counts);
}

/// The width of the gap of [`through_a_gap`], u.
const GAP: f64 = 1.05;

/// How far the slip of [`through_a_gap`]'s unicycle turns it off its input, deg/s.
const TURN_SLIP: f64 = 12.0;

/// A unicycle of fifteen inputs (three speeds, five turn rates down to 5 deg/s, so that it
/// can line up with a gap) whose wall, at `x` = 5, is split by a gap [`GAP`] wide at
/// `y` = 0; the wall's two pieces reach the field's edges, so the gap is the only way.
fn through_a_gap() -> Unicycle {
    let mut unicycle = Unicycle::new(7);
    unicycle.inputs = [0.25, 0.5, 1.0].iter().flat_map(|&v| [-20.0, -5.0, 0.0, 5.0, 20.0].map(|w| [v, w])).collect();
    let wall = unicycle.world.obstacles[0];
    let half = (unicycle.world.max[1] - GAP / 2.0) / 2.0;
    unicycle.world.obstacles = [1.0, -1.0]
        .map(|side| mtran_rrt::model::BoxObstacle {
            center: [wall.center[0], side * (GAP / 2.0 + half)],
            size: [wall.size[0], 2.0 * half],
            ..wall
        })
        .to_vec();
    unicycle.rough = None;
    unicycle.turn_slip = TURN_SLIP;
    unicycle
}

#[test]
fn a_walk_that_stalls_at_a_narrow_gap_searches_on_in_physics_and_gets_through() {
    // A gap 1.05 u wide for a unicycle 0.6 u across whose wheels slip (up to 12 deg/s off
    // its turn rate): its model's steps, their spread kept clear of the gap's sides, rarely
    // lead through, and the executed ones drift; the walk stalls in front of the gap and
    // the physics search executes its way on. (The triggers on the clock are set out of
    // reach, so that a loaded machine does not change when it runs.)
    let mut settings = PlannerSettings::default();
    settings.model.physics_rollouts = 240;
    (settings.model.physics_after_seconds, settings.model.stuck_seconds) = (1e6, 1e6);
    let (unicycle, planned) = plan_with(through_a_gap(), settings);
    let (s, data) = (&planned.solution, &planned.data);
    let count = |name: &str| data.count(name).expect("a model planner count");
    println!("{:?} after {} executions: {:?}", s.status, s.rollouts, data.counts);
    assert_eq!(s.status, PlannerStatus::Exact, "{:?}", s.reason);
    assert!(count("physics_searches") >= 1 && count("physics_reached") >= 1, "{:?}", data.counts);
    assert!(count("physics_rollouts") <= count("physics_searches") * settings.model.physics_rollouts);
    assert!(count("physics_rollouts") < s.rollouts, "part of the run's rollouts: {:?}", data.counts);
    // Every vertex, the physics search's branches included, is the execution of its input
    // from its parent: the path replays step by step, valid, through the gap to the goal.
    for (v, vx) in data.vertices.iter().enumerate().skip(1) {
        let (parent, input) = (vx.parent.expect("a parent"), vx.input.expect("an input"));
        match unicycle.execute(&data.vertices[parent].state, input, 2.0, &|| false) {
            Execution::Done { state, verdict: Verdict::Valid, .. } => assert_eq!(state, vx.state, "vertex {v}"),
            _ => panic!("the step to vertex {v} is not valid when executed again"),
        }
    }
    // The same again, vertex for vertex.
    let (_, again) = plan_with(through_a_gap(), settings);
    assert_eq!(again.data.vertices, data.vertices);
    // It is asked for: off by default (held out, it solved fewer problems: BENCHMARKS.md).
    assert_eq!(PlannerSettings::default().model.physics_rollouts, 0);
}

#[test]
fn a_model_that_trusts_few_of_its_held_steps_gets_the_physics_search_by_default() {
    use mtran_rrt::model::UNTRUSTED_HOLD_SHARE;
    let defaults = PlannerSettings::default();
    assert_eq!(defaults.model.untrusted_physics_rollouts, 240);
    // The unicycle of the other tests: its steps spread little, so it is trusted and the
    // physics search stays off unless asked for.
    let grips = Unicycle::new(7);
    let p = planner(&grips, defaults);
    assert!(p.trusted_hold_share() >= UNTRUSTED_HOLD_SHARE, "{}", p.trusted_hold_share());
    assert_eq!(p.physics_budget(), 0);
    // Wheels that slip up to 60 deg/s: every step spreads too far to be trusted.
    let slips = Unicycle { turn_slip: 60.0, ..Unicycle::new(7) };
    let p = planner(&slips, defaults);
    assert!(p.trusted_hold_share() < UNTRUSTED_HOLD_SHARE, "{}", p.trusted_hold_share());
    assert_eq!(p.physics_budget(), 240);
    // physics_rollouts, where set, holds for any model; untrusted_physics_rollouts 0 is off.
    let mut asked = defaults;
    asked.model.physics_rollouts = 100;
    assert_eq!(planner(&slips, asked).physics_budget(), 100);
    assert_eq!(planner(&grips, asked).physics_budget(), 100);
    let mut off = defaults;
    off.model.untrusted_physics_rollouts = 0;
    assert_eq!(planner(&slips, off).physics_budget(), 0);
}

#[test]
fn a_goal_region_whose_middle_is_taken_is_reached_where_the_robot_fits() {
    // A post 0.4 u square on the goal (12, 0), whose tolerance is 1 u: the unicycle (0.3 u
    // in radius) kept 0.2 u from it fits nowhere within the 0.6 u the searches aim at
    // (goal_shrink 0.6), only in a ring of the region beyond. The searches aim at the
    // least larger share of the region where it fits, and the walk ends in the region,
    // clear of the post.
    let mut unicycle = Unicycle::new(7);
    let post = mtran_rrt::model::BoxObstacle { center: [12.0, 0.0], size: [0.4, 0.4], yaw_deg: 0.0, underside: 0.0 };
    unicycle.world.obstacles.push(post);
    let settings = PlannerSettings::default();
    assert_eq!(settings.model.goal_shrink, 0.6);
    let (_, planned) = plan_with(unicycle, settings);
    let s = &planned.solution;
    assert_eq!(s.status, PlannerStatus::Exact, "{:?}", s.reason);
    let end = planned.data.vertices[*s.path.last().expect("a path")].state;
    let d = (end.x - 12.0).hypot(end.y);
    assert!((0.6..=1.0).contains(&d), "ends {d} u from the goal, outside the share the searches aim at");
}

/// The unicycle's executor, keeping a log of every execution: where it started and whether
/// it was accepted.
struct Logged<'a> {
    unicycle: &'a Unicycle,
    log: std::sync::Mutex<Vec<(mtran_rrt::Pose2, bool)>>,
}

impl StepExecutor<mtran_rrt::Pose2> for Logged<'_> {
    type Observation = example::Trace;

    fn execute(
        &self,
        from: &mtran_rrt::Pose2,
        input: usize,
        duration: f64,
        stop: &dyn Fn() -> bool,
    ) -> Execution<mtran_rrt::Pose2, example::Trace> {
        let done = self.unicycle.execute(from, input, duration, stop);
        let valid = matches!(done, Execution::Done { verdict: Verdict::Valid, .. });
        self.log.lock().expect("the log").push((*from, valid));
        done
    }

    fn pose(&self, state: &mtran_rrt::Pose2) -> mtran_rrt::Pose2 {
        *state
    }
}

#[test]
fn a_walk_refused_step_after_step_where_it_stands_steps_back() {
    // Rough ground across the whole field, unknown to the planner: from where the unicycle
    // stands before it, every step it tries is refused. Past `max_escapes` refusals in a row
    // the walk steps back instead of trying every input there.
    let band = BoxObstacle { center: [3.0, 0.0], size: [1.0, 16.0], yaw_deg: 0.0, underside: 0.0 };
    let unicycle = Unicycle { rough: Some(band), ..Unicycle::new(7) };
    let longest_run_refused_in_place = |max_escapes: usize| {
        let mut settings = PlannerSettings::default();
        settings.model.max_escapes = max_escapes;
        // Steps back enough for the whole walk (the default 8 are spent before its end).
        settings.model.max_backtracks = 1000;
        let logged = Logged { unicycle: &unicycle, log: Default::default() };
        let planned = planner_through(&logged, &unicycle, settings).solve(
            mtran_rrt::Pose2::new(0.0, 0.0, 0.0),
            &Termination::iterations(200),
            &mut Events::progress(&mut |_| {}),
        );
        assert_ne!(planned.solution.status, PlannerStatus::Exact, "the band closes the way");
        let (mut longest, mut run, mut last) = (0, 0, None);
        for &(from, valid) in logged.log.lock().expect("the log").iter() {
            run = if valid {
                0
            } else if last == Some(from) {
                run + 1
            } else {
                1
            };
            last = (!valid).then_some(from);
            longest = usize::max(longest, run);
        }
        println!("max_escapes {max_escapes}: {:?}; longest run of refusals in place {longest}", planned.data.counts);
        (longest, planned.data.count("backtracks").expect("a count"))
    };
    let (longest, backtracks) = longest_run_refused_in_place(2);
    assert!(longest <= 3, "at most max_escapes + 1 refusals in a row where it stood, not {longest}");
    assert!(backtracks >= 1, "it stepped back");
    // With the default (16, more than the unicycle's nine inputs) every input is tried there.
    let (longest, _) = longest_run_refused_in_place(16);
    assert!(longest > 3, "{longest}");
}

#[test]
fn a_second_walk_at_a_lower_weight_keeps_the_shorter_path_within_the_runs_limits() {
    // The first walk searches greedily (weight 8); the second walks the problem again from
    // the start with plain A* (improve_weight 1) and is kept where it ends shorter. With the
    // slip of seed 4 it does (with seed 7's, the slip makes the second as long as the first,
    // and it stops once it cannot end shorter).
    let mut greedy = PlannerSettings::default();
    greedy.model.weight = 8.0;
    greedy.model.improve_weight = 0.0;
    let (_, one) = plan_with(Unicycle::new(4), greedy);
    let improving =
        PlannerSettings { model: mtran_rrt::settings::ModelSettings { improve_weight: 1.0, ..greedy.model }, ..greedy };
    let (unicycle, two) = plan_with(Unicycle::new(4), improving);
    let (a, b) = (&one.solution, &two.solution);
    println!(
        "one walk: {} steps, {} executions; two: {} steps, {} executions, {:?}",
        a.path.len() - 1,
        a.rollouts,
        b.path.len() - 1,
        b.rollouts,
        two.data.counts
    );
    assert_eq!(a.status, PlannerStatus::Exact);
    assert_eq!(b.status, PlannerStatus::Exact);
    assert_eq!(one.data.count("improve_rollouts"), None, "one walk only");
    let extra = two.data.count("improve_rollouts").expect("the second walk's executions");
    // The first walk is the same walk; the run's executions are both walks'.
    assert!(extra > 0);
    assert_eq!(b.rollouts, a.rollouts + extra);
    assert_eq!(b.iterations, a.iterations + extra);
    // The second walk's path is kept, and it is shorter.
    assert_eq!(two.data.count("improved"), Some(1), "{:?}", two.data.counts);
    assert!(b.path.len() < a.path.len(), "{} against {} steps", b.path.len() - 1, a.path.len() - 1);
    // It is what was executed: its inputs again from the start give its states, in the goal.
    let mut at = two.data.vertices[0].state;
    for &v in &b.path[1..] {
        let input = two.data.vertices[v].input.expect("a path step has an input");
        match unicycle.execute(&at, input, 2.0, &|| false) {
            Execution::Done { state, verdict: Verdict::Valid, .. } => {
                assert_eq!(state, two.data.vertices[v].state);
                at = state;
            }
            _ => panic!("step to vertex {v} no longer valid"),
        }
    }
    assert!(at.x > 10.5, "ends near the goal: {at:?}");
    // The run's iteration limit counts both walks: with two executions to spare after the
    // first, the second stops there and the first walk's path is kept.
    let limit = a.rollouts + 2;
    let capped = planner(&unicycle, improving).solve(
        mtran_rrt::Pose2::new(0.0, 0.0, 0.0),
        &Termination::iterations(limit),
        &mut Events::progress(&mut |_| {}),
    );
    assert!(capped.solution.rollouts <= limit, "{} executions, the limit is {limit}", capped.solution.rollouts);
    assert_eq!(capped.solution.path.len(), a.path.len());
    assert_eq!(capped.data.count("improved"), Some(0));
}
