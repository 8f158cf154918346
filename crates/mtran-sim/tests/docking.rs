//! Bonds made and released during a simulation: a chain of four modules curls into a ring,
//! its free ends latch and it opens at another bond, in one rollout; the switch moves no block
//! and keeps the motion; a rollout from the state after it continues it exactly; and changes
//! that cannot be made are refused with the reason.

use mtran_core::prelude::*;
use mtran_core::robot::{Block, Bond, BondChange, BondTolerance, Connector, Face};
use mtran_sim::*;

/// The robot of `examples/chain4.ron`: four modules in a line on the ground, joint axes
/// vertical, bonded end to end (P1.B to P2.A, P2.B to P3.A, P3.B to P4.A).
const CHAIN4: &str = include_str!("../examples/chain4.ron");

fn face(module: &str, block: Block, face: Face) -> Connector {
    Connector { module: module.into(), block, face }
}

/// The bond that closes the ring: P4's free end to P1's.
fn ring_bond() -> Bond {
    Bond(face("P4", Block::B, Face::End), face("P1", Block::A, Face::End))
}

/// The bond in the middle of the chain.
fn middle_bond() -> Bond {
    Bond(face("P2", Block::B, Face::End), face("P3", Block::A, Face::End))
}

/// Latch the ring's ends and release the middle: the chain P1-P2-P3-P4 becomes P3-P4-P1-P2.
fn open_in_the_middle() -> BondChange {
    BondChange { make: vec![ring_bond()], release: vec![middle_bond()], becomes: None }
}

fn sim() -> Simulator {
    let robot = Robot::new(RobotDescription::from_ron(CHAIN4, "chain4.ron").unwrap()).unwrap();
    Simulator::new(robot, SimConfig::default(), vec![], None).unwrap()
}

/// Every joint bent by 45 deg the same way round: eight turns of 45 deg close an octagon whose
/// sides are the links and the bonded block pairs, so P4's end comes to face P1's.
fn curl(sim: &Simulator) -> CoherentParams {
    sim.robot().space().params(&[0.0], &[-45.0, 45.0], &[0.0], 180.0).unwrap()
}

fn straighten(sim: &Simulator) -> CoherentParams {
    sim.robot().space().params(&[0.0], &[0.0, 0.0], &[0.0], 180.0).unwrap()
}

/// The largest distance between a block's centre in one frame and in the other, u, and the
/// largest angle between its orientations, degrees.
fn block_shift(a: &Frame, b: &Frame) -> (f64, f64) {
    let mut worst: (f64, f64) = (0.0, 0.0);
    for (p, q) in a.blocks.iter().zip(&b.blocks) {
        let d = ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
        // The angle of the rotation from one to the other, from its vector part (acos of the
        // dot product would turn rounding of 1e-8 into 0.02 deg).
        let rot =
            |x: &[f64; 7]| nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(x[6], x[3], x[4], x[5]));
        let rel = rot(p).inverse() * rot(q);
        let angle = 2.0 * rel.imag().norm().min(1.0).asin();
        worst = (worst.0.max(d), worst.1.max(angle.to_degrees()));
    }
    worst
}

/// Every joint to 45 deg the same way round, steadily over 2 s: the path of the docking
/// rollout.
fn curl_path(sim: &Simulator, start: &SimState) -> JointPath {
    let a = sim.joint_angles_of(start).unwrap();
    let curled: Vec<f64> = (0..8).map(|i| if i % 2 == 0 { -45.0 } else { 45.0 }).collect();
    JointPath { times: vec![0.0, 2.0], angles: vec![a, curled] }
}

/// The chain curled steadily for 2 s and held 1 s, the ring's ends armed to latch.
fn docking_rollout(sim: &Simulator, start: &SimState) -> Rollout {
    let docks = [open_in_the_middle()];
    sim.follow(start, &curl_path(sim, start), 1.0, &RolloutOptions { docks: &docks, ..Default::default() }).unwrap()
}

