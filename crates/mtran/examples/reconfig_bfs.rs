//! Reconfiguration sequences against the breadth-first optimum: on the four-module floor
//! (`floor4.ron`), for several target connection graphs, the planner's A* (heuristic: the
//! target's bonds not yet made) and breadth-first search, their sequence lengths and the
//! configurations each expanded; then the A* sequence of the longest confirmed in physics and
//! drawn (`reconfiguration.svg`, a panel per configuration); last, the same planner asked for
//! the nine-module walker's way to the single-thread caterpillar of the same modules (any
//! module may play any part), breadth-first.
//!
//! ```sh
//! cargo run --release -p mtran --example reconfig_bfs [OUT.svg]   # default out/reconfiguration.svg
//! ```

use mtran::mtran_core::robot::{Block, Bond, Connector, Face, Robot};
use mtran::mtran_sim::{Pose2, SimConfig, Simulator};
use mtran::reconfig::{SearchSettings, confirm, plan_reconfiguration, plan_reconfiguration_to};
use mtran::report::{SequencePanel, sequence_svg};

fn c(module: &str, block: Block, face: Face) -> Connector {
    Connector { module: module.into(), block, face }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/floor4.ron");
    let sim = Simulator::new(Robot::load(path)?, SimConfig::default(), vec![], None)?;
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    let floor = [
        Bond(c("F1", Block::B, Face::End), c("F2", Block::A, Face::End)),
        Bond(c("F2", Block::B, Face::End), c("F3", Block::A, Face::End)),
    ];
    let w_on =
        |block: Block, module: &str, on: Block| Bond(c("W", block, Face::SideMinus), c(module, on, Face::SidePlus));
    let f3_swung = Bond(c("F3", Block::B, Face::End), c("F1", Block::A, Face::End));
    let with = |extra: Vec<Bond>| floor.iter().cloned().chain(extra).collect::<Vec<_>>();
    let instances: Vec<(&str, Vec<Bond>)> = vec![
        ("W onto F2.B", with(vec![w_on(Block::B, "F2", Block::B)])),
        ("W onto F3.A", with(vec![w_on(Block::A, "F3", Block::A)])),
        ("W onto F2.A", with(vec![w_on(Block::A, "F2", Block::A)])),
        ("W back onto F1.B", with(vec![w_on(Block::B, "F1", Block::B)])),
        ("F3 swung to F1, W onto F2.B", vec![floor[0].clone(), f3_swung.clone(), w_on(Block::B, "F2", Block::B)]),
        ("F3 swung to F1, W onto F3.A", vec![floor[0].clone(), f3_swung.clone(), w_on(Block::A, "F3", Block::A)]),
    ];
    println!("| target | A* motions | BFS motions (optimum) | A* expanded | BFS expanded |");
    println!("|---|---|---|---|---|");
    let mut longest = None;
    for (name, target) in &instances {
        let a = plan_reconfiguration(&sim, &start, target, &SearchSettings::default());
        let b = plan_reconfiguration(
            &sim,
            &start,
            target,
            &SearchSettings { heuristic: false, ..SearchSettings::default() },
        );
        match (a, b) {
            (Ok(a), Ok(b)) => {
                println!("| {name} | {} | {} | {} | {} |", a.moves.len(), b.moves.len(), a.expanded, b.expanded);
                if longest
                    .as_ref()
                    .is_none_or(|(_, l): &(&str, mtran::reconfig::Sequence)| a.moves.len() > l.moves.len())
                {
                    longest = Some((*name, a));
                }
            }
            (a, b) => println!("| {name} | {:?} | {:?} | | |", a.err(), b.err()),
        }
    }
    if let Some((name, seq)) = longest {
        let motions = confirm(&sim, &start, &seq, &SearchSettings::default().motion)?;
        println!("\n{name}: {} motions confirmed in physics", motions.len());
        let mut panels = vec![SequencePanel { caption: "start".into(), frame: sim.frame_of(&start)?, made: None }];
        for (i, m) in motions.iter().enumerate() {
            let end = &m.rollout.end;
            let bond = m.change.make[0].clone();
            let blocks = sim.block_frames_of(end)?;
            let robot = sim.robot_of(end)?;
            let centre = |c: &Connector| {
                let p = blocks[robot.module_index(&c.module).unwrap()][c.block.index()].translation.vector;
                [p.x, p.y, p.z]
            };
            let (a, b) = (centre(&bond.0), centre(&bond.1));
            let mid = [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0, (a[2] + b[2]) / 2.0];
            let caption = format!("{}: {} moves ({:.0} s)", i + 1, m.module, m.path.duration());
            panels.push(SequencePanel { caption, frame: sim.frame_of(end)?, made: Some((bond, mid)) });
        }
        let modules: Vec<String> = sim.robot().description().modules.iter().map(|m| m.name.clone()).collect();
        let svg = sequence_svg(
            &format!("floor4: {name}, {} motions, each confirmed in physics", motions.len()),
            &panels,
            &modules,
        );
        let out = std::env::args().nth(1).unwrap_or_else(|| "out/reconfiguration.svg".into());
        if let Some(dir) = std::path::Path::new(&out).parent() {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(&out, svg)?;
        println!("wrote {out}");
        for m in &motions {
            let e = &m.rollout.bond_changes[0];
            println!(
                "  {} to {:?}: bonds {} to {}, latched at {:.2} s, {:.4} u apart",
                m.module,
                m.waypoints.last().unwrap(),
                m.change.make[0].0,
                m.change.make[0].1,
                e.time,
                e.distance
            );
        }
    }
    walker_to_caterpillar()?;
    Ok(())
}

/// The nine-module walker, settled flat, to caterpillar9, by the motions the planner knows.
fn walker_to_caterpillar() -> Result<(), Box<dyn std::error::Error>> {
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None)?;
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    let caterpillar9 = Robot::builtin("caterpillar9").expect("built in");
    let settings = SearchSettings { heuristic: false, ..SearchSettings::default() };
    let t = std::time::Instant::now();
    match plan_reconfiguration_to(&sim, &start, &caterpillar9, &settings, None) {
        Ok(seq) => println!(
            "nine_module to caterpillar9: {} motions, {} configurations expanded, {:.1} s",
            seq.moves.len(),
            seq.expanded,
            t.elapsed().as_secs_f64()
        ),
        Err(e) => println!("nine_module to caterpillar9: {e} ({:.1} s)", t.elapsed().as_secs_f64()),
    }
    Ok(())
}
