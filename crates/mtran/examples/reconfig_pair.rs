//! The reconfiguration planner asked for one library structure from another (`FROM TO [MAX_EXPANSIONS]`).
//! Tries the reconfiguration planner between two library structures with the same modules.
use mtran::mtran_core::robot::Robot;
use mtran::mtran_sim::{Pose2, SimConfig, Simulator};
use mtran::reconfig::{SearchSettings, plan_reconfiguration_to};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let (from, to) = (Robot::builtin(&args[1]).expect("from"), Robot::builtin(&args[2]).expect("to"));
    let max: usize = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(5000);
    let sim = Simulator::new(from, SimConfig::default(), vec![], None)?;
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None)?;
    println!("angles {:?}", sim.joint_angles_of(&start)?);
    let settings = SearchSettings { heuristic: false, max_expansions: max, ..SearchSettings::default() };
    let t = std::time::Instant::now();
    match plan_reconfiguration_to(&sim, &start, &to, &settings, None) {
        Ok(seq) => {
            println!(
                "{} motions, {} expanded, {} seen, {:.1} s",
                seq.moves.len(),
                seq.expanded,
                seq.seen,
                t.elapsed().as_secs_f64()
            );
            for m in &seq.moves {
                println!("  {} {} to {} {:?}", m.module, m.site.0, m.site.1, m.angles);
            }
        }
        Err(e) => println!("{e} ({:.1} s)", t.elapsed().as_secs_f64()),
    }
    Ok(())
}
