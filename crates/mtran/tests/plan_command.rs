//! The `plan` command on the shipped scenarios with a small budget, and on bad input.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The number of obstacles of a shipped scenario.
fn scenario_obstacles(path: &str) -> usize {
    mtran::Scenario::load(root().join(path)).unwrap().obstacles.len()
}

fn plan(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_plan")).args(args).current_dir(root()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8_lossy(&out.stderr).into_owned())
}

#[test]
fn shipped_scenarios_plan_with_a_small_budget_and_replay() {
    let tmp = std::env::temp_dir().join(format!("mtran-plan-test-{}", std::process::id()));
    for name in ["open_field", "fig11_obstacle_front", "fig12_under_obstacle"] {
        let out = tmp.join(name);
        let scenario = format!("scenarios/{name}.ron");
        let (code, err) = plan(&[&scenario, "--max-iterations", "2", "--threads", "2", "--out", out.to_str().unwrap()]);
        assert_eq!(code, 1, "{name}: not solved in 2 iterations: {err}");
        let text = std::fs::read_to_string(out.join("plan.json")).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        // Not solved: the result says how far it got, and is still written whole.
        let path = v["path"].as_array().unwrap();
        assert!(v["status"] == "approximate" || v["status"] == "timeout", "{name}: {}", v["status"]);
        if v["status"] == "approximate" {
            assert!(v["goal_distance"].as_f64().unwrap() > 0.0, "{name}: a distance to the goal");
        }
        assert_eq!(v["replay"]["collisions"], 0, "{name}");
        assert_eq!(v["replay"]["reached_goal"], false, "{name}");
        // The replay ends exactly where the tree says the path ends.
        let last = path.last().map_or(v["start"].clone(), |s| s["pose"].clone());
        assert_eq!(last, v["replay"]["final_pose"], "{name}");
        for f in ["tree.json", "tree.svg", "trajectory.csv", "snapshots.svg", "replay.glb"] {
            assert!(out.join(f).is_file(), "{name}: {f}");
        }
        // The glb is a valid glTF binary: the robot's 19 bodies, the ground, the obstacles,
        // start and goal; an animation when there is a path.
        let glb = std::fs::read(out.join("replay.glb")).unwrap();
        let (doc, _) = crate::glb::read_glb(&glb).unwrap_or_else(|e| panic!("{name}: {e}"));
        let obstacles = scenario_obstacles(&scenario);
        assert_eq!(doc.nodes().count(), 19 + 1 + obstacles + 2, "{name}");
        assert_eq!(doc.animations().count(), usize::from(!path.is_empty()), "{name}");

        // Both SVGs are well-formed XML with a title, axes and a legend.
        let title = format!("{name} \u{00b7} seed {}", v["seed"]);
        for f in ["tree.svg", "snapshots.svg"] {
            let text = std::fs::read_to_string(out.join(f)).unwrap();
            let doc = roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{name}/{f}: {e}"));
            let by_id = |id: &str| doc.descendants().find(|n| n.attribute("id") == Some(id));
            let t = by_id("title").unwrap_or_else(|| panic!("{name}/{f}: no title"));
            assert!(t.text().unwrap_or("").starts_with(&title), "{name}/{f}: title {:?}", t.text());
            let axes = by_id("axes").unwrap_or_else(|| panic!("{name}/{f}: no axes"));
            let ticks: Vec<&str> =
                axes.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).collect();
            // The paper's bounds, X from -6 to 24 and Y from -12 to 12, ticked every 2 u.
            for t in ["-6", "0", "18", "24", "-12", "12", "X (u; 1 u = 60 mm, the module's block)", "Y (u)"] {
                assert!(ticks.contains(&t), "{name}/{f}: tick {t} missing from {ticks:?}");
            }
            let legend = by_id("legend").unwrap_or_else(|| panic!("{name}/{f}: no legend"));
            let labels: Vec<&str> =
                legend.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).collect();
            assert!(labels.iter().any(|l| l.starts_with("start")), "{name}/{f}: {labels:?}");
            assert!(labels.iter().any(|l| l.starts_with("goal: within 1.5 u")), "{name}/{f}: {labels:?}");
            if f == "tree.svg" {
                // The path, thick, through every vertex of the path.
                let p = by_id("path").unwrap();
                assert_eq!(p.attribute("points").unwrap().split(' ').count(), path.len() + 1, "{name}");
                // The model planner shows what its searches expanded.
                assert!(by_id("expanded").is_some() && by_id("model-edges").is_some(), "{name}");
            } else {
                // A frame per path step and the start, at most eight, each the robot's 18
                // blocks from above and from the side.
                let frames: Vec<_> = doc.descendants().filter(|n| n.attribute("class") == Some("frame")).collect();
                let want = if path.is_empty() { 0 } else { (path.len() + 1).min(8) };
                assert_eq!(frames.len(), want, "{name}");
                for fr in frames {
                    assert_eq!(fr.descendants().filter(|n| n.has_tag_name("polygon")).count(), 36, "{name}");
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn the_rrts_tree_does_not_depend_on_its_rollout_threads() {
    // The RRT rolls out its candidates on a pool of `threads` workers; the model planner's
    // search is sequential, so only the RRT can show this.
    let tmp = std::env::temp_dir().join(format!("mtran-plan-threads-{}", std::process::id()));
    let (mut paths, mut trees) = (Vec::new(), Vec::new());
    for t in ["1", "2"] {
        let out = tmp.join(t);
        let (code, err) = plan(&[
            "scenarios/open_field.ron",
            "--kind",
            "Rrt",
            "--candidates",
            "6",
            "--max-iterations",
            "2",
            "--threads",
            t,
            "--seed",
            "5",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 1, "{err}");
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
        assert_eq!(v["settings"]["kind"], "Rrt", "the flag chose the RRT");
        paths.push(v["path"].clone());
        trees.push(std::fs::read_to_string(out.join("tree.json")).unwrap());
    }
    assert_eq!(paths[0], paths[1]);
    assert_eq!(trees[0], trees[1], "the same tree, vertex for vertex");
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn bad_input_exits_2_with_one_line_and_keeps_earlier_output() {
    let tmp = std::env::temp_dir().join(format!("mtran-plan-bad-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let earlier = tmp.join("out");
    std::fs::create_dir_all(&earlier).unwrap();
    std::fs::write(earlier.join("plan.json"), "earlier").unwrap();
    // The RRT form of fig11, which spells out every planner setting.
    let good = std::fs::read_to_string(root().join("benches/baseline/fig11_obstacle_front_rrt.ron")).unwrap();
    let cases: Vec<(&str, String, &str)> = vec![
        ("syntax", good.replacen("start: (0, 0, 0),", "start: (0, 0, 0)", 1), ".ron:"),
        ("start_in_obstacle", good.replacen("start: (0, 0, 0)", "start: (9, 0, 0)", 1), "obstacle"),
        ("goal_outside", good.replacen("pose: (18, 0, 0)", "pose: (40, 0, 0)", 1), "outside the bounds"),
        (
            "inverted_bounds",
            good.replacen("bounds: (min: (-6, -12), max: (24, 12))", "bounds: (min: (24, 12), max: (-6, -12))", 1),
            "each coordinate of min must be finite and below max's",
        ),
        ("unknown_robot", good.replacen("Builtin(\"nine_module\")", "Builtin(\"ten_module\")", 1), "unknown robot"),
        ("bad_limit", good.replacen("max_iterations: 2000", "max_iterations: 0", 1), "max_iterations"),
        ("guided_not_below_k", good.replacen("guided: 4", "guided: 8", 1), "guided = 8"),
        ("negative_domain", good.replacen("dynamic_domain: 3.0", "dynamic_domain: -1.0", 1), "dynamic_domain = -1"),
        (
            "huge_candidates",
            good.replacen("candidates: 8", "candidates: 100000000", 1),
            "candidates = 100000000: must be in 1..=65536",
        ),
        ("huge_threads", good.replacen("threads: 0", "threads: 100000", 1), "threads = 100000: must be in 0..=256"),
        ("huge_dt", good.replacen("dt: 2.0", "dt: 1e9", 1), "dt = 1000000000: must be in (0, 60] s"),
        (
            "empty_inputs",
            good.replacen(
                "inputs: Builtin(\"table1\"),",
                "inputs: Some(InputSet(axes: [(name: \"all\", choices: Tied(params: [\"omega\"], values: []))])),",
                1,
            ),
            "no choices",
        ),
    ];
    for (name, text, expect) in cases {
        let f = tmp.join(format!("{name}.ron"));
        std::fs::write(&f, text).unwrap();
        let (code, err) = plan(&[f.to_str().unwrap(), "--out", earlier.to_str().unwrap()]);
        assert_eq!(code, 2, "{name}: {err}");
        assert_eq!(err.trim().lines().count(), 1, "{name}: {err}");
        assert!(err.contains(expect), "{name}: {err}");
        assert_eq!(std::fs::read_to_string(earlier.join("plan.json")).unwrap(), "earlier");
    }
    // An unknown field inside the planner section names its file, line and column.
    let line = good.lines().position(|l| l.contains("guided: 4")).unwrap() + 1;
    let f = tmp.join("unknown_planner_field.ron");
    std::fs::write(&f, good.replacen("guided: 4,", "guided: 4, bogus: 1,", 1)).unwrap();
    let (code, err) = plan(&[f.to_str().unwrap(), "--out", earlier.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains(&format!("unknown_planner_field.ron:{line}:")) && err.contains("bogus"), "{err}");
    // Overrides are checked by the same rules as the scenario's settings.
    let (code, err) = plan(&["scenarios/open_field.ron", "--time-limit=-1", "--out", earlier.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("time_limit = -1"), "{err}");
    assert_eq!(std::fs::read_to_string(earlier.join("plan.json")).unwrap(), "earlier");
    let (code, err) = plan(&["no/such/file.ron"]);
    assert_eq!(code, 2);
    assert!(err.contains("no/such/file.ron"));
    let _ = std::fs::remove_dir_all(&tmp);
}

#[test]
fn a_choice_of_structures_names_each_one_in_plan_json_the_refused_ones_too() {
    let tmp = std::env::temp_dir().join(format!("mtran-plan-choice-{}", std::process::id()));
    std::fs::create_dir_all(&tmp).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/structures/select_slot.ron")).unwrap();
    // Only the nine-module robot, which no way fits, and caterpillar3, which passes the slot.
    let text = text
        .replace("        (robot: Builtin(\"caterpillar5\")),\n", "")
        .replace("        (robot: Builtin(\"mini_walker\")),\n", "");
    let scenario = tmp.join("choice.ron");
    std::fs::write(&scenario, text).unwrap();
    let out = tmp.join("out");
    let (code, err) = plan(&[scenario.to_str().unwrap(), "--threads", "1", "--out", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    let rows = v["structures"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    assert_eq!(rows[0]["robot"], "nine_module");
    assert_eq!(rows[0]["chosen"], false);
    assert!(rows[0]["error"].as_str().unwrap().contains("no way from the start"), "{}", rows[0]);
    assert_eq!(rows[1]["robot"], "caterpillar3");
    assert_eq!(rows[1]["chosen"], true);
    assert_eq!(rows[1]["solved"], true);
    let _ = std::fs::remove_dir_all(&tmp);
}
