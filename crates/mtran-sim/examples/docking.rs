//! Docking in physics: a chain of four modules (`chain4.ron`) curls into a ring along a joint
//! path, its free ends latch once they are aligned within the connector tolerance and come no
//! closer, and at the same physics step it releases the bond in its middle; straightened by
//! its oscillators, it is a chain in another order.
//!
//! ```sh
//! cargo run --release -p mtran-sim --example docking
//! ```

use mtran_core::prelude::*;
use mtran_core::robot::{Block, Bond, BondChange, BondTolerance, Connector, Face};
use mtran_sim::*;

fn face(module: &str, block: Block, face: Face) -> Connector {
    Connector { module: module.into(), block, face }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/chain4.ron");
    let sim = Simulator::new(Robot::load(path)?, SimConfig::default(), vec![], None)?;
    let ring = Bond(face("P4", Block::B, Face::End), face("P1", Block::A, Face::End));
    let middle = Bond(face("P2", Block::B, Face::End), face("P3", Block::A, Face::End));
    let change = BondChange { make: vec![ring.clone()], release: vec![middle.clone()], becomes: None };
    let params = |beta: [f64; 2]| sim.robot().space().params(&[0.0], &beta, &[0.0], 180.0);

    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 0.5, None)?;
    let tol = BondTolerance::CONNECTOR;
    println!(
        "connector tolerance: {:.3} u ({:.0} mm), {:.1} deg",
        tol.distance,
        tol.distance * U * 1000.0,
        tol.angle_deg
    );
    println!("start: P4's end {:.2} u from P1's", sim.alignment(&start, &ring)?.distance);

    // Every joint steadily to 45 deg over 2 s and held, the change armed.
    let docks = [change.clone()];
    let a = sim.joint_angles_of(&start)?;
    let curled: Vec<f64> = (0..8).map(|i| if i % 2 == 0 { -45.0 } else { 45.0 }).collect();
    let path = JointPath { times: vec![0.0, 2.0], angles: vec![a, curled] };
    let curl = sim.follow(&start, &path, 1.0, &RolloutOptions { docks: &docks, ..Default::default() })?;
    let Some(event) = curl.bond_changes.first() else {
        return Err("the ends never aligned".into());
    };
    println!("latched at t = {:.3} s with the faces {:.4} u apart", event.time, event.distance);

    // The switch itself, from the same motion stopped there.
    let before = sim.follow(&start, &path, (event.time - path.duration()).max(0.0), &RolloutOptions::default())?.end;
    let after = sim.rebond(&before, &change)?;
    let (a, b) = (sim.frame_of(&before)?, sim.frame_of(&after)?);
    let moved = a
        .blocks
        .iter()
        .zip(&b.blocks)
        .map(|(p, q)| ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    println!("at the switch the blocks moved at most {moved:.1e} u");
    let bonds = |s: &SimState| {
        let d = s.topology.as_deref().unwrap_or(sim.robot().description());
        d.bonds.iter().map(|b| format!("{}-{}", b.0, b.1)).collect::<Vec<_>>().join(", ")
    };
    println!("bonds before: {}\nbonds after:  {}", bonds(&before), bonds(&curl.end));

    // Straightened, the chain is P3-P4-P1-P2.
    let flat = sim.rollout(&curl.end, &params([0.0, 0.0])?, 4.0, &RolloutOptions::default())?;
    println!(
        "straightened ({}): P2 and P3 now {:.2} u apart, P4 and P1 {:.4} u",
        if flat.is_valid() { "valid" } else { "invalid" },
        sim.alignment(&flat.end, &middle)?.distance,
        sim.alignment(&flat.end, &ring)?.distance
    );
    Ok(())
}
