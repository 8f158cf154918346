//! Plans that change shape (`reconfigure: true`, [`mtran::reshape`]): the folded robot of
//! `reshape_slot` cannot pass the slot and unfolds into a caterpillar to pass it, the change
//! confirmed in physics and written with the plan; a change that does not pay is not made;
//! a scenario whose structures cannot change into each other is refused; the plan is the same
//! on any number of threads.

use mtran::reshape::{Chosen, plan_changing_shape};
use mtran::{Overrides, Scenario};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn reshape_slot() -> Scenario {
    Scenario::load(root().join("scenarios/structures/reshape_slot.ron")).unwrap()
}

#[test]
fn the_folded_robot_unfolds_to_pass_the_slot_and_the_plan_says_so_in_every_output() {
    let out = std::env::temp_dir().join(format!("mtran-reshape-{}", std::process::id()));
    let o = Command::new(env!("CARGO_BIN_EXE_plan"))
        .args(["scenarios/structures/reshape_slot.ron", "--seed", "11", "--out"])
        .arg(&out)
        .current_dir(root())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{stderr}");
    let plan: Value = serde_json::from_str(&std::fs::read_to_string(out.join("plan.json")).unwrap()).unwrap();
    assert_eq!(plan["solved"], true, "{plan}");
    assert_eq!(plan["structures_along"], serde_json::json!(["folded3", "caterpillar3"]));
    assert_eq!(plan["counts"]["reconfigurations"], 1);
    // Each motion makes one bond and releases one.
    let motions = plan["counts"]["motions"].as_u64().unwrap();
    assert!(motions >= 1);
    assert_eq!(plan["counts"]["bond_changes"].as_u64().unwrap(), 2 * motions);
    // folded3 alone was refused (2 u across at the slot's 2 u), and the plan kept changes.
    let tried = plan["tried"].as_array().unwrap();
    assert!(tried[0]["error"].as_str().unwrap().contains("no way from the start"), "{}", tried[0]);
    assert_eq!(tried.iter().filter(|t| t["chosen"] == true).count(), 1);
    let legs = plan["legs"].as_array().unwrap();
    let kinds: Vec<&str> = legs.iter().map(|l| l["kind"].as_str().unwrap()).collect();
    assert_eq!(kinds.last(), Some(&"locomotion"));
    let change = legs.iter().find(|l| l["kind"] == "reconfiguration").unwrap();
    let mut modules: Vec<&str> = change["modules"].as_array().unwrap().iter().map(|m| m.as_str().unwrap()).collect();
    modules.sort_unstable();
    assert_eq!(modules, ["C1", "C2", "C3"], "every module plays a part of the caterpillar");
    for leg in legs {
        let dir = out.join(leg["folder"].as_str().unwrap());
        let own = if leg["kind"] == "locomotion" { "plan.json" } else { "reconfig.json" };
        assert!(dir.join(own).exists(), "{}", dir.display());
    }
    // The last leg ends in the goal; the durations add up.
    let seconds: f64 = legs.iter().map(|l| l["seconds"].as_f64().unwrap()).sum();
    assert!((seconds - plan["path_seconds"].as_f64().unwrap()).abs() < 1e-9);
    // replay.glb: three nodes per module (blocks A and B, the link) moving through the
    // change without a jump: during the change no part moves more than 0.2 u between frames
    // 1/30 s apart (the joints turn at 45 deg/s, 0.12 u a frame at the far end of the
    // straightening chain; a part that changed places with another at a switch of bonds
    // would move a block's length, 1 u). The gaits move blocks faster, so the locomotion is
    // left out.
    let (mut t0, mut t1) = (0.0, 0.0);
    for leg in legs {
        let s = leg["seconds"].as_f64().unwrap();
        if leg["kind"] == "reconfiguration" {
            t1 = t0 + s;
            break;
        }
        t0 += s;
    }
    let bytes = std::fs::read(out.join("replay.glb")).unwrap();
    let (doc, buffers) = crate::glb::read_glb(&bytes).expect("a valid glTF binary");
    let names: Vec<String> = doc.nodes().take(9).map(|n| n.name().unwrap_or("").to_string()).collect();
    assert_eq!(names, ["C1 A", "C1 B", "C1 link", "C2 A", "C2 B", "C2 link", "C3 A", "C3 B", "C3 link"]);
    let anim = doc.animations().next().expect("the motion");
    let mut largest = 0.0f32;
    for ch in anim.channels().filter(|c| !c.target().node().name().unwrap_or("").starts_with("bond ")) {
        let reader = ch.reader(|b| Some(&buffers[b.index()]));
        let times: Vec<f32> = reader.read_inputs().unwrap().collect();
        if let Some(gltf::animation::util::ReadOutputs::Translations(t)) = reader.read_outputs() {
            let t: Vec<[f32; 3]> = t.collect();
            for (k, w) in t.windows(2).enumerate() {
                if (times[k] as f64) < t0 || (times[k + 1] as f64) > t1 {
                    continue;
                }
                let d =
                    ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2) + (w[1][2] - w[0][2]).powi(2)).sqrt();
                largest = largest.max(d);
            }
        }
    }
    let u = mtran::mtran_core::units::U as f32;
    assert!(largest < 0.2 * u, "a part jumps {} u between frames", largest / u);
    // A node per bond that held at any time (folded3's two, the two the motions made), shown
    // while it holds: at the end caterpillar3's two, the other two under the ground.
    let bonds: Vec<usize> =
        doc.nodes().filter(|n| n.name().unwrap_or("").starts_with("bond ")).map(|n| n.index()).collect();
    assert_eq!(bonds.len(), 4);
    let mut shown_at_end = 0;
    for ch in anim.channels().filter(|c| bonds.contains(&c.target().node().index())) {
        let reader = ch.reader(|b| Some(&buffers[b.index()]));
        if let Some(gltf::animation::util::ReadOutputs::Translations(t)) = reader.read_outputs() {
            // The file's Y is up.
            shown_at_end += usize::from(t.last().unwrap()[1] > 0.0);
        }
    }
    assert_eq!(shown_at_end, 2, "caterpillar3 has two bonds");
    for svg in ["snapshots.svg", "tree.svg"] {
        let text = std::fs::read_to_string(out.join(svg)).unwrap();
        roxmltree::Document::parse(&text).unwrap_or_else(|e| panic!("{svg}: {e}"));
        assert!(text.contains("folded3") && text.contains("caterpillar3"), "{svg} names both structures");
    }
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn a_change_that_does_not_pay_is_not_made_and_the_plan_is_the_same_on_any_number_of_threads() {
    // The goal 4 u behind it in the open, where folded3's fastest gait (backward, 2.7 u a
    // step) takes it in a few steps, sooner than the change alone (8 s) would take.
    let mut s = reshape_slot();
    s.obstacles.clear();
    s.goal.pose = (-4.0, 0.0, 180.0);
    s.planner.termination.seed = 11;
    let tried = plan_changing_shape(&s, &Overrides::default()).unwrap();
    assert_eq!(tried.chosen(), Some(Chosen::Alone));
    let alone = tried.alone.as_ref().unwrap();
    let changed = tried.changes.iter().filter_map(|c| c.2.as_ref().ok()).filter(|p| p.solved());
    for p in changed {
        assert!(
            p.seconds() >= alone.seconds(),
            "{} s with a change against {} s without",
            p.seconds(),
            alone.seconds()
        );
    }
    // reshape_slot, seed 12, on one thread and on two: the same plan, bit for bit.
    let mut slot = reshape_slot();
    slot.planner.termination.seed = 12;
    let end = |threads: usize| {
        let o = Overrides::default().with("threads", threads).unwrap();
        let tried = plan_changing_shape(&slot, &o).unwrap();
        let Some(Chosen::Change(k)) = tried.chosen() else { panic!("reshape_slot is solved by a change") };
        let p = tried.changes[k].2.as_ref().unwrap();
        let last = p.after.run.replay.steps.last().unwrap().end.clone();
        (p.path_steps(), p.change.motions.len(), last.joint_coords, last.root_pose)
    };
    assert_eq!(end(1), end(2));
}

