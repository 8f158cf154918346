//! The library of coherent structures: every built-in robot settles and holds still, its
//! parameters are its own (an input set of another robot is refused, naming the parameters
//! and, in a file, where), and `simulate` takes any of them.

use mtran::mtran_core::input_set::InputSet;
use mtran::mtran_core::robot::Robot;
use mtran::{Scenario, ScenarioError, System};
use std::process::Command;

fn open_field(robot: &str, inputs: &str) -> String {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/open_field.ron")).unwrap();
    let robot_line = r#"robot: Builtin("nine_module"),"#;
    assert!(text.contains(robot_line), "open_field names its robot");
    let text = text.replace(robot_line, &format!(r#"robot: Builtin("{robot}"),"#));
    let shipped = r#"inputs: Builtin("table1_evolved"),"#;
    assert!(text.contains(shipped), "open_field names its input set");
    text.replace(shipped, &format!("inputs: {inputs},"))
}

#[test]
fn another_robots_input_set_is_refused_naming_the_parameters() {
    let s = Scenario::from_ron(&open_field("caterpillar5", r#"Builtin("table1")"#), "c.ron").unwrap();
    let e = System::new(s).err().expect("Table I is the nine-module robot's").to_string();
    assert!(e.contains("sets alpha3, alpha4, alpha5, alpha6, beta3, beta4, beta5, beta6, phi5"), "{e}");
    assert!(e.contains("robot `caterpillar5`"), "{e}");
    // In a file: where the file names the first parameter the robot does not have.
    let dir = std::env::temp_dir().join(format!("mtran-robots-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let set = "InputSet(axes: [\n  (name: \"a\", choices: Tied(params: [\"alpha1\", \"alpha2\"], values: [[10]])),\n  \
               (name: \"b\", choices: Tied(params: [\"beta1\", \"beta2\", \"beta3\"], values: [[0]])),\n  \
               (name: \"p\", choices: Tied(params: [\"phi1\", \"phi2\", \"phi3\", \"phi4\", \"omega\"], values: [[60, 30, 0, 30, 360]])),\n])\n";
    std::fs::write(dir.join("set.ron"), set).unwrap();
    std::fs::write(dir.join("s.ron"), open_field("caterpillar5", r#"File("set.ron")"#)).unwrap();
    let e = System::new(Scenario::load(dir.join("s.ron")).unwrap()).err().unwrap().to_string();
    assert!(e.contains("set.ron:3:56: the input set sets beta3 that robot `caterpillar5` does not have"), "{e}");
    // The same set without beta3 is the caterpillar's.
    let ok = set.replace(", \"beta3\"", "");
    std::fs::write(dir.join("set.ron"), &ok).unwrap();
    let system = System::new(Scenario::load(dir.join("s.ron")).unwrap()).unwrap();
    assert_eq!(system.inputs.len(), 1);
    assert_eq!(system.inputs[0].space(), Robot::builtin("caterpillar5").unwrap().space());
    // And the nine-module robot is told what it misses.
    std::fs::write(dir.join("n.ron"), open_field("nine_module", r#"File("set.ron")"#)).unwrap();
    let e = System::new(Scenario::load(dir.join("n.ron")).unwrap()).err().unwrap().to_string();
    assert!(e.contains("does not set alpha3, alpha4, alpha5, alpha6, beta3, beta4, beta5, beta6, phi5"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
    // An unknown robot names the built-in ones.
    let s = Scenario::from_ron(&open_field("walker", r#"Builtin("table1")"#), "w.ron").unwrap();
    let e = System::new(s).err().unwrap();
    assert!(matches!(e, ScenarioError::UnknownRobot(_)), "{e}");
    assert!(
        e.to_string().contains("nine_module, caterpillar9, caterpillar5, caterpillar3, mini_walker, folded5, folded3"),
        "{e}"
    );
    assert_eq!(InputSet::table1().space(), Robot::nine_module().space());
}

fn simulate(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_simulate")).args(args).output().unwrap()
}

#[test]
fn simulate_lists_the_robots_and_settles_each_one_still() {
    let out = simulate(&["--list-robots"]);
    assert!(out.status.success());
    let names: Vec<String> = String::from_utf8(out.stdout).unwrap().lines().map(String::from).collect();
    assert_eq!(names, Robot::builtin_names().collect::<Vec<_>>());
    for name in &names {
        let out = simulate(&["--robot", name, "--hold", "--seconds", "1", "--json"]);
        assert!(out.status.success(), "{name}: {}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["robot"], name.as_str());
        assert_eq!(v["invalid"], serde_json::Value::Null, "{name} holds its assembled pose without tipping");
        let moved = v["forward_u"].as_f64().unwrap().hypot(v["lateral_u"].as_f64().unwrap());
        assert!(moved < 0.05, "{name} moved {moved} u holding still");
        // Every module lies on the ground: the highest point is one block high.
        assert!((v["max_height_u"].as_f64().unwrap() - 1.0).abs() < 0.05, "{name}: {}", v["max_height_u"]);
    }
    // The nine-module robot's presets are refused for another robot, with what it has.
    let out = simulate(&["--robot", "caterpillar5", "--preset", "fig6", "--seconds", "1"]);
    assert_eq!(out.status.code(), Some(2));
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(e.contains("alpha needs 2 values, got 6") && e.contains("alpha1..2, beta1..2, phi1..4, omega"), "{e}");
}

#[test]
fn every_structure_scenario_has_its_shipped_models_and_offers_its_structures() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/structures");
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().path()).collect();
    files.sort();
    assert_eq!(files.len(), 18, "{files:?}");
    for f in &files {
        let s = Scenario::load(f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let structures = s.structures();
        let name = f.file_name().unwrap().to_string_lossy().to_string();
        let offered = if name.starts_with("select_") {
            4
        } else if name.starts_with("reshape_") {
            2
        } else {
            1
        };
        assert_eq!(structures.len(), offered, "{}", f.display());
        for st in structures {
            let robot = st.robot.clone();
            let system = System::new(st).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
            let model = mtran::model::MotionModel::builtin_for(system.model_key()).unwrap();
            assert!(model.is_some(), "{}: {robot:?} has its model built in", f.display());
        }
    }
}

#[test]
fn only_caterpillar9s_model_trusts_so_few_of_its_held_steps_that_its_walks_search_in_physics() {
    // The physics search is off by default (physics_rollouts 0) but runs with
    // untrusted_physics_rollouts where fewer than half of a model's held steps are trusted:
    // of the shipped models, caterpillar9's alone (none of its 13), so every other robot's
    // plans are as before.
    use mtran::Overrides;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    for (file, inputs, physics) in [
        ("scenarios/open_field.ron", None, false),
        ("scenarios/open_field.ron", Some("table1"), false),
        ("scenarios/structures/open_field_caterpillar9.ron", None, true),
        ("scenarios/structures/open_field_caterpillar5.ron", None, false),
        ("scenarios/structures/open_field_caterpillar3.ron", None, false),
        ("scenarios/structures/open_field_mini_walker.ron", None, false),
    ] {
        let mut s = Scenario::load(dir.join(file)).unwrap();
        if let Some(set) = inputs {
            s.inputs = Some(mtran::InputSource::Builtin(set.into()));
        }
        let system = System::new(s).unwrap();
        let overrides = Overrides::default();
        let settings = system.settings(&overrides).unwrap();
        let model = system.motion_model(&overrides, None, &|_| {}).unwrap();
        let planner = system.model_planner(model, settings).unwrap();
        let share = planner.trusted_hold_share();
        println!("{file} {inputs:?}: {share:.3} of the held steps trusted, budget {}", planner.physics_budget());
        assert_eq!(share < mtran::mtran_rrt::model::UNTRUSTED_HOLD_SHARE, physics, "{file}: {share}");
        assert_eq!(planner.physics_budget(), if physics { settings.model.untrusted_physics_rollouts } else { 0 });
    }
}

#[test]
fn caterpillar5s_low_crawl_rolls_across_under_the_select_tunnels_roof() {
    use mtran::mtran_rrt::Pose2;
    use mtran::mtran_sim::{RolloutOptions, Simulator};
    // The tunnel's underside is 1.2 u high; the chain, settled across the way 5.5 u before
    // it (heading 90 deg: its right is +x), holds its low crawl to the right for 16 s.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/structures");
    let s = Scenario::load(dir.join("select_tunnel.ron")).unwrap();
    let robot = Robot::builtin("caterpillar5").unwrap();
    let set = InputSet::builtin("caterpillar5_learned").unwrap();
    let low = set.get(set.find("flat low_sideways_right").expect("a low crawl across")).unwrap();
    let sim = Simulator::new(robot, s.physics, s.obstacles.clone(), None).unwrap();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 90.0 }, 1.0, None).unwrap();
    let r = sim.rollout(&start, &low, 16.0, &RolloutOptions::default()).unwrap();
    let end = r.poses.last().unwrap();
    println!("low crawl: to x {:.2} u, highest point {:.2} u, {:?}", end.x, r.max_height, r.invalid);
    assert_eq!(r.invalid, None, "it touches the roof or tips");
    assert!(r.max_height < 1.2, "highest point {:.2} u", r.max_height);
    // Through: the chain (1 u wide) ends past the tunnel's far edge, x = 12.
    assert!(end.x > 12.5, "it reached x = {:.2} u", end.x);
}

#[test]
fn the_mini_walkers_veers_walk_ahead_on_a_gentle_arc_to_their_side() {
    use mtran::mtran_rrt::Pose2;
    use mtran::mtran_sim::{RolloutOptions, SimConfig, Simulator};
    // Learned in its flat stance aiming at an arc of 10 deg a step (`learn --behaviours
    // ...,veer_left,veer_right`, `--veer-deg 10`): held for three 2 s steps from a start
    // the search never saw (settled at 30 deg), each walks ahead at least 1 u a step and
    // turns to its own side, less than a third as far as the walker's turns (59-120 deg).
    let robot = Robot::builtin("mini_walker").unwrap();
    let set = InputSet::builtin("mini_walker_learned").unwrap();
    let sim = Simulator::new(robot, SimConfig::default(), vec![], None).unwrap();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 30.0 }, 1.0, None).unwrap();
    for (name, side) in [("flat veer_left", 1.0), ("flat veer_right", -1.0)] {
        let veer = set.get(set.find(name).unwrap_or_else(|| panic!("{name}"))).unwrap();
        let r = sim.rollout(&start, &veer, 6.0, &RolloutOptions::default()).unwrap();
        let (a, b) = (r.poses.first().unwrap(), r.poses.last().unwrap());
        let h = a.theta_deg.to_radians();
        let ahead = (b.x - a.x) * h.cos() + (b.y - a.y) * h.sin();
        let turn = (b.theta_deg - a.theta_deg + 540.0).rem_euclid(360.0) - 180.0;
        println!("{name}: {:.2} u ahead, {:.1} deg in 3 steps, {:?}", ahead, turn, r.invalid);
        assert_eq!(r.invalid, None, "{name}");
        assert!(ahead >= 3.0, "{name}: {ahead:.2} u ahead in 3 steps");
        assert!(side * turn > 0.0 && side * turn < 3.0 * 20.0, "{name}: turned {turn:.1} deg in 3 steps");
    }
}

#[test]
fn caterpillar9s_spins_turn_it_left_when_held_and_nudge_it_right() {
    use mtran::mtran_rrt::Pose2;
    use mtran::mtran_sim::{RolloutOptions, SimConfig, Simulator};
    // Learned in the flat stance to turn where the chain stands (`learn --behaviours
    // ...,spin_left,spin_right`: the turn less 10 deg per u the reference moves). Held three
    // 2 s steps from starts the search never saw (settled at -20 and 45 deg), spin_left turns
    // the chain left at least 10 deg a step, as a turn must; spin_right is a nudge: a few
    // degrees right, its reference within 0.5 u a step of where it was. (Neither stays on the
    // spot as the objective asks: spin_left carries the chain about as far per degree as its
    // turns do, BENCHMARKS.md.)
    let robot = Robot::builtin("caterpillar9").unwrap();
    let set = InputSet::builtin("caterpillar9_learned").unwrap();
    let sim = Simulator::new(robot, SimConfig::default(), vec![], None).unwrap();
    for heading in [-20.0, 45.0] {
        let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: heading }, 1.0, None).unwrap();
        let held = |name: &str| {
            let p = set.get(set.find(name).unwrap_or_else(|| panic!("{name}"))).unwrap();
            let r = sim.rollout(&start, &p, 6.0, &RolloutOptions::default()).unwrap();
            let (a, b) = (*r.poses.first().unwrap(), *r.poses.last().unwrap());
            let turned = (b.theta_deg - a.theta_deg + 540.0).rem_euclid(360.0) - 180.0;
            println!("{heading} deg, {name}: {turned:.1} deg, {:.2} u in 3 steps", (b.x - a.x).hypot(b.y - a.y));
            assert_eq!(r.invalid, None, "{name} from {heading} deg");
            (turned, (b.x - a.x).hypot(b.y - a.y))
        };
        let (left, _) = held("flat spin_left");
        assert!(left >= 3.0 * 10.0, "spin_left from {heading} deg: {left:.1} deg in 3 steps");
        let (right, moved) = held("flat spin_right");
        assert!(right < 0.0 && right > -3.0 * 10.0, "spin_right from {heading} deg: {right:.1} deg");
        assert!(moved <= 3.0 * 0.5, "spin_right from {heading} deg moved {moved:.2} u");
    }
}