#[test]
fn a_curled_chain_latches_its_ends_and_opens_in_the_middle() {
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None).unwrap();
    let before = sim.alignment(&start, &ring_bond()).unwrap();
    assert!(before.distance > 5.0, "the ends start apart: {before:?}");

    let r = docking_rollout(&sim, &start);
    assert!(r.is_valid(), "{:?}", r.invalid);
    assert_eq!(r.bond_changes.len(), 1, "the change is made once");
    let event = &r.bond_changes[0];
    assert!(event.distance <= BondTolerance::CONNECTOR.distance, "{event:?}");
    assert!(event.time < 3.0);
    let topology = r.end.topology.as_ref().expect("the end state carries its new structure");
    let has = |b: &Bond| topology.bonds.iter().any(|x| x.0 == b.0 && x.1 == b.1);
    assert!(has(&ring_bond()) && !has(&middle_bond()), "{:?}", topology.bonds);
    assert_eq!(topology.bonds.len(), 3, "still a chain of four");
    println!("latched at t = {:.3} s, faces {:.4} u apart", event.time, event.distance);

    // The same motion up to the latch, without it: the state just before the switch.
    // The faces came to rest against each other after the joints reached their angles.
    let path = curl_path(&sim, &start);
    assert!(event.time > path.duration(), "{event:?}");
    let upto = sim.follow(&start, &path, event.time - path.duration(), &RolloutOptions::default()).unwrap();
    // They latched at the first step at which they came no closer: the step before, they were
    // still approaching.
    let dt = sim.config().dt;
    let gap = |t: f64| {
        let s = sim.follow(&start, &path, t - path.duration(), &RolloutOptions::default()).unwrap().end;
        sim.alignment(&s, &ring_bond()).unwrap().distance
    };
    let (d2, d1) = (gap(event.time - 2.0 * dt), gap(event.time - dt));
    let d0 = sim.alignment(&upto.end, &ring_bond()).unwrap().distance;
    assert!((d0 - event.distance).abs() < 1e-6, "{d0} {}", event.distance);
    assert!(d1 < d2 - 1e-5 && d0 >= d1 - 1e-5, "{d2} {d1} {d0}");
    let after = sim.rebond(&upto.end, &open_in_the_middle()).unwrap();
    // Nothing jumps: every block where it was.
    let (moved, turned) = block_shift(&sim.frame_of(&upto.end).unwrap(), &sim.frame_of(&after).unwrap());
    println!("at the switch: blocks moved at most {moved:.2e} u and turned {turned:.2e} deg");
    assert!(moved < 1e-4 && turned < 1e-3, "{moved} u, {turned} deg");
    // The rollout from the state after the switch is the rest of the docking rollout, bit for
    // bit.
    let held = path.angles[1].clone();
    let hold = JointPath { times: vec![0.0, path.duration() + 1.0 - event.time], angles: vec![held.clone(), held] };
    let rest = sim.follow(&after, &hold, 0.0, &RolloutOptions::default()).unwrap();
    assert_eq!(
        (&rest.end.root_pose, &rest.end.joint_coords, &rest.end.velocities, &rest.end.phases),
        (&r.end.root_pose, &r.end.joint_coords, &r.end.velocities, &r.end.phases)
    );
    assert_eq!(rest.end.topology, r.end.topology);

    // The new structure moves as one: straightened, it is the chain P3-P4-P1-P2, whose ends
    // are the faces that were bonded in the middle, and the latched faces stay together.
    let flat = sim.rollout(&r.end, &straighten(&sim), 4.0, &RolloutOptions::default()).unwrap();
    assert!(flat.is_valid(), "{:?}", flat.invalid);
    let ends = sim.alignment(&flat.end, &middle_bond()).unwrap();
    let latched = sim.alignment(&flat.end, &ring_bond()).unwrap();
    println!(
        "straightened: the released faces {:.2} u apart, the latched ones {:.4} u",
        ends.distance, latched.distance
    );
    assert!(ends.distance > 6.0, "{ends:?}");
    assert!((latched.distance - event.distance).abs() < 1e-3, "{latched:?} against {event:?}");

    // Replayed, and on other threads at once: bit-identical.
    let again: Vec<Rollout> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..3).map(|_| s.spawn(|| docking_rollout(&sim, &start))).collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for x in again {
        assert_eq!(x, r);
    }
}

/// The largest distance from a block centre in `a` to the nearest block centre in `b`, u
/// (for frames of two structures, whose blocks are listed in other orders).
fn nearest_shift(a: &Frame, b: &Frame) -> f64 {
    let d = |p: &[f64; 7], q: &[f64; 7]| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt();
    a.blocks.iter().map(|p| b.blocks.iter().map(|q| d(p, q)).fold(f64::INFINITY, f64::min)).fold(0.0, f64::max)
}

