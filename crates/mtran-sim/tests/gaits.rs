//! The paper's gaits, measured over 20 s from the settled robot (MODEL.md section 5).

mod common;
use common::*;
use mtran_core::prelude::*;

fn run(name: &str, reversed: bool) -> (f64, f64, f64, bool) {
    let mut p = preset(name);
    if reversed {
        p = p.reversed();
    }
    let r = sim().rollout(settled(), &p, 20.0).unwrap();
    let (f, l, t) = displacement(&r);
    println!(
        "{name} reversed={reversed}: forward {f:.2} u, lateral {l:.2} u, heading {t:.1} deg, invalid {:?}",
        r.invalid
    );
    (f, l, t, r.invalid == Some(mtran_sim::Invalid::Tipped))
}

/// The snake wave of Fig. 5 goes toward +x, and with phases reversed toward -x, roughly
/// straight.
#[test]
fn fig5_goes_forward_and_reversed_goes_back() {
    let (f, l, t, tipped) = run("fig5", false);
    assert!(f > 0.5 && l.abs() <= 0.4 * f && t.abs() <= 20.0 && !tipped);
    let (f, l, t, tipped) = run("fig5", true);
    assert!(f < -0.5 && l.abs() <= 0.4 * -f && t.abs() <= 20.0 && !tipped);
}

/// The floors for the straight gaits. Not met yet: fig5 measures about +0.9 u in 20 s
/// (floor 3 u), fig6 about +0.3 u (floor 1 u); see BENCHMARKS.md.
#[test]
#[ignore = "not met yet: fig5 +0.9 u against 3 u, fig6 +0.3 u against 1 u"]
fn straight_gaits_meet_their_floors() {
    for (name, floor, lat) in [("fig5", 3.0, 0.4), ("fig6", 1.0, 0.5)] {
        for rev in [false, true] {
            let (f, l, t, tipped) = run(name, rev);
            let f = if rev { -f } else { f };
            assert!(f >= floor && l.abs() <= lat * f && t.abs() <= 20.0 && !tipped, "{name} rev {rev}");
        }
    }
}

/// The turning gaits of Figs. 7-8: heading changes by 20 deg or more in 20 s.
#[test]
#[ignore = "not met yet: see BENCHMARKS.md for the measured heading changes"]
fn turning_gaits_turn() {
    for name in ["fig7", "fig8"] {
        let (_, _, t, tipped) = run(name, false);
        assert!(t.abs() >= 20.0 && !tipped, "{name}: {t}");
    }
}

/// Table I can turn the robot both ways in each stance: 4 s from the settled flat robot, one
/// input turns it left (heading up) and one right, by 5 degrees or more, without tipping.
/// The inputs were picked from a survey of all 2160 (`examples/survey.rs`, BENCHMARKS.md);
/// what sets the direction is the sign of the phases together with `phi4`.
#[test]
fn table1_turns_both_ways_in_each_stance() {
    let set = InputSet::table1();
    // (stance, index, turns left?)
    let cases = [("flat", 1910, true), ("flat", 1862, false), ("legged", 2114, true), ("legged", 2105, false)];
    for (stance, index, left) in cases {
        let p = set.get(index).unwrap();
        let legged = p.beta()[3] > 0.0;
        assert_eq!(legged, stance == "legged", "input {index} is not in the {stance} stance: {p:?}");
        let r = sim().rollout(settled(), &p, 4.0).unwrap();
        let (_, _, turn) = displacement(&r);
        println!("{stance} input {index}: heading change {turn:.1} deg, {p:?}");
        assert!(r.invalid.is_none(), "{stance} input {index}: {:?}", r.invalid);
        if left {
            assert!(turn >= 5.0, "{stance} input {index} should turn left: {turn:.1} deg");
        } else {
            assert!(turn <= -5.0, "{stance} input {index} should turn right: {turn:.1} deg");
        }
    }
}
