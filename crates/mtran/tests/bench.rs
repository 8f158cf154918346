//! The `bench` command on a tiny sweep: OMPL's benchmark log read back by a reader that
//! follows OMPL's documented format, one CSV row per run, and a second invocation that finds
//! every run done.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One planner block of an OMPL benchmark log.
#[derive(Debug)]
struct Planner {
    name: String,
    common: Vec<String>,
    properties: Vec<(String, String)>,
    runs: Vec<Vec<Option<String>>>,
}

/// Reads an OMPL benchmark log as OMPL's format document and statistics script describe it:
/// the required header lines in order, an optional enum section, the planner count, then per
/// planner its name, common properties, per-run properties (name and type), runs (values
/// each followed by `"; "`, empty for missing) and a closing `.`.
fn read_ompl_log(text: &str) -> (BTreeMap<String, String>, Vec<Planner>) {
    let mut lines = text.lines().peekable();
    let mut header = BTreeMap::new();
    let next = |lines: &mut std::iter::Peekable<std::str::Lines>| lines.next().expect("the log ends early").to_string();
    let first = next(&mut lines);
    if first.split_whitespace().nth(1) == Some("version") {
        header.insert("version".into(), first);
    } else {
        panic!("expected a version line, got {first:?}");
    }
    let exp = next(&mut lines);
    assert!(exp.starts_with("Experiment "), "{exp}");
    header.insert("experiment".into(), exp.split_whitespace().last().unwrap().into());
    let host = next(&mut lines);
    assert!(host.starts_with("Running on "), "{host}");
    let date = next(&mut lines);
    assert!(date.starts_with("Starting at "), "{date}");
    assert_eq!(next(&mut lines), "<<<|");
    let mut setup = Vec::new();
    loop {
        let l = next(&mut lines);
        if l == "|>>>" {
            break;
        }
        setup.push(l);
    }
    header.insert("setup".into(), setup.join("\n"));
    for (suffix, key) in [
        (" is the random seed", "seed"),
        (" seconds per run", "time limit"),
        (" MB per run", "memory limit"),
        (" runs per planner", "run count"),
        (" seconds spent to collect the data", "total time"),
    ] {
        let l = next(&mut lines);
        let v = l.strip_suffix(suffix).unwrap_or_else(|| panic!("expected `<x>{suffix}`, got {l:?}"));
        v.parse::<f64>().unwrap_or_else(|_| panic!("{key}: {v:?} is not a number"));
        header.insert(key.into(), v.into());
    }
    let mut l = next(&mut lines);
    if let Some(n) = l.strip_suffix(" enum type").or_else(|| l.strip_suffix(" enum types")) {
        for _ in 0..n.parse::<usize>().unwrap() {
            let e = next(&mut lines);
            header.insert(format!("enum {}", e.split('|').next().unwrap()), e);
        }
        l = next(&mut lines);
    }
    let n: usize =
        l.strip_suffix(" planners").unwrap_or_else(|| panic!("expected `<n> planners`, got {l:?}")).parse().unwrap();
    let mut planners = Vec::new();
    for _ in 0..n {
        let name = next(&mut lines);
        let k: usize = next(&mut lines).strip_suffix(" common properties").unwrap().parse().unwrap();
        let common = (0..k).map(|_| next(&mut lines)).collect();
        let m: usize = next(&mut lines).strip_suffix(" properties for each run").unwrap().parse().unwrap();
        let properties = (0..m)
            .map(|_| {
                let p = next(&mut lines);
                let (name, ty) = p.rsplit_once(' ').unwrap();
                assert!(["BOOLEAN", "INTEGER", "REAL", "ENUM", "STRING"].contains(&ty), "{p}");
                (name.to_string(), ty.to_string())
            })
            .collect::<Vec<_>>();
        let r: usize = next(&mut lines).strip_suffix(" runs").unwrap().parse().unwrap();
        let runs = (0..r)
            .map(|_| {
                let l = next(&mut lines);
                assert!(l.ends_with("; "), "every value is followed by `; `: {l:?}");
                let v: Vec<Option<String>> =
                    l.split("; ").take(m).map(|x| (!x.is_empty()).then(|| x.to_string())).collect();
                assert_eq!(v.len(), m, "{l:?}");
                v
            })
            .collect();
        assert_eq!(next(&mut lines), ".");
        planners.push(Planner { name, common, properties, runs });
    }
    assert!(lines.next().is_none(), "nothing after the last planner");
    (header, planners)
}

