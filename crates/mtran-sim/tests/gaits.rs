//! The paper's gaits, measured over 20 s from the settled robot (MODEL.md section 5).

use crate::common::*;
use mtran_core::prelude::*;
use mtran_sim::RolloutOptions;

fn run(name: &str, reversed: bool) -> (f64, f64, f64, bool) {
    let mut p = preset(name);
    if reversed {
        p = p.reversed();
    }
    let r = sim().rollout(settled(), &p, 20.0, &RolloutOptions::default()).unwrap();
    let (f, l, t) = displacement(&r);
    println!(
        "{name} reversed={reversed}: forward {f:.2} u, lateral {l:.2} u, heading {t:.1} deg, invalid {:?}",
        r.invalid
    );
    (f, l, t, r.invalid == Some(mtran_sim::Invalid::Tipped))
}

/// Checks the floors for a straight gait: at least `floor` u along the start heading
/// (backward when reversed), lateral drift at most `lat` times that, heading within 20 deg,
/// not tipped.
fn straight(name: &str, reversed: bool, floor: f64, lat: f64) {
    let (f, l, t, tipped) = run(name, reversed);
    let f = if reversed { -f } else { f };
    assert!(f >= floor, "{name} reversed={reversed}: {f:.2} u, floor {floor}");
    assert!(l.abs() <= lat * f, "{name} reversed={reversed}: lateral {l:.2} u for {f:.2} u");
    assert!(t.abs() <= 20.0 && !tipped, "{name} reversed={reversed}: heading {t:.1} deg, tipped {tipped}");
}

/// The snake wave of Fig. 5 goes toward +x, at least 3 u in 20 s, roughly straight.
#[test]
fn fig5_snake_goes_forward() {
    straight("fig5", false, 3.0, 0.4);
}

/// Fig. 5 with its phases reversed goes toward -x.
#[test]
fn fig5_reversed_goes_back() {
    straight("fig5", true, 3.0, 0.4);
}

/// The four-legged walk of Fig. 6 goes toward +x, at least 1 u in 20 s.
#[test]
fn fig6_walk_goes_forward() {
    straight("fig6", false, 1.0, 0.5);
}

/// Fig. 6 reversed goes toward -x, at least 1 u in 20 s. (With one PGS sweep per solver
/// iteration it did not: the 5 deg gait needs the contacts solved to convergence, BENCHMARKS.md.)
#[test]
fn fig6_reversed_walks_back() {
    straight("fig6", true, 1.0, 0.5);
}

/// The turning gaits of Figs. 7-8: the heading changes by 20 deg or more in 20 s, the
/// other way round when reversed, without tipping.
#[test]
fn turning_gaits_turn_and_reversed_turn_the_other_way() {
    for name in ["fig7", "fig8"] {
        let (_, _, t, tipped) = run(name, false);
        let (_, _, tr, tipped_r) = run(name, true);
        assert!(t.abs() >= 20.0 && !tipped, "{name}: {t:.1} deg");
        assert!(tr.abs() >= 20.0 && !tipped_r, "{name} reversed: {tr:.1} deg");
        assert!(t.signum() != tr.signum(), "{name}: {t:.1} deg, reversed {tr:.1} deg");
    }
}

/// Table I can turn the robot both ways in each stance: 4 s from the settled flat robot, one
/// input turns it left (heading up) and one right, by 15 degrees or more, without tipping.
/// The inputs were picked from a survey of all 2160 (`examples/survey.rs`, BENCHMARKS.md);
/// what sets the direction is the sign of the phases (with `alpha5,6 = 5` and `beta5,6 = -80, 80`).
#[test]
fn table1_turns_both_ways_in_each_stance() {
    let set = InputSet::table1();
    // (stance, index, turns left?)
    let cases = [("flat", 440, true), ("flat", 1895, false), ("legged", 2102, true), ("legged", 2114, false)];
    for (stance, index, left) in cases {
        let p = set.get(index).unwrap();
        let legged = p.stance().is_legged();
        assert_eq!(legged, stance == "legged", "input {index} is not in the {stance} stance: {p:?}");
        let r = sim().rollout(settled(), &p, 4.0, &RolloutOptions::default()).unwrap();
        let (_, _, turn) = displacement(&r);
        println!("{stance} input {index}: heading change {turn:.1} deg, {p:?}");
        assert!(r.invalid.is_none(), "{stance} input {index}: {:?}", r.invalid);
        if left {
            assert!(turn >= 15.0, "{stance} input {index} should turn left: {turn:.1} deg");
        } else {
            assert!(turn <= -15.0, "{stance} input {index} should turn right: {turn:.1} deg");
        }
    }
}

/// The model's step is coarse (`SimConfig::default()`), so its gaits are checked against the
/// fixed fine reference (`SimConfig::reference()`, 1/1200 s): 20 s of fig5 within 10% of the
/// reference's forward displacement and fig6 within 25%, the same way.
#[test]
fn the_straight_gaits_match_the_fine_reference() {
    let fine =
        mtran_sim::Simulator::new(Robot::nine_module(), mtran_sim::SimConfig::reference(), vec![], None).unwrap();
    let fine_start = fine.settle(mtran_sim::Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    for (name, tolerance) in [("fig5", 0.10), ("fig6", 0.25)] {
        let p = preset(name);
        let (model, _, _) = displacement(&sim().rollout(settled(), &p, 20.0, &RolloutOptions::default()).unwrap());
        let (reference, _, _) = displacement(&fine.rollout(&fine_start, &p, 20.0, &RolloutOptions::default()).unwrap());
        let off = (model - reference) / reference.abs();
        println!("{name}: {model:.2} u, reference {reference:.2} u ({:+.1}%)", 100.0 * off);
        assert!(reference > 0.0 && off.abs() <= tolerance, "{name}: {model:.2} u against {reference:.2} u");
    }
}
