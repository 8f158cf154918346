//! Reconfiguration motions: a module standing on the side of a rail lies down onto the rail's
//! next block, latching there and letting go of the block it stood on, planned in its joint
//! space and confirmed in physics; motions that cannot be made say why.

use mtran::mtran_core::prelude::*;
use mtran::mtran_core::robot::{Block, Bond, Connector, Face};
use mtran::mtran_sim::{JointPath, Pose2, RolloutOptions, SimConfig, SimError, Simulator};
use mtran::reconfig::{MotionError, MotionSettings, plan_motion};

/// The robot of `examples/rail3.ron`: a rail of two modules on the ground (R1, R2, joint axes
/// across it) and a module L1 standing on its block A beside R1's block A, bonded side to side.
const RAIL: &str = include_str!("../examples/rail3.ron");

fn face(module: &str, block: Block, face: Face) -> Connector {
    Connector { module: module.into(), block, face }
}

fn sim() -> Simulator {
    let robot = Robot::new(RobotDescription::from_ron(RAIL, "rail3.ron").unwrap()).unwrap();
    Simulator::new(robot, SimConfig::default(), vec![], None).unwrap()
}

/// L1's free block B onto R1's block B, side to side.
fn onto_r1b() -> Bond {
    Bond(face("L1", Block::B, Face::SideMinus), face("R1", Block::B, Face::SidePlus))
}

#[test]
fn a_standing_module_lies_down_onto_the_next_block_and_lets_go_of_the_first() {
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let before = sim.frame_of(&start).unwrap();
    let m = plan_motion(&sim, &start, "L1", &onto_r1b(), &MotionSettings::default()).unwrap();
    println!(
        "L1 lies down: joints {:?}, {} waypoints, {} grid points expanded, latched at {:.2} s, {:.4} u apart",
        m.waypoints.last().unwrap(),
        m.waypoints.len(),
        m.expanded,
        m.rollout.bond_changes[0].time,
        m.rollout.bond_changes[0].distance
    );
    assert_eq!(m.planner, "joint-grid A*");
    // A quarter turn of the joint L1 stands on, the other joint straight.
    let [qa, qb] = *m.waypoints.last().unwrap();
    assert_eq!((qa.abs(), qb), (90.0, 0.0), "{:?}", m.waypoints);
    // The bond is made and the old one released, in physics.
    assert!(m.rollout.is_valid());
    let end = &m.rollout.end;
    let bonds = &end.topology.as_ref().expect("a new structure").bonds;
    let has = |a: &Connector, b: &Connector| bonds.iter().any(|x| (&x.0, &x.1) == (a, b) || (&x.1, &x.0) == (a, b));
    assert!(has(&face("L1", Block::B, Face::SideMinus), &face("R1", Block::B, Face::SidePlus)));
    assert!(!has(&face("L1", Block::A, Face::SideMinus), &face("R1", Block::A, Face::SidePlus)));
    // L1's block B came down beside R1's block B; L1's block A stayed where it was; the rail
    // did not move.
    let after = sim.frame_of(end).unwrap();
    let at = |f: &mtran::mtran_sim::Frame, i: usize| [f.blocks[i][0], f.blocks[i][1], f.blocks[i][2]];
    let dist =
        |a: [f64; 3], b: [f64; 3]| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    let (l1a, l1b, r1b) = (4, 5, 1);
    assert!(dist(at(&after, l1b), [at(&before, r1b)[0], at(&before, l1a)[1], at(&before, l1a)[2]]) < 0.1);
    assert!(dist(at(&after, l1a), at(&before, l1a)) < 0.05);
    for rail in 0..4 {
        assert!(dist(at(&after, rail), at(&before, rail)) < 0.05, "rail block {rail} moved");
    }
    // Bit-identical when planned again.
    let again = plan_motion(&sim, &start, "L1", &onto_r1b(), &MotionSettings::default()).unwrap();
    assert_eq!(again.rollout, m.rollout);
}

