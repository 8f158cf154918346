//! Scenarios from mutated RON: reading, checking and building them (and settling the robot
//! where they build) gives a value or a typed error, never a panic.

use mtran::{Scenario, System};
use proptest::prelude::*;
use std::path::Path;

/// fig11 with a physics section, so that its numbers are mutated too.
fn fig11() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig11_obstacle_front.ron");
    let text = std::fs::read_to_string(path).unwrap();
    let end = text.rfind(')').unwrap();
    let physics = "    physics: (dt: 0.003333, sample_rate: 20, tip_angle_deg: 60, max_speed: 5, gain: 10),\n";
    format!("{}{physics}{}", &text[..end], &text[end..])
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "[",
    "]",
    ",",
    ":",
    "\"",
    "NaN",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "1e-320",
    "-0",
    "0",
    "-1",
    "1e9",
    "18446744073709551616",
    "Builtin(\"ten_module\")",
    "File(\"nope.ron\")",
    "Some(",
    "None",
    "planner",
    "bogus",
    "threads",
    "candidates",
    "\u{feff}",
];

fn edits() -> impl Strategy<Value = Vec<(f64, usize, String)>> {
    let insert = prop_oneof![
        prop::sample::select(TOKENS).prop_map(str::to_string),
        "[ -~]{0,8}",
        any::<f64>().prop_map(|v| format!("{v:?}")),
    ];
    prop::collection::vec((0.0..1.0f64, 0usize..24, insert), 1..5)
}

fn mutate(text: &str, edits: &[(f64, usize, String)]) -> String {
    let mut t = text.to_string();
    for (at, delete, insert) in edits {
        let mut i = ((t.len() as f64) * at) as usize;
        while !t.is_char_boundary(i) {
            i -= 1;
        }
        let mut j = (i + delete).min(t.len());
        while !t.is_char_boundary(j) {
            j += 1;
        }
        t.replace_range(i..j, insert);
    }
    t
}

/// Reads, checks and builds `text`; settles the robot where it builds.
fn scenario(text: &str) {
    let Ok(s) = Scenario::from_ron(text, "fuzz.ron") else { return };
    let Ok(system) = System::new(s) else { return };
    let _ = system.start();
}

#[test]
fn every_number_of_fig11_replaced_by_an_extreme_value() {
    let text = fig11();
    let b = text.as_bytes();
    let mut i = 0;
    let mut cases = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')) {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut e = i;
            while e < b.len() && (b[e].is_ascii_digit() || b[e] == b'.' || b[e] == b'e') {
                e += 1;
            }
            for v in ["NaN", "inf", "-1e308", "1e308", "0", "-5", "1e-9", "1e9", "100000000"] {
                let mut t = text.clone();
                t.replace_range(s..e, v);
                scenario(&t);
                cases += 1;
            }
            i = e;
        } else {
            i += 1;
        }
    }
    assert!(cases > 100, "{cases} cases");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]
    #[test]
    fn mutated_scenarios_never_panic(e in edits()) {
        scenario(&mutate(&fig11(), &e));
    }
}
