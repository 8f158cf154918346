//! Reconfiguration sequences against the breadth-first optimum, on two robots: the four-module
//! floor (`floor4.ron`) and caterpillar5 lying flat (where modules carry the module beyond
//! them), for several target connection graphs: the planner's A* (heuristic: the target's bonds
//! not yet made) and breadth-first search, their sequence lengths and the configurations each
//! expanded (breadth-first within 8,000 configurations). Then the A* sequence of the longest instance of each robot confirmed in physics
//! and drawn (a panel per configuration: `OUT_DIR/floor4_reconfiguration.svg`,
//! `OUT_DIR/caterpillar5_reconfiguration.svg`); last, the same planner asked for one library
//! structure from another of the same modules (any module may play any part), A* on the
//! kinds of faces bonded, within `MAX_EXPANSIONS` configurations, each structure settled and
//! then turned in 2 s to its assembled joint angles (the description's: every block on the
//! lattice), held 1 s.
//!
//! ```sh
//! cargo run --release -p mtran --example reconfig_bfs [OUT_DIR [MAX_EXPANSIONS]]   # out, 1000
//! ```

use mtran::mtran_core::robot::{Block, Bond, Connector, Face, Robot};
use mtran::mtran_sim::{Pose2, SimConfig, SimState, Simulator};
use mtran::reconfig::{
    SearchSettings, Sequence, confirm, plan_reconfiguration, plan_reconfiguration_to, sequence_panels, start_state,
};
use mtran::report::sequence_svg;

fn c(module: &str, block: Block, face: Face) -> Connector {
    Connector { module: module.into(), block, face }
}

/// Block B's end of `a` to block A's end of `b`.
fn chain(a: &str, b: &str) -> Bond {
    Bond(c(a, Block::B, Face::End), c(b, Block::A, Face::End))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out = std::env::args().nth(1).unwrap_or_else(|| "out".into());
    let budget: usize = std::env::args().nth(2).map(|s| s.parse()).transpose()?.unwrap_or(1000);
    std::fs::create_dir_all(&out)?;

    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/floor4.ron");
    let sim = Simulator::new(Robot::load(path)?, SimConfig::default(), vec![], None)?;
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    let floor = [chain("F1", "F2"), chain("F2", "F3")];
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
    println!("floor4 (4 modules):\n");
    let longest = table(&sim, &start, &instances);
    draw(&sim, &start, longest, "floor4", &format!("{out}/floor4_reconfiguration.svg"))?;

    let sim = Simulator::new(Robot::builtin("caterpillar5").expect("built in"), SimConfig::default(), vec![], None)?;
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    let side = |a: &str, ab: Block, fa: Face, b: &str, bb: Block, fb: Face| Bond(c(a, ab, fa), c(b, bb, fb));
    let (plus, minus) = (Face::SidePlus, Face::SideMinus);
    let head_beside = |f| side("C5", Block::A, f, "C3", Block::B, f);
    let tail_beside = |f| side("C1", Block::B, f, "C3", Block::A, f);
    let instances: Vec<(&str, Vec<Bond>)> = vec![
        ("C5 handed over beside C3", vec![chain("C1", "C2"), chain("C2", "C3"), chain("C3", "C4"), head_beside(plus)]),
        ("C4 goes with C5 beside C3", vec![chain("C1", "C2"), chain("C2", "C3"), chain("C4", "C5"), head_beside(plus)]),
        ("C1 handed over beside C3", vec![chain("C2", "C3"), chain("C3", "C4"), chain("C4", "C5"), tail_beside(plus)]),
        (
            "C1 and C5 beside C3, either side",
            vec![chain("C2", "C3"), chain("C3", "C4"), head_beside(plus), tail_beside(minus)],
        ),
        (
            "C1 and C5 beside C3, one side",
            vec![chain("C2", "C3"), chain("C3", "C4"), head_beside(plus), tail_beside(plus)],
        ),
    ];
    println!("\ncaterpillar5 (5 modules, groups of up to 2 carried):\n");
    let longest = table(&sim, &start, &instances);
    draw(&sim, &start, longest, "caterpillar5", &format!("{out}/caterpillar5_reconfiguration.svg"))?;

    println!("\nlibrary structures, A* on the kinds of faces bonded, {budget} configurations at most:\n");
    for (from, to) in
        [("mini_walker", "caterpillar5"), ("caterpillar5", "mini_walker"), ("nine_module", "caterpillar9")]
    {
        let robot = Robot::builtin(from).expect("built in");
        let sim = Simulator::new(robot.clone(), SimConfig::default(), vec![], None)?;
        let start = start_state(&sim, true)?;
        let target = Robot::builtin(to).expect("built in");
        let settings = SearchSettings { max_expansions: budget, ..SearchSettings::default() };
        let t = std::time::Instant::now();
        match plan_reconfiguration_to(&sim, &start, &target, &settings, None) {
            Ok(seq) => println!(
                "{from} to {to}: {} motions, {} configurations expanded, {:.1} s",
                seq.moves.len(),
                seq.expanded,
                t.elapsed().as_secs_f64()
            ),
            Err(e) => println!("{from} to {to}: {e} ({:.1} s)", t.elapsed().as_secs_f64()),
        }
    }
    Ok(())
}