#[test]
fn a_change_that_forms_a_library_structure_hands_over_to_its_network() {
    // The ring opened in the middle is a chain of four again: armed to become `chain4`, the
    // chain P3-P4-P1-P2 takes chain4's description, played by its modules (chain4's P1 played
    // by one of its ends), and chain4's inputs drive it as they drive chain4.
    let sim = sim();
    let chain4 = RobotDescription::from_ron(CHAIN4, "chain4.ron").unwrap();
    let change = BondChange { becomes: Some(chain4.clone()), ..open_in_the_middle() };
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None).unwrap();
    let docks = [change.clone()];
    let path = curl_path(&sim, &start);
    let r = sim.follow(&start, &path, 1.0, &RolloutOptions { docks: &docks, ..Default::default() }).unwrap();
    assert!(r.is_valid(), "{:?}", r.invalid);
    assert_eq!(r.bond_changes.len(), 1);
    let event = &r.bond_changes[0];
    let topology = r.end.topology.as_ref().expect("a new structure");
    assert_eq!(topology.name, "chain4");
    // P3-P4-P1-P2 runs as chain4 does (each module's block B to the next one's A): P3 plays P1,
    // every module its blocks as they are named.
    let plays_p1 = topology.reference.clone();
    assert_eq!(plays_p1, "P3", "chain4's P1 is the new chain's first module");
    let a1 = topology.actuators.iter().find(|a| a.name == "a1").expect("chain4's actuator a1");
    assert_eq!(a1.module, plays_p1, "chain4's first oscillator drives the module that plays P1");
    let mut names: Vec<&str> = topology.modules.iter().map(|m| m.name.as_str()).collect();
    names.sort_unstable();
    assert_eq!(names, ["P1", "P2", "P3", "P4"], "the modules keep their names");

    // At the switch the structure is assembled as it is, its bonds exact: the latched faces,
    // 0.024 u apart, are pulled together, and no block moves further than that gap takes it
    // (the blocks beyond the latch, by the gap and the small turn that closes it).
    let upto = sim.follow(&start, &path, event.time - path.duration(), &RolloutOptions::default()).unwrap();
    let after = sim.rebond(&upto.end, &change).unwrap();
    let moved = nearest_shift(&sim.frame_of(&upto.end).unwrap(), &sim.frame_of(&after).unwrap());
    println!(
        "handed over at t = {:.3} s, latched {:.4} u apart; blocks moved at most {moved:.4} u",
        event.time, event.distance
    );
    assert!(moved <= 1.25 * event.distance, "{moved} u for a latch {} u apart", event.distance);
    // The path went on through chain4's actuators: the ring held curled after the switch, the
    // latched faces together, the released ones a block apart at most.
    let released = sim.alignment(&r.end, &middle_bond()).unwrap();
    assert!(released.distance < 1.5, "{released:?}");

    // chain4's hold straightens it, and chain4's curl closes the new chain's ends again: the
    // faces that were bonded in the middle meet, as P4's met P1's.
    let flat = sim.rollout(&r.end, &straighten(&sim), 4.0, &RolloutOptions::default()).unwrap();
    assert!(flat.is_valid(), "{:?}", flat.invalid);
    let apart = sim.alignment(&flat.end, &middle_bond()).unwrap();
    assert!(apart.distance > 6.0, "straightened: {apart:?}");
    let curled = sim.rollout(&flat.end, &curl(&sim), 4.0, &RolloutOptions::default()).unwrap();
    let ends = sim.alignment(&curled.end, &middle_bond()).unwrap();
    println!("straightened {:.2} u apart; curled by chain4's input, {:.3} u", apart.distance, ends.distance);
    assert!(ends.within(BondTolerance::CONNECTOR), "the new chain's ends meet: {ends:?}");

    // A structure the change does not make is refused, saying which.
    let caterpillar3 = Robot::builtin("caterpillar3").unwrap().description().clone();
    let wrong = BondChange { becomes: Some(caterpillar3), ..open_in_the_middle() };
    let e = sim.rebond(&upto.end, &wrong).unwrap_err().to_string();
    assert!(e.contains("caterpillar3"), "{e}");
}

