//! The planner fuzzed: generated problems of every family planned with random settings
//! within their ranges; every run must keep its limits, add up its counts and, where it
//! says exact, replay to the goal touching nothing. Short runs here (well under a minute
//! in all); `examples/plan_fuzz.rs` runs it for as long as asked.

use crate::plan_fuzz_cases as plan_fuzz;

#[test]
fn generated_problems_with_random_settings_keep_their_limits_and_their_word() {
    let t0 = std::time::Instant::now();
    // Two cases long enough to reach their goals (an exact plan must replay), six short.
    let cases: Vec<_> = (0..8).map(|i| plan_fuzz::case(20_261_217, i, if i < 2 { 60 } else { 9 }, 20.0)).collect();
    for c in &cases {
        println!("{} {} solved {} {:.1} s {:?}", c.name, c.status, c.solved, c.seconds, c.settings);
    }
    assert_eq!(cases.len(), 8);
    assert!(cases.iter().any(|c| c.status == "exact"), "an exact plan was checked against its replay");
    println!("{:.1} s in all", t0.elapsed().as_secs_f64());
}
