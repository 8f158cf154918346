//! The model planner on a system that is not M-TRAN: the unicycle of
//! `examples/unicycle_model.rs`, run here as a test.

#[path = "../examples/unicycle_model.rs"]
mod example;

use example::plan;
use mtran_rrt::PlannerStatus;
use mtran_rrt::model::{Execution, StepExecutor, Verdict};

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