fn bench(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_bench")).args(args).current_dir(root()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn a_tiny_sweep_writes_ompl_logs_a_csv_and_resumes() {
    let out = std::env::temp_dir().join(format!("mtran-bench-test-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let spec = "benches/sweeps/tiny.ron";
    let (code, err) = bench(&[spec, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");

    let log = std::fs::read_to_string(out.join("open_field.log")).unwrap();
    let (header, planners) = read_ompl_log(&log);
    assert_eq!(header["experiment"], "tiny_open_field");
    assert_eq!(header["run count"], "2");
    assert_eq!(header["seed"], "1");
    // The scenario's own time limit (300 s) stands: the sweep sets none.
    assert_eq!(header["time limit"], "300");
    let names: Vec<&str> = planners.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["control_model", "control_rrt"]);
    for p in &planners {
        let props: Vec<&str> = p.properties.iter().map(|(n, _)| n.as_str()).collect();
        for want in ["time", "solved", "solution length", "graph states", "rollouts", "path steps", "replay confirmed"]
        {
            assert!(props.contains(&want), "{}: {want} missing from {props:?}", p.name);
        }
        assert_eq!(p.runs.len(), 2, "{}: two seeds", p.name);
        let col = |name: &str| props.iter().position(|&n| n == name).unwrap();
        for run in &p.runs {
            // The sweep's limit of three iterations holds; a path step is a rollout made.
            let rollouts: usize = run[col("rollouts")].as_deref().unwrap().parse().unwrap();
            let iterations: usize = run[col("iterations")].as_deref().unwrap().parse().unwrap();
            let steps: usize = run[col("path steps")].as_deref().unwrap().parse().unwrap();
            assert!(iterations <= 3, "{}: {iterations} iterations", p.name);
            assert!(steps <= rollouts && rollouts >= 1, "{}: {steps} steps, {rollouts} rollouts", p.name);
            assert_eq!(run[col("solved")].as_deref(), Some("0"), "three iterations do not reach the goal");
        }
    }
    assert_eq!(planners[0].common, ["settings = the scenario's own"]);
    assert!(planners[1].common.contains(&"kind = Rrt".to_string()), "{:?}", planners[1].common);
    assert!(planners[1].common.contains(&"candidates = 4".to_string()));

    // The CSV: a header and one row per run, the same rollouts as the log.
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 1 + 4);
    let head = &rows[0];
    let at = |name: &str| head.iter().position(|&h| h == name).unwrap();
    for r in &rows[1..] {
        assert_eq!(r.len(), head.len());
        assert_eq!(r[at("scenario")], "open_field");
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).unwrap();
    assert!(summary.contains("| open_field | model | 0/2 | - | - | - |"), "{summary}");
    assert!(summary.contains("| open_field | rrt | 0/2 |"), "{summary}");

    // Again: every run is found done, nothing is re-run, the outputs are the same rows.
    let (code, err) = bench(&[spec, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("4 already done"), "{err}");
    assert_eq!(std::fs::read_to_string(out.join("runs.csv")).unwrap(), csv);

    // A finished run removed is run again, with the same result but for its timings.
    let one = out.join("runs/open_field__rrt__seed2.json");
    let record = |f: &Path| -> mtran::bench::RunRecord {
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(f).unwrap()).unwrap();
        serde_json::from_value(v["record"].clone()).unwrap()
    };
    let before = record(&one);
    std::fs::remove_file(&one).unwrap();
    let (code, err) = bench(&[spec, "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("3 already done"), "{err}");
    let after = record(&one);
    assert_eq!(after.without_timings(), before.without_timings());

    // A sweep with other limits does not take the runs of the first: they are stale.
    let changed = out.join("changed.ron");
    let text = std::fs::read_to_string(root().join(spec))
        .unwrap()
        .replace("max_iterations: Some(3)", "max_iterations: Some(2)");
    std::fs::write(&changed, text.replace("../../scenarios/", &format!("{}/", root().join("scenarios").display())))
        .unwrap();
    let (code, err) = bench(&[changed.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("0 already done, 4 to run here"), "{err}");
    assert!(record(&one).iterations == 2);
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_bad_sweep_file_says_where() {
    let dir = std::env::temp_dir().join(format!("mtran-bench-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let good = std::fs::read_to_string(root().join("benches/sweeps/tiny.ron")).unwrap();
    let cases = [
        (
            good.replacen("seeds: (first: 1, count: 2),", "seeds: (first: 1, count: 2), colour: 3,", 1),
            "Unexpected field named `colour`",
        ),
        (good.replacen("count: 2", "count: 0", 1), "seeds.count 0"),
        (good.replacen("(name: \"rrt\"", "(name: \"model\"", 1), "given twice"),
        (good.replacen("candidates: 4", "candidates: 0", 1), "candidates"),
        (good.replacen("open_field.ron", "no_such.ron", 1), "no_such.ron"),
        (
            good.replacen("max_iterations: Some(3)", "max_iterations: Some(3), max_rollouts: Some(0)", 1),
            "max_rollouts 0",
        ),
        (good.replacen("max_iterations: Some(3)", "time_limit: Some(-5)", 1), "time_limit -5"),
        (
            good.replacen(
                "scenarios: [\"../../scenarios/open_field.ron\"]",
                "scenarios: [\"../../scenarios/open_field.ron\", \"../../scenarios/robots/../open_field.ron\"]",
                1,
            ),
            "two scenario files are called \"open_field\"",
        ),
    ];
    for (k, (text, want)) in cases.iter().enumerate() {
        // Keep the scenario path valid from the temporary folder.
        let text = text.replace("../../scenarios/", &format!("{}/", root().join("scenarios").display()));
        let f = dir.join(format!("bad{k}.ron"));
        std::fs::write(&f, text).unwrap();
        let (code, err) = bench(&[f.to_str().unwrap(), "--out", dir.join("out").to_str().unwrap()]);
        assert_eq!(code, 2, "{want}: {err}");
        assert!(err.starts_with("error: ") && err.contains(want), "{want}: {err}");
        assert_eq!(err.lines().count(), 1, "one line: {err}");
    }
    let (_, err) = bench(&[dir.join("bad0.ron").to_str().unwrap()]);
    let f = dir.join("bad0.ron").display().to_string();
    assert!(err.contains(&format!("{f}:")), "file:line:column: {err}");
    let _ = std::fs::remove_dir_all(&dir);
}