#[test]
fn a_change_of_bonds_keeps_the_motion() {
    // Mid-curl, the joints turning fast: the same structure derived again (a change that makes
    // and releases nothing) moves on as the robot did; without its velocities it would not.
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None).unwrap();
    let moving = sim.rollout(&start, &curl(&sim), 0.06, &RolloutOptions::default()).unwrap().end;
    let derived = sim.rebond(&moving, &BondChange::default()).unwrap();
    assert!(derived.topology.is_some());
    let mut still = derived.clone();
    still.velocities.iter_mut().for_each(|v| *v = 0.0);
    let go = |s: &SimState| sim.rollout(s, &curl(&sim), 0.02, &RolloutOptions::default()).unwrap().end;
    let (plain, carried, stopped) = (go(&moving), go(&derived), go(&still));
    let frame = |s: &SimState| sim.frame_of(s).unwrap();
    let (d_carried, _) = block_shift(&frame(&plain), &frame(&carried));
    let (d_stopped, _) = block_shift(&frame(&plain), &frame(&stopped));
    println!(
        "after 0.02 s: {d_carried:.2e} u from the robot's own motion with velocities carried, {d_stopped:.2e} u without"
    );
    assert!(d_stopped > 0.02, "the robot was moving: {d_stopped}");
    assert!(d_carried < d_stopped / 20.0, "{d_carried} against {d_stopped}");
}

#[test]
fn changes_that_cannot_be_made_say_why() {
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None).unwrap();
    let refused = |s: &SimState, c: BondChange| match sim.rebond(s, &c) {
        Err(SimError::Rebond(e)) => e,
        other => panic!("expected a refusal, got {other:?}"),
    };
    // The ends are far apart in the straight chain.
    let e = refused(&start, open_in_the_middle());
    assert!(matches!(e, RobotError::NotAligned { .. }), "{e}");
    assert!(e.to_string().contains("P4.B.End") && e.to_string().contains("not aligned"), "{e}");
    // A bond the robot does not have.
    let e = refused(&start, BondChange { make: vec![], release: vec![ring_bond()], becomes: None });
    assert!(matches!(e, RobotError::NoSuchBond { .. }), "{e}");
    // Curled until the ends meet: latching them without releasing a bond closes a loop, and
    // releasing two splits the robot.
    let docks = [open_in_the_middle()];
    let r = sim.rollout(&start, &curl(&sim), 4.0, &RolloutOptions { docks: &docks, ..Default::default() }).unwrap();
    let t = r.bond_changes[0].time;
    let ring = sim.rollout(&start, &curl(&sim), t, &RolloutOptions::default()).unwrap().end;
    let e = refused(&ring, BondChange { make: vec![ring_bond()], release: vec![], becomes: None });
    assert!(matches!(e, RobotError::KinematicLoop { .. }), "{e}");
    let e = refused(&ring, BondChange { make: vec![], release: vec![middle_bond()], becomes: None });
    assert!(matches!(e, RobotError::TwoPieces { .. }), "{e}");
    let two = BondChange { make: vec![ring_bond()], release: vec![middle_bond(), r_first_bond()], becomes: None };
    assert!(matches!(refused(&ring, two), RobotError::TwoPieces { .. }));
    // The state is untouched by a refusal: the change can still be made from it.
    assert!(sim.rebond(&ring, &open_in_the_middle()).is_ok());
}

fn r_first_bond() -> Bond {
    Bond(face("P1", Block::B, Face::End), face("P2", Block::A, Face::End))
}

#[test]
fn a_joint_path_that_folds_the_chain_through_itself_is_refused() {
    // Every joint to a quarter turn the same way round: the chain's eight unit sides go round
    // a square twice, so P3 comes down through P1; the physics has no contacts between the
    // robot's blocks, so a followed path's own check must catch it.
    let sim = sim();
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None).unwrap();
    let a = sim.joint_angles_of(&start).unwrap();
    let folded: Vec<f64> = (0..8).map(|i| if i % 2 == 0 { -90.0 } else { 90.0 }).collect();
    let path = JointPath { times: vec![0.0, 2.0], angles: vec![a, folded] };
    let r = sim.follow(&start, &path, 0.5, &RolloutOptions::default()).unwrap();
    match r.invalid {
        Some(Invalid::SelfCollision { first, second }) => {
            println!("{} through {} at {:.2} s", sim.block_name(first), sim.block_name(second), r.times.last().unwrap())
        }
        other => panic!("expected blocks through each other, got {other:?}"),
    }
    // Half as far, the ring of the docking test: nothing goes through anything.
    let curled: Vec<f64> = (0..8).map(|i| if i % 2 == 0 { -45.0 } else { 45.0 }).collect();
    let start_angles = sim.joint_angles_of(&start).unwrap();
    let path = JointPath { times: vec![0.0, 1.0], angles: vec![start_angles, curled] };
    assert!(sim.follow(&start, &path, 0.5, &RolloutOptions::default()).unwrap().is_valid());
}
