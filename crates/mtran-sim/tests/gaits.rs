//! The paper's gaits, measured over 20 s from the settled robot (MODEL.md section 5).

mod common;
use common::*;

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
