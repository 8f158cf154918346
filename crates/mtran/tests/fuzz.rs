//! The readers and validators under mutated and random RON: scenarios (read, checked, built,
//! the robot settled where they build), robot descriptions and input sets give a value or a
//! typed error, never a panic or a hang.

use crate::mutate::{EXTREMES, Edit, TOKENS, mutate, numbers, replace};
use mtran::model::MotionModel;
use mtran::mtran_core::input_set::{InputSet, MAX_INPUTS, TABLE1_RON};
use mtran::mtran_core::robot::{NINE_MODULE_RON, Robot, RobotDescription};
use mtran::{Scenario, Start, System};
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

fn builtin_bytes() -> &'static Vec<u8> {
    static B: std::sync::OnceLock<Vec<u8>> = std::sync::OnceLock::new();
    B.get_or_init(|| MotionModel::builtin().unwrap().unwrap().to_bytes())
}

fn table1() -> Vec<mtran::mtran_core::params::CoherentParams> {
    InputSet::table1().iter().collect()
}

fn scenario(text: &str) {
    let Ok(s) = Scenario::from_ron(text, "fuzz.ron") else { return };
    let Ok(system) = System::new(s) else { return };
    let _ = system.start(Start::Scenario);
}

fn robot(text: &str) {
    if let Ok(d) = RobotDescription::from_ron(text, "fuzz.ron") {
        let _ = Robot::new(d);
    }
}

fn inputs(text: &str) {
    if let Ok(set) = InputSet::from_ron(text, "fuzz.ron") {
        assert!(set.len() <= MAX_INPUTS);
        let _ = set.get(set.len().saturating_sub(1));
    }
}

fn edits() -> impl Strategy<Value = Vec<Edit>> {
    let insert = prop_oneof![
        prop::sample::select(TOKENS).prop_map(str::to_string),
        "[ -~]{0,8}",
        any::<f64>().prop_map(|v| format!("{v:?}")),
    ];
    prop::collection::vec((0.0..1.0f64, 0usize..24, insert), 1..6)
}

#[test]
fn every_number_of_the_shipped_files_replaced_by_an_extreme_value() {
    let fig11 = fig11();
    let checks: [fn(&str); 3] = [scenario, robot, inputs];
    for (text, check) in [fig11.as_str(), NINE_MODULE_RON, TABLE1_RON].into_iter().zip(checks) {
        for r in numbers(text) {
            for v in EXTREMES {
                check(&replace(text, &r, v));
            }
        }
    }
}

#[test]
fn deeply_nested_and_huge_inputs_are_errors_not_crashes() {
    let nested = format!("{}{}", "(".repeat(100_000), ")".repeat(100_000));
    scenario(&nested);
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

proptest! {
    // A fixed seed: the suite runs the same cases every time (the fuzz example explores).
    #![proptest_config(ProptestConfig {
        cases: 128,
        rng_seed: prop::test_runner::RngSeed::Fixed(1),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn mutated_scenarios_never_panic(e in edits()) {
        scenario(&mutate(&fig11(), &e));
    }

    #[test]
    fn mutated_robot_descriptions_never_panic(e in edits()) {
        robot(&mutate(NINE_MODULE_RON, &e));
    }

    #[test]
    fn mutated_input_sets_never_panic(e in edits()) {
        inputs(&mutate(TABLE1_RON, &e));
    }

    #[test]
    fn damaged_model_files_never_panic(cuts in prop::collection::vec((0.0f64..1.0, any::<u8>()), 1..6), len in 0.0f64..1.0) {
        // Bytes of the shipped model with a few bytes changed and the end cut off: a typed
        // error, or a model that the fit check refuses or accepts, never a panic.
        let mut bytes = builtin_bytes().clone();
        for (at, b) in cuts {
            let i = (at * bytes.len() as f64) as usize % bytes.len();
            bytes[i] = b;
        }
        bytes.truncate(((len * 1.2).min(1.0) * bytes.len() as f64) as usize);
        if let Ok(m) = MotionModel::from_bytes(&bytes, Path::new("fuzz.mtm")) {
            let _ = m.check_fits(&table1(), 2.0, Path::new("fuzz.mtm"));
        }
    }

    #[test]
    fn random_text_never_panics(t in "[ -~\n]{0,200}") {
        scenario(&t);
        robot(&t);
        inputs(&t);
    }
}
