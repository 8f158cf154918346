//! Robot descriptions and input sets from mutated and random RON: the parsers and validators
//! return a value or a typed error, never panic.

use mtran_core::input_set::{InputSet, TABLE1_RON};
use mtran_core::robot::{NINE_MODULE_RON, Robot, RobotDescription};
use proptest::prelude::*;

/// Tokens that make RON interesting: brackets, separators, extreme and bad numbers, names of
/// the schema's enums and parameters, right and wrong.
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
    "1",
    "18446744073709551616",
    "A",
    "B",
    "End",
    "SidePlus",
    "Top",
    "alpha1",
    "beta6",
    "phi5",
    "phi0",
    "beta7",
    "omega",
    "Some(",
    "None",
    "Tied",
    "Union",
    "name",
    "\u{feff}",
    "\u{0}",
];

/// One edit: where (a fraction of the text), how much to delete, what to insert.
fn edits() -> impl Strategy<Value = Vec<(f64, usize, String)>> {
    let insert = prop_oneof![
        prop::sample::select(TOKENS).prop_map(str::to_string),
        "[ -~]{0,8}",
        any::<f64>().prop_map(|v| format!("{v:?}")),
    ];
    prop::collection::vec((0.0..1.0f64, 0usize..24, insert), 1..6)
}

/// `text` with the edits applied (positions snapped to character boundaries).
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

/// Every number in `text` replaced, one at a time, by each of these values.
const EXTREMES: &[&str] = &["NaN", "inf", "-inf", "1e308", "-1e308", "0", "-1", "1e-320", "90.0000001", "1e9"];

fn numbers(text: &str) -> Vec<std::ops::Range<usize>> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let starts = b[i].is_ascii_digit() && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'));
        if starts {
            let s = if i > 0 && b[i - 1] == b'-' { i - 1 } else { i };
            let mut e = i;
            while e < b.len() && (b[e].is_ascii_digit() || b[e] == b'.' || b[e] == b'e') {
                e += 1;
            }
            out.push(s..e);
            i = e;
        } else {
            i += 1;
        }
    }
    out
}

fn robot(text: &str) {
    if let Ok(d) = RobotDescription::from_ron(text, "fuzz.ron") {
        let _ = Robot::new(d);
    }
}

fn inputs(text: &str) {
    if let Ok(set) = InputSet::from_ron(text, "fuzz.ron") {
        assert!(set.len() <= mtran_core::input_set::MAX_INPUTS);
        let _ = set.get(set.len().saturating_sub(1));
    }
}

#[test]
fn every_number_of_the_shipped_files_replaced_by_an_extreme_value() {
    for (text, check) in [(NINE_MODULE_RON, robot as fn(&str)), (TABLE1_RON, inputs)] {
        for r in numbers(text) {
            for v in EXTREMES {
                let mut t = text.to_string();
                t.replace_range(r.clone(), v);
                check(&t);
            }
        }
    }
}

proptest! {
    #[test]
    fn mutated_robot_descriptions_never_panic(e in edits()) {
        robot(&mutate(NINE_MODULE_RON, &e));
    }

    #[test]
    fn mutated_input_sets_never_panic(e in edits()) {
        inputs(&mutate(TABLE1_RON, &e));
    }

    #[test]
    fn random_text_never_panics(t in "[ -~\n]{0,200}") {
        robot(&t);
        inputs(&t);
    }
}

#[test]
fn deeply_nested_and_huge_input_sets_are_errors_not_crashes() {
    let nested = format!("{}{}", "(".repeat(100_000), ")".repeat(100_000));
    robot(&nested);
    inputs(&nested);
    // 10^7 inputs: a clear error, not an enumeration that exhausts memory.
    let axis = |p: &str| {
        format!("(name: \"{p}\", choices: Tied(params: [\"{p}\"], values: [[0],[1],[2],[3],[4],[5],[6],[7],[8],[9]]))")
    };
    let names = ["alpha1", "alpha2", "alpha3", "alpha4", "alpha5", "alpha6", "beta1"];
    let rest = r#"(name: "rest", choices: Tied(params: ["beta2","beta3","beta4","beta5","beta6","phi1","phi2","phi3","phi4","phi5","omega"], values: [[0]]))"#;
    let text = format!("InputSet(axes: [{}, {rest}])", names.map(axis).join(", "));
    let err = InputSet::from_ron(&text, "big.ron").unwrap_err();
    assert!(err.to_string().contains("10000000 inputs"), "{err}");
}
