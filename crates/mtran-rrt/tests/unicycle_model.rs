//! The model planner on a system that is not M-TRAN: the unicycle of
//! `examples/unicycle_model.rs`, run here as a test.

#[path = "../examples/unicycle_model.rs"]
mod example;

use example::{Unicycle, plan, plan_with};
use mtran_rrt::model::{Execution, StepExecutor, Verdict};
use mtran_rrt::{PlannerSettings, PlannerStatus};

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
    let settings = PlannerSettings::default();
    let stalled = Unicycle { stalled: true, ..Unicycle::new(7) };
    let (_, planned) = plan_with(stalled, settings);
    let s = &planned.solution;
    let steps = settings.model.stuck_steps;
    assert!(matches!(s.status, PlannerStatus::Stuck { .. }), "{:?} after {} executions", s.status, s.rollouts);
    assert_eq!(s.stop, Some(mtran_rrt::Stop::Stuck));
    assert!(s.rollouts >= steps && s.rollouts < 200, "stopped at {} executions, the limit is 200", s.rollouts);
    let why = s.reason.as_deref().expect("a reason");
    assert!(why.contains("no progress") && why.contains("stuck_steps"), "{why}");
    // Its path ends at the vertex nearest the goal (here the start: it never moved).
    assert_eq!(s.path, vec![0], "{why}");
    // The moving unicycle is never stuck on the same problem.
    let (_, moving) = plan(7);
    assert_eq!(moving.solution.status, PlannerStatus::Exact);
}
