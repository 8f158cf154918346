//! What a confirmed reconfiguration sequence gives its reader: its figure (a panel per
//! configuration, [`sequence_panels`] for [`crate::report::sequence_svg`]) and its record
//! ([`sequence_json`], the `reconfig` command's `reconfig.json`).

use super::{Motion, Sequence};
use crate::report::SequencePanel;
use mtran_core::robot::{Bond, Connector};
use mtran_sim::{SimError, SimState, Simulator};
use serde_json::{Value, json};

/// The panels of a sequence confirmed in physics from `start`: the start, then the robot where
/// each motion left it, captioned with the module, what it carried and the motion's duration,
/// with the bond it made marked at the midpoint of its two faces.
pub fn sequence_panels(sim: &Simulator, start: &SimState, motions: &[Motion]) -> Result<Vec<SequencePanel>, SimError> {
    let mut panels = vec![SequencePanel { caption: "start".into(), frame: sim.frame_of(start)?, made: None }];
    for (i, m) in motions.iter().enumerate() {
        let end = &m.rollout.end;
        let blocks = sim.block_frames_of(end)?;
        let robot = sim.robot_of(end)?;
        let centre = |c: &Connector| {
            let k = robot.module_index(&c.module).expect("a bond of the robot names its modules");
            let p = blocks[k][c.block.index()].translation.vector;
            [p.x, p.y, p.z]
        };
        let made = m.change.make.first().map(|bond| {
            let (a, b) = (centre(&bond.0), centre(&bond.1));
            (bond.clone(), [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, (a[2] + b[2]) / 2.0])
        });
        let carrying = if m.carried.is_empty() { String::new() } else { format!(" with {}", m.carried.join(", ")) };
        let caption = format!("{}: {}{carrying} ({:.0} s)", i + 1, m.module, m.path.duration());
        panels.push(SequencePanel { caption, frame: sim.frame_of(end)?, made });
    }
    Ok(panels)
}

/// A bond as its two connectors' names.
fn pair(b: &Bond) -> [String; 2] {
    [b.0.to_string(), b.1.to_string()]
}

/// A sequence as JSON: `moves` (as planned: `module`, `held`, `carried`, `site` made,
/// `release`d, the module's joint `angles` at the end, degrees), `expanded` and `seen`
/// configurations, and, where it was confirmed in physics, `motions` (per motion `module`,
/// `carried`, `made`, `released`, the joint path's `duration` (s), the physics time it
/// `latched_at` (s) and the largest `latch_distance` between the faces it bonded (u)).
pub fn sequence_json(seq: &Sequence, motions: &[Motion]) -> Value {
    let moves: Vec<Value> = seq
        .moves
        .iter()
        .map(|m| {
            json!({
                "module": m.module,
                "held": format!("{:?}", m.held),
                "carried": m.carried,
                "site": pair(&m.site),
                "release": pair(&m.release),
                "angles": m.angles,
            })
        })
        .collect();
    let confirmed: Vec<Value> = motions
        .iter()
        .map(|m| {
            let latch = m.rollout.bond_changes.first();
            json!({
                "module": m.module,
                "carried": m.carried,
                "made": m.change.make.iter().map(pair).collect::<Vec<_>>(),
                "released": m.change.release.iter().map(pair).collect::<Vec<_>>(),
                "duration": m.path.duration(),
                "latched_at": latch.map(|e| e.time),
                "latch_distance": latch.map(|e| e.distance),
            })
        })
        .collect();
    json!({ "moves": moves, "expanded": seq.expanded, "seen": seq.seen, "motions": confirmed })
}

/// The robot settled at the origin, then (with `assembled`) its joints driven in 2 s to the
/// angles its description is assembled at ([`assembled_path`](crate::reshape::assembled_path))
/// and held for a second: the start of a search
/// between library structures, whose descriptions give the shape each is drawn in.
pub fn start_state(sim: &Simulator, assembled: bool) -> Result<SimState, SimError> {
    let settled = sim.settle(mtran_sim::Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    if !assembled {
        return Ok(settled);
    }
    // The reshaping's own path to the assembled angles (a joint held a hair past its range
    // starts at the limit), taken in 2 s.
    let mut path = crate::reshape::assembled_path(sim, &settled)?;
    path.times[1] = 2.0;
    Ok(sim.follow(&settled, &path, 1.0, &mtran_sim::RolloutOptions::default())?.end)
}