/// Prints the A* and breadth-first table of `instances` from `start`; the longest A* sequence.
fn table<'a>(sim: &Simulator, start: &SimState, instances: &'a [(&'a str, Vec<Bond>)]) -> Option<(&'a str, Sequence)> {
    println!("| target | A* motions | BFS motions (optimum) | A* expanded | BFS expanded |");
    println!("|---|---|---|---|---|");
    let mut longest: Option<(&str, Sequence)> = None;
    for (name, target) in instances {
        let a = plan_reconfiguration(sim, start, target, &SearchSettings::default());
        let bfs = SearchSettings { heuristic: false, max_expansions: 8000, ..SearchSettings::default() };
        let b = plan_reconfiguration(sim, start, target, &bfs);
        match (a, b) {
            (Ok(a), Ok(b)) => {
                println!("| {name} | {} | {} | {} | {} |", a.moves.len(), b.moves.len(), a.expanded, b.expanded);
                if longest.as_ref().is_none_or(|(_, l)| a.moves.len() > l.moves.len()) {
                    longest = Some((*name, a));
                }
            }
            (a, b) => println!("| {name} | {:?} | {:?} | | |", a.err(), b.err()),
        }
    }
    longest
}

/// Confirms `sequence` in physics from `start` and draws it to `path`.
fn draw(
    sim: &Simulator,
    start: &SimState,
    sequence: Option<(&str, Sequence)>,
    robot: &str,
    path: &str,
) -> Result<(), Box<dyn std::error::Error>> {
    let Some((name, seq)) = sequence else { return Ok(()) };
    let motions = confirm(sim, start, &seq, &SearchSettings::default().motion)?;
    println!("\n{name}: {} motions confirmed in physics", motions.len());
    let panels = sequence_panels(sim, start, &motions)?;
    let modules: Vec<String> = sim.robot().description().modules.iter().map(|m| m.name.clone()).collect();
    let title = format!("{robot}: {name}, {} motions, each confirmed in physics", motions.len());
    std::fs::write(path, sequence_svg(&title, &panels, &modules))?;
    println!("wrote {path}");
    for m in &motions {
        let e = &m.rollout.bond_changes[0];
        println!(
            "  {} (carrying {:?}) to {:?}: bonds {} to {}, releases {} to {}, latched at {:.2} s, {:.4} u apart",
            m.module,
            m.carried,
            m.waypoints.last().unwrap(),
            m.change.make[0].0,
            m.change.make[0].1,
            m.change.release[0].0,
            m.change.release[0].1,
            e.time,
            e.distance
        );
    }
    Ok(())
}