#[test]
fn structures_that_cannot_change_into_each_other_are_refused_with_what_is_wrong() {
    let mut s = reshape_slot();
    s.robots.truncate(1);
    let e = plan_changing_shape(&s, &Overrides::default()).err().unwrap().to_string();
    assert!(e.contains("at least two structures"), "{e}");
    let mut s = reshape_slot();
    s.robots[1].robot = mtran::RobotSource::Builtin("caterpillar5".into());
    let e = plan_changing_shape(&s, &Overrides::default()).err().unwrap().to_string();
    assert!(e.contains("folded3 has 3 modules and caterpillar5 5"), "{e}");
    // From the command line: exit 2 and the same message.
    let dir = std::env::temp_dir().join(format!("mtran-reshape-bad-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(root().join("scenarios/structures/reshape_slot.ron")).unwrap();
    let bad = dir.join("bad.ron");
    std::fs::write(&bad, text.replace("Builtin(\"caterpillar3\")", "Builtin(\"caterpillar5\")")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_plan")).arg(&bad).arg("--out").arg(dir.join("out")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("every structure needs as many as the first"));
    assert!(!dir.join("out").exists(), "nothing is written");
    // A structure without a motion model (caterpillar3's description under another name):
    // exit 2, the reason named, nothing written.
    let robot = std::fs::read_to_string(root().join("scenarios/robots/caterpillar3.ron")).unwrap();
    std::fs::write(dir.join("chain3.ron"), robot.replace("name: \"caterpillar3\"", "name: \"chain3\"")).unwrap();
    let set = std::fs::read_to_string(root().join("crates/mtran-core/data/caterpillar3_learned.ron")).unwrap();
    std::fs::write(dir.join("inputs.ron"), set).unwrap();
    let unmodelled = text
        .replace("(robot: Builtin(\"caterpillar3\"))", "(robot: File(\"chain3.ron\"), inputs: File(\"inputs.ron\"))");
    std::fs::write(&bad, unmodelled).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_plan")).arg(&bad).arg("--out").arg(dir.join("out")).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{e}");
    assert!(e.contains("no motion model for key"), "{e}");
    assert!(!dir.join("out").exists(), "nothing is written");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_sweep_counts_the_changes_of_shape_of_each_run() {
    let dir = std::env::temp_dir().join(format!("mtran-reshape-sweep-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scenario = root().join("scenarios/structures/reshape_slot.ron");
    let sweep = format!(
        "(name: \"reshape\", scenarios: [{:?}], planners: [(name: \"default\")], seeds: (first: 11, count: 1))",
        scenario.display().to_string()
    );
    std::fs::write(dir.join("sweep.ron"), sweep).unwrap();
    let spec = mtran::bench::BenchSpec::load(dir.join("sweep.ron")).unwrap();
    let key = spec.runs()[0];
    let r = mtran::bench::run_one(&spec, &key, None).unwrap();
    assert!(r.solved && r.replay_confirmed, "{r:?}");
    assert_eq!((r.reconfigurations, r.bond_changes), (1, 4), "{r:?}");
    assert!(r.path_steps > 0 && r.rollouts > 0);
    let csv = mtran::bench::csv(&[&r]);
    assert!(csv.lines().next().unwrap().ends_with("replay_confirmed,reconfigurations,bond_changes"));
    assert!(csv.lines().nth(1).unwrap().ends_with("true,1,4"), "{csv}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_change_stopped_midway_keeps_the_motions_confirmed_before_the_stop() {
    use mtran::mtran_core::robot::Robot;
    use mtran::mtran_sim::{Pose2, SimConfig, Simulator};
    use mtran::reconfig::SearchSettings;
    use mtran::reshape::{change_shape, change_shape_keeping};
    use std::cell::Cell;
    let sim = |name: &str| Simulator::new(Robot::builtin(name).unwrap(), SimConfig::default(), vec![], None).unwrap();
    let (folded, chain) = (sim("folded3"), sim("caterpillar3"));
    let start = folded.settle(Pose2::new(0.0, 0.0, 0.0), 1.0, None).unwrap();
    let whole = change_shape(&folded, &start, &chain, None, &SearchSettings::default(), None, None).unwrap();
    assert_eq!(whole.motions.len(), 2);
    // Stopped at a fixed physics step of the second motion (the stop is asked once a step):
    // counted from the whole change's own steps, the second motion starts after the move to
    // the assembled angles and the first motion.
    let steps = |r: &mtran::mtran_sim::Rollout| {
        ((r.times.last().unwrap() - r.times[0]) / SimConfig::default().dt).round() as usize
    };
    let at = steps(&whole.prepare) + steps(&whole.motions[0].rollout) + 50;
    let calls = Cell::new(0usize);
    let stop = || {
        calls.set(calls.get() + 1);
        calls.get() > at
    };
    let u =
        change_shape_keeping(&folded, &start, &chain, None, &SearchSettings::default(), None, Some(&stop)).unwrap_err();
    assert!(u.why.to_string().contains("cancelled") || u.why.to_string().contains("stopped"), "{}", u.why);
    assert!(u.prepare.is_some() && u.sequence.is_some());
    assert_eq!(u.motions.len(), 1, "the first motion was confirmed before the stop, the second was not");
    // What was kept is what the whole change did up to there, bit for bit.
    assert_eq!(u.motions[0].rollout.end, whole.motions[0].rollout.end);
}

#[test]
fn a_chain_folds_into_the_folded_structure_the_right_way_up() {
    // The chains fold into folded3 and folded5 (the reverse of reshape_slot's change). The
    // same bonds can be made with the fold lying upside down, which the folded structure's
    // stances and gaits were not learned for, and which its hold counts as tipped: the search
    // goes on to the fold that stands as the structure was described.
    use mtran::mtran_core::robot::{Block, Robot};
    use mtran::mtran_sim::{Pose2, SimConfig, Simulator};
    use mtran::reconfig::SearchSettings;
    use mtran::reshape::change_shape;
    let sim = |name: &str| Simulator::new(Robot::builtin(name).unwrap(), SimConfig::default(), vec![], None).unwrap();
    for (chain, folded, motions) in [("caterpillar3", "folded3", 1), ("caterpillar5", "folded5", 2)] {
        let (a, b) = (sim(chain), sim(folded));
        let start = a.settle(Pose2::new(0.0, 0.0, 0.0), 1.0, None).unwrap();
        let c = change_shape(&a, &start, &b, None, &SearchSettings::default(), None, None)
            .unwrap_or_else(|e| panic!("{chain} to {folded}: {e}"));
        assert_eq!(c.motions.len(), motions, "{chain} to {folded}");
        // Its reference block stands as in the structure's assembled pose, turned only about
        // the vertical: the structure's own up is the world's.
        let robot = b.robot();
        let m = robot.bodies()[robot.reference_body()].link_of.unwrap();
        let frames = b.block_frames_of(c.end()).unwrap();
        let turn = frames[m][0].rotation * robot.block_pose(m, Block::A).rotation.inverse();
        let up = turn * nalgebra::Vector3::z();
        assert!(up.z > 0.99, "{chain} to {folded}: the structure's up is {up:?}");
    }
}

#[test]
fn a_change_of_shape_is_offered_only_where_the_structure_before_may_walk() {
    // reshape_tunnel: every step folded5's model holds rises above the roof (underside
    // 1.2 u), so its walks are refused under it. The stances' discs the places of a change
    // are picked on say the same: folded5's way from the start ends at the roof, and
    // caterpillar5's lowest stance passes under it.
    use mtran::System;
    use mtran::reshape::route_discs;
    let s = Scenario::load(root().join("scenarios/structures/reshape_tunnel.ron")).unwrap();
    let structures = s.structures();
    let discs = |i: usize| route_discs(&System::new(structures[i].clone()).unwrap(), &Overrides::default()).unwrap();
    let lowest = |d: &[mtran::mtran_rrt::model::Disc]| d.iter().map(|d| d.height).fold(f64::INFINITY, f64::min);
    let (folded, chain) = (discs(0), discs(1));
    println!("lowest with the margin: folded5 {:.2} u, caterpillar5 {:.2} u", lowest(&folded), lowest(&chain));
    assert!(lowest(&folded) >= 1.2, "folded5 is not let under the roof: {:.2}", lowest(&folded));
    assert!(lowest(&chain) < 1.2, "caterpillar5 is: {:.2}", lowest(&chain));
    let world = mtran::model::box_world(&s.bounds, &s.obstacles);
    let reached: Vec<[f64; 2]> = world.route_field(&folded, [0.0, 0.0], 1.0).reached().map(|(p, _)| p).collect();
    assert!(!reached.is_empty());
    let furthest = reached.iter().map(|p| p[0]).fold(f64::MIN, f64::max);
    assert!(furthest < 6.0, "folded5's way reaches x = {furthest:.2} (the roof is at 6-12)");
}
