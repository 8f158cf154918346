//! The planner settings as users write and give them: scenario files flat or in sections,
//! unknown fields with their line, and every declared parameter as a `plan` flag and a sweep
//! override, each refused just outside its range with the range named.

use mtran::Scenario;
use mtran::bench::BenchSpec;
use mtran::mtran_rrt::settings::table::{Range, Type};
use mtran::mtran_rrt::{PARAMS, Param, PlannerKind, PlannerSettings};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn with_planner(planner: &str) -> String {
    let text = std::fs::read_to_string(root().join("scenarios/open_field.ron")).unwrap();
    text.replace("planner: (seed: 1)", &format!("planner: {planner}"))
}

/// A value just outside the parameter's range, as text (`None` where the range's end is
/// the type's own, as a seed's).
fn outside(p: &Param) -> Option<String> {
    let Range { min, min_open, max, .. } = p.range?;
    match p.ty {
        Type::Int if min >= 1.0 => Some(format!("{}", min as u64 - 1)),
        Type::Int if max < u64::MAX as f64 => Some(format!("{}", max as u64 + 1)),
        Type::Float if min_open => Some(format!("{min}")),
        Type::Float => Some(format!("{}", min - 0.5)),
        _ => None,
    }
}

#[test]
fn every_shipped_scenario_and_baseline_file_still_parses_and_flat_and_sectioned_agree() {
    let mut files: Vec<PathBuf> =
        std::fs::read_dir(root().join("scenarios")).unwrap().map(|e| e.unwrap().path()).collect();
    files.extend(std::fs::read_dir(root().join("benches/baseline")).unwrap().map(|e| e.unwrap().path()));
    let mut parsed = 0;
    for f in files.iter().filter(|f| f.extension().is_some_and(|e| e == "ron")) {
        Scenario::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        parsed += 1;
    }
    assert!(parsed >= 10, "{parsed} files");
    let flat =
        Scenario::from_ron(&with_planner("(kind: Rrt, seed: 4, candidates: 6, weight: 2.5)"), "flat.ron").unwrap();
    let nested = Scenario::from_ron(
        &with_planner("(kind: Rrt, termination: (seed: 4), rrt: (candidates: 6), model: (weight: 2.5))"),
        "nested.ron",
    )
    .unwrap();
    assert_eq!(flat.planner, nested.planner);
    assert_eq!(flat.planner.kind, PlannerKind::Rrt);
    assert_eq!((flat.planner.termination.seed, flat.planner.rrt.candidates, flat.planner.model.weight), (4, 6, 2.5));
    // What plan.json shows (the settings in sections) reads back as the same settings.
    let json = serde_json::to_string(&flat.planner).unwrap();
    assert!(json.contains("\"termination\":{") && json.contains("\"rrt\":{") && json.contains("\"model\":{"), "{json}");
    let back: PlannerSettings = serde_json::from_str(&json).unwrap();
    assert_eq!(back, flat.planner);
}

#[test]
fn an_unknown_or_misplaced_field_names_its_line() {
    let text = with_planner("(\n        seed: 1,\n        wieght: 4.0,\n    )");
    let e = Scenario::from_ron(&text, "typo.ron").unwrap_err().to_string();
    let line = text.lines().position(|l| l.contains("wieght")).unwrap() + 1;
    assert!(e.contains(&format!("typo.ron:{line}:")) && e.contains("wieght"), "{e}");
    // A parameter in another section's place is unknown there.
    let text = with_planner("(\n        rrt: (weight: 4.0),\n    )");
    let e = Scenario::from_ron(&text, "misplaced.ron").unwrap_err().to_string();
    let line = text.lines().position(|l| l.contains("rrt: (weight")).unwrap() + 1;
    assert!(e.contains(&format!("misplaced.ron:{line}:")) && e.contains("weight"), "{e}");
}

#[test]
fn every_declared_parameter_is_a_plan_flag_and_a_sweep_override_refused_just_outside_its_range() {
    let help = Command::new(env!("CARGO_BIN_EXE_plan")).arg("--help").output().unwrap();
    let help = String::from_utf8_lossy(&help.stdout).into_owned();
    let sweep = std::fs::read_to_string(root().join("benches/sweeps/tiny.ron")).unwrap();
    let mut refused = 0;
    for p in PARAMS {
        let flag = format!("--{}", p.name.replace('_', "-"));
        assert!(help.contains(&flag), "`plan --help` lists {flag}");
        let Some(bad) = outside(p) else { continue };
        // The plan command refuses it before the robot settles, naming the range.
        let out = Command::new(env!("CARGO_BIN_EXE_plan"))
            .args(["scenarios/open_field.ron", &flag, &bad, "--out"])
            .arg(std::env::temp_dir().join("mtran-settings-test-never-written"))
            .current_dir(root())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{flag} {bad}: {err}");
        assert!(err.contains(p.name) && err.contains(&p.range_text()), "{flag} {bad}: {err}");
        // A sweep that sets it for every run is refused when read, naming the range.
        let value = if p.ty == Type::Float && !bad.contains('.') { format!("{bad}.0") } else { bad.clone() };
        let text = sweep.replacen("seeds:", &format!("{}: Some({value}),\n    seeds:", p.name), 1);
        let path = std::env::temp_dir().join(format!("mtran-settings-{}-{}.ron", p.name, std::process::id()));
        std::fs::write(&path, &text).unwrap();
        let e = BenchSpec::load(&path).unwrap_err().to_string();
        std::fs::remove_file(&path).ok();
        assert!(e.contains(p.name) && e.contains(&p.range_text()), "sweep {}: {e}", p.name);
        refused += 1;
    }
    assert!(refused >= 18, "{refused} parameters refused just outside their range");
}