#[test]
fn motions_that_cannot_be_made_say_why() {
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let s = MotionSettings::default();
    // R1 is attached by both its blocks.
    let e =
        plan_motion(&sim, &start, "R1", &Bond(face("R1", Block::A, Face::End), face("R2", Block::B, Face::End)), &s)
            .unwrap_err();
    assert!(matches!(e, MotionError::NotAttachedByOneBlock { .. }), "{e}");
    // A face of L1's attached block, a face already bonded, a face out of reach.
    let e =
        plan_motion(&sim, &start, "L1", &Bond(face("L1", Block::A, Face::End), face("R2", Block::B, Face::End)), &s)
            .unwrap_err();
    assert!(e.to_string().contains("free block L1.B"), "{e}");
    let e = plan_motion(
        &sim,
        &start,
        "L1",
        &Bond(face("L1", Block::B, Face::End), face("R1", Block::A, Face::SidePlus)),
        &s,
    )
    .unwrap_err();
    assert!(e.to_string().contains("bonded already"), "{e}");
    let e =
        plan_motion(&sim, &start, "L1", &Bond(face("L1", Block::B, Face::End), face("R2", Block::B, Face::End)), &s)
            .unwrap_err();
    match e {
        MotionError::Unreachable { closest, .. } => assert!(closest > 1.0, "{closest}"),
        e => panic!("{e}"),
    }
    assert!(matches!(
        plan_motion(&sim, &start, "Nope", &onto_r1b(), &s),
        Err(MotionError::UnknownModule(name)) if name == "Nope"
    ));
}

#[test]
fn a_joint_path_that_cannot_be_followed_says_why() {
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let a = sim.joint_angles_of(&start).unwrap();
    let one = JointPath { times: vec![0.0], angles: vec![a.clone()] };
    assert!(matches!(sim.follow(&start, &one, 0.0, &RolloutOptions::default()), Err(SimError::BadPath(_))));
    let mut far = a.clone();
    far[4] = 120.0;
    let beyond = JointPath { times: vec![0.0, 1.0], angles: vec![a.clone(), far] };
    let e = sim.follow(&start, &beyond, 0.0, &RolloutOptions::default()).unwrap_err();
    assert!(e.to_string().contains("+-90"), "{e}");
    let short = JointPath { times: vec![0.0, 1.0], angles: vec![a.clone(), a[..5].to_vec()] };
    assert!(sim.follow(&start, &short, 0.0, &RolloutOptions::default()).unwrap_err().to_string().contains("row 1"));
}

/// The four-module floor of `examples/floor4.ron`: three modules lying in a U, a walker on top.
const FLOOR4: &str = include_str!("../examples/floor4.ron");

fn floor_sim() -> Simulator {
    let robot = Robot::new(RobotDescription::from_ron(FLOOR4, "floor4.ron").unwrap()).unwrap();
    Simulator::new(robot, SimConfig::default(), vec![], None).unwrap()
}

/// F3 swung round to F1's free end, the walker on F3's block A.
fn swung_and_walked() -> Vec<Bond> {
    vec![
        Bond(face("F1", Block::B, Face::End), face("F2", Block::A, Face::End)),
        Bond(face("F3", Block::B, Face::End), face("F1", Block::A, Face::End)),
        Bond(face("W", Block::A, Face::SideMinus), face("F3", Block::A, Face::SidePlus)),
    ]
}

