//! Docking in physics: a chain of four modules (`chain4.ron`) curls into a ring, its free ends
//! latch when they are aligned within the connector tolerance, and at the same physics step it
//! releases the bond in its middle; straightened, it is a chain in another order.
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
    let change = BondChange { make: vec![ring.clone()], release: vec![middle.clone()] };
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

    // Every joint to 45 deg, the change armed.
    let docks = [change.clone()];
    let curl =
        sim.rollout(&start, &params([-45.0, 45.0])?, 4.0, &RolloutOptions { docks: &docks, ..Default::default() })?;
    let Some(event) = curl.bond_changes.first() else {
        return Err("the ends never aligned".into());
    };
    println!("latched at t = {:.3} s with the faces {:.4} u apart", event.time, event.distance);

    // The switch itself, from the same motion stopped there.
    let before = sim.rollout(&start, &params([-45.0, 45.0])?, event.time, &RolloutOptions::default())?.end;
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