#[test]
fn a_reconfiguration_sequence_is_the_shortest_and_holds_in_physics() {
    use mtran::reconfig::{ReconfigError, SearchSettings, confirm, plan_reconfiguration, plan_reconfiguration_to};
    let sim = floor_sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let target = swung_and_walked();
    let astar = plan_reconfiguration(&sim, &start, &target, &SearchSettings::default()).unwrap();
    let bfs =
        plan_reconfiguration(&sim, &start, &target, &SearchSettings { heuristic: false, ..SearchSettings::default() })
            .unwrap();
    println!(
        "A*: {} motions, {} expanded; BFS: {} motions, {} expanded",
        astar.moves.len(),
        astar.expanded,
        bfs.moves.len(),
        bfs.expanded
    );
    assert_eq!(astar.moves.len(), bfs.moves.len(), "A* with its heuristic finds a shortest sequence");
    assert_eq!(astar.moves.len(), 3);
    assert!(astar.expanded < bfs.expanded);
    // Weighted, the search still finds one, at most its weight times as long; and it stops at
    // its budget, saying how many it expanded.
    let weighted = SearchSettings { weight: 3, ..SearchSettings::default() };
    let w = plan_reconfiguration(&sim, &start, &target, &weighted).unwrap();
    println!("weight 3: {} motions, {} expanded", w.moves.len(), w.expanded);
    assert!(w.moves.len() <= 3 * astar.moves.len());
    let tight = SearchSettings { max_expansions: 1, ..SearchSettings::default() };
    match plan_reconfiguration(&sim, &start, &target, &tight) {
        Err(ReconfigError::Unreachable { expanded: 1, exhausted: false }) => {}
        other => panic!("{other:?}"),
    }
    // Every motion confirmed in physics, the bonds at the end the target's.
    let motions = confirm(&sim, &start, &astar, &MotionSettings::default()).unwrap();
    assert_eq!(motions.len(), 3);
    let end = &motions.last().unwrap().rollout.end;
    let bonds = &end.topology.as_ref().unwrap().bonds;
    let set = |bs: &[Bond]| {
        let mut v: Vec<(String, String)> = bs
            .iter()
            .map(|b| {
                let (x, y) = (b.0.to_string(), b.1.to_string());
                if x <= y { (x, y) } else { (y, x) }
            })
            .collect();
        v.sort();
        v
    };
    assert_eq!(set(bonds), set(&target));
    for m in &motions {
        assert!(m.rollout.is_valid() && m.rollout.bond_changes.len() == 1);
        println!("{} latched {:.4} u apart", m.module, m.rollout.bond_changes[0].distance);
    }
    // Replayed on other threads at once: the same motions bit for bit.
    let again: Vec<_> = std::thread::scope(|s| {
        let hs: Vec<_> =
            (0..2).map(|_| s.spawn(|| confirm(&sim, &start, &astar, &MotionSettings::default()).unwrap())).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for run in again {
        for (x, y) in run.iter().zip(&motions) {
            assert_eq!(x.rollout, y.rollout);
        }
    }
    // The structure the sequence made, its modules renamed (a library structure names its own):
    // searched for as a structure, any module may play any part; found as short or shorter.
    let mut made = end.topology.as_ref().unwrap().as_ref().clone();
    let rename = |n: &str| format!("S{}", ["W", "F1", "F2", "F3"].iter().position(|x| *x == n).unwrap());
    for m in made.modules.iter_mut() {
        m.name = rename(&m.name);
    }
    for Bond(a, b) in made.bonds.iter_mut() {
        a.module = rename(&a.module);
        b.module = rename(&b.module);
    }
    for a in made.actuators.iter_mut() {
        a.module = rename(&a.module);
    }
    for h in made.heading.iter_mut() {
        h.module = rename(&h.module);
    }
    made.reference = rename(&made.reference);
    made.name = "made".into();
    let structure = Robot::new(made).unwrap();
    assert!(sim.robot().recognise(&structure).is_none(), "the start is not that structure");
    let bfs_settings = SearchSettings { heuristic: false, ..SearchSettings::default() };
    let to = plan_reconfiguration_to(&sim, &start, &structure, &bfs_settings, None).unwrap();
    println!("to the structure: {} motions, {} expanded", to.moves.len(), to.expanded);
    assert!(!to.moves.is_empty() && to.moves.len() <= 3, "{:?}", to.moves);
    let three = Robot::builtin("caterpillar3").unwrap();
    assert!(matches!(
        plan_reconfiguration_to(&sim, &start, &three, &bfs_settings, None),
        Err(ReconfigError::ModuleCount { expected: 3, got: 4, .. })
    ));
    // A target naming a module the robot lacks, and a budget too small.
    let mut bad = target.clone();
    bad[0].0.module = "F9".into();
    assert!(matches!(
        plan_reconfiguration(&sim, &start, &bad, &SearchSettings::default()),
        Err(ReconfigError::UnknownModule { .. })
    ));
    let tight = SearchSettings { max_expansions: 1, heuristic: false, ..SearchSettings::default() };
    assert!(matches!(
        plan_reconfiguration(&sim, &start, &target, &tight),
        Err(ReconfigError::Unreachable { exhausted: false, .. })
    ));
}

#[test]
fn a_stop_ends_a_motion_and_a_search_at_once_and_loses_nothing() {
    use mtran::reconfig::{ReconfigError, SearchSettings, plan_motion_until, plan_reconfiguration_until};
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let stop = || true;
    let e = plan_motion_until(&sim, &start, "L1", &onto_r1b(), &MotionSettings::default(), Some(&stop)).unwrap_err();
    assert_eq!(e, MotionError::Physics(SimError::Cancelled));
    let floor = floor_sim();
    let s = floor.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let e = plan_reconfiguration_until(&floor, &s, &swung_and_walked(), &SearchSettings::default(), Some(&stop));
    assert_eq!(e.unwrap_err(), ReconfigError::Physics(SimError::Cancelled));
    // The state the caller had still plans the motion.
    assert!(plan_motion_until(&sim, &start, "L1", &onto_r1b(), &MotionSettings::default(), None).is_ok());
}

/// caterpillar3 lying flat: its middle module C2 (vertical joint axes) holds its block A and
/// swings C3, bonded beyond its block B, round beside C1.
#[test]
fn a_module_carries_the_module_beyond_it_round_and_hands_it_over() {
    use mtran::reconfig::{Pivot, SearchSettings, confirm, plan_pivot_until, plan_reconfiguration};
    let sim = Simulator::new(Robot::builtin("caterpillar3").unwrap(), SimConfig::default(), vec![], None).unwrap();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let tail = Bond(face("C1", Block::B, Face::End), face("C2", Block::A, Face::End));
    let head = Bond(face("C2", Block::B, Face::End), face("C3", Block::A, Face::End));
    let beside = Bond(face("C3", Block::A, Face::SidePlus), face("C1", Block::B, Face::SidePlus));
    let seq = plan_reconfiguration(&sim, &start, &[tail.clone(), beside.clone()], &SearchSettings::default()).unwrap();
    assert_eq!(seq.moves.len(), 1, "{:?}", seq.moves);
    let mv = &seq.moves[0];
    assert_eq!((mv.module.as_str(), mv.held, mv.carried.clone()), ("C2", Block::A, vec!["C3".to_string()]));
    assert_eq!(mv.release, head);
    // Without groups the search has no such motion.
    let alone = SearchSettings { max_carried: 0, max_expansions: 50, ..SearchSettings::default() };
    assert!(plan_reconfiguration(&sim, &start, &[tail.clone(), beside.clone()], &alone).is_err());

    // In physics: the faces latch and C2 lets go of C3 at the same step.
    let motions = confirm(&sim, &start, &seq, &MotionSettings::default()).unwrap();
    let m = &motions[0];
    assert_eq!(m.carried, vec!["C3".to_string()]);
    assert!(m.rollout.is_valid() && m.rollout.bond_changes.len() == 1);
    let latch = &m.rollout.bond_changes[0];
    println!("latched at {:.2} s, {:.4} u apart", latch.time, latch.distance);
    assert!(latch.distance <= 0.05, "{}", latch.distance);
    let robot = sim.robot_of(&m.rollout.end).unwrap();
    let key = |b: &Bond| {
        let (x, y) = (b.0.to_string(), b.1.to_string());
        if x <= y { (x, y) } else { (y, x) }
    };
    let mut got: Vec<_> = robot.description().bonds.iter().map(key).collect();
    let mut want = vec![key(&tail), key(&beside)];
    got.sort();
    want.sort();
    assert_eq!(got, want);
    // C3 now lies beside C1, on the ground: C3.A one unit from C1.B, C3.B from C1.A. (The
    // turn's reaction turns C1 on the ground too: the plan holds it still, the physics does
    // not; the next motion is planned from where it is.)
    let (before, after) = (sim.block_frames_of(&start).unwrap(), sim.block_frames_of(&m.rollout.end).unwrap());
    let (c1, c3) = (robot.module_index("C1").unwrap(), robot.module_index("C3").unwrap());
    for (x, y) in [(0, 1), (1, 0)] {
        let across = (after[c3][x].translation.vector - after[c1][y].translation.vector).norm();
        assert!((across - 1.0).abs() < 0.05, "{across}");
        assert!((after[c3][x].translation.z - before[c3][x].translation.z).abs() < 0.05);
    }
    let turned = (after[c1][0].translation.vector - before[c1][0].translation.vector).norm();
    println!("C1.A moved {turned:.2} u on the ground");

    // A release that would leave a loop, or split the robot, is refused by name.
    let pivot = Pivot { module: "C2".into(), held: Block::A, site: beside.clone(), release: vec![], angles: None };
    let e = plan_pivot_until(&sim, &start, &pivot, &MotionSettings::default(), None).unwrap_err();
    assert!(matches!(e, MotionError::BadRelease { .. }), "{e}");
    let both = Pivot { release: vec![tail.clone(), head.clone()], ..pivot.clone() };
    let e = plan_pivot_until(&sim, &start, &both, &MotionSettings::default(), None).unwrap_err();
    assert!(e.to_string().contains("one piece"), "{e}");
    let twice = Pivot { release: vec![head.clone(), head.clone()], ..pivot.clone() };
    let e = plan_pivot_until(&sim, &start, &twice, &MotionSettings::default(), None).unwrap_err();
    assert!(matches!(e, MotionError::BadRelease { .. }), "{e}");
    // Planned as the search chose it, the same motion as the search's.
    let planned = plan_pivot_until(&sim, &start, &mv.pivot(), &MotionSettings::default(), None).unwrap();
    assert_eq!(planned.waypoints.last().unwrap(), &mv.angles);
    // A site with neither face on what C2 carries.
    let wrong =
        Pivot { site: Bond(face("C1", Block::A, Face::SidePlus), face("C2", Block::A, Face::SidePlus)), ..pivot };
    let e = plan_pivot_until(&sim, &start, &wrong, &MotionSettings::default(), None).unwrap_err();
    assert!(matches!(e, MotionError::BadSite { .. }), "{e}");
}

#[test]
fn the_reconfig_command_plans_confirms_and_writes_the_sequence_and_says_why_not() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_reconfig")).args(args).output().unwrap();
        (out.status.code(), String::from_utf8_lossy(&out.stderr).into_owned())
    };
    let dir = std::env::temp_dir().join(format!("mtran-reconfig-cli-{}", std::process::id()));
    let out = dir.to_str().unwrap();
    // caterpillar3 lying flat: C2 swings C3 round beside C1, in one motion, confirmed.
    let (code, err) =
        run(&["caterpillar3", "--bond", "C1.B.End,C2.A.End", "--bond", "C3.A.SidePlus,C1.B.SidePlus", "--out", out]);
    assert_eq!(code, Some(0), "{err}");
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("reconfig.json")).unwrap()).unwrap();
    assert_eq!(record["confirmed"], true);
    let motions = record["motions"].as_array().unwrap();
    assert_eq!(motions.len(), 1, "{record}");
    assert_eq!((motions[0]["module"].as_str(), motions[0]["carried"][0].as_str()), (Some("C2"), Some("C3")));
    assert!(motions[0]["latch_distance"].as_f64().unwrap() <= 0.05, "{record}");
    assert!(std::fs::read_to_string(dir.join("reconfig.svg")).unwrap().contains("1 motion, each confirmed"));
    let _ = std::fs::remove_dir_all(&dir);
    // From its assembled angles, folded3's yaw joints at their limit (+-90 deg, which the
    // physics reads a hair past): it unfolds into caterpillar3 in two motions.
    let (code, err) = run(&["folded3", "--to", "caterpillar3", "--assembled", "--out", out]);
    assert_eq!(code, Some(0), "{err}");
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("reconfig.json")).unwrap()).unwrap();
    assert_eq!((record["confirmed"].as_bool(), record["motions"].as_array().map(Vec::len)), (Some(true), Some(2)));
    let _ = std::fs::remove_dir_all(&dir);
    // What it refuses, each with exit code 2 and the reason, writing nothing.
    for (args, says) in [
        (vec!["caterpillar5", "--to", "caterpillar3"], "has 3 modules, the robot 5"),
        (vec!["caterpillar5", "--to", "mini_walker", "--max-expansions", "3"], "no reconfiguration reaches the target"),
        (vec!["caterpillar5", "--bond", "C1.X.End,C2.A.End"], "the block is A or B"),
        (vec!["caterpillar5", "--bond", "C1.B.End,Q9.A.End"], "names a module the robot does not have"),
        (vec!["caterpillar5"], "name the target"),
        (vec!["no_such_robot", "--to", "caterpillar5"], "no_such_robot"),
    ] {
        let mut args = args;
        args.extend(["--out", out]);
        let (code, err) = run(&args);
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!dir.join("reconfig.json").exists(), "{args:?} wrote a record");
    }
}
