//! `plan`: plan a scenario with the kinodynamic RRT over the M-TRAN physics.
//!
//! ```text
//! cargo run --release --bin plan -- SCENARIO [--seed N] [--threads N] [--time-limit S]
//!                                            [--max-iterations N] [--out DIR]
//! ```
//! Exit code 0: solved and the replay confirmed it; 1: not solved within the limits (the
//! approximate result is still written); 2: bad input.

use clap::Parser;
use mtran::{Overrides, Scenario, System};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Plan how an M-TRAN robot reaches the goal of a scenario.
#[derive(Parser, Debug)]
#[command(version, about)]
struct Args {
    /// The scenario file (RON).
    scenario: PathBuf,
    /// Seed (overrides the scenario's).
    #[arg(long)]
    seed: Option<u64>,
    /// Threads for the candidate rollouts (overrides the scenario's; 0 = all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Wall-time limit in seconds.
    #[arg(long)]
    time_limit: Option<f64>,
    /// Iteration limit.
    #[arg(long)]
    max_iterations: Option<usize>,
    /// Output folder (default `out/<scenario name>/`).
    #[arg(long)]
    out: Option<PathBuf>,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("error: {msg}");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args = Args::parse();
    if let Some(t) = args.time_limit {
        if !(t.is_finite() && t > 0.0) {
            return fail(format!("--time-limit must be positive, got {t}"));
        }
    }
    if args.max_iterations == Some(0) {
        return fail("--max-iterations must be positive");
    }
    let scenario = match Scenario::load(&args.scenario) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let system = match System::new(scenario) {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let start = match system.start() {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let c = cancel.clone();
        let _ = ctrlc::set_handler(move || c.store(true, Ordering::Relaxed));
    }
    let overrides = Overrides {
        seed: args.seed,
        threads: args.threads,
        time_limit: args.time_limit,
        max_iterations: args.max_iterations,
        cancel: Some(cancel),
    };
    let name = system.scenario.name.clone();
    eprintln!("planning {name}: {} inputs, K = {}", system.inputs.len(), system.scenario.planner.candidates);
    let t0 = Instant::now();
    let mut last = Instant::now();
    let (sol, data) = system.plan(start.clone(), &overrides, &mut |p| {
        if last.elapsed().as_secs_f64() >= 1.0 {
            last = Instant::now();
            let rate = p.rollouts as f64 / p.elapsed.as_secs_f64().max(1e-9);
            eprint!(
                "\r  iteration {:6}  nodes {:6}  best distance {:7.2}  rollouts/s {:6.1}   ",
                p.iterations, p.nodes, p.best_distance, rate
            );
            let _ = std::io::stderr().flush();
        }
    });
    eprintln!();
    let path_inputs: Vec<usize> = sol.path[1..].iter().filter_map(|&v| data.vertices[v].input).collect();
    let replay = system.replay(&start, &path_inputs);
    let wall = t0.elapsed().as_secs_f64();
    let seed = overrides.seed.unwrap_or(system.scenario.planner.seed);
    let steps: Vec<_> = sol.path[1..]
        .iter()
        .map(|&v| {
            let vx = &data.vertices[v];
            serde_json::json!({
                "input_index": vx.input,
                "params": vx.input.map(|i| system.inputs[i]),
                "pose": [vx.state.pose.x, vx.state.pose.y, vx.state.pose.theta_deg],
            })
        })
        .collect();
    let plan = serde_json::json!({
        "scenario": name,
        "status": sol.status.name(),
        "goal_distance": match sol.status { mtran_rrt::PlannerStatus::Approximate { distance } => Some(distance), _ => None },
        "seed": seed,
        "settings": system.scenario.planner,
        "start": [start.pose.x, start.pose.y, start.pose.theta_deg],
        "path": steps,
        "counts": {"iterations": sol.iterations, "nodes": data.vertices.len(), "rollouts": sol.rollouts, "trapped": sol.trapped},
        "timings": {"wall_seconds": wall, "planning_seconds": sol.elapsed.as_secs_f64(),
                    "propagation_seconds": sol.propagation_time.as_secs_f64(),
                    "path_sim_seconds": path_inputs.len() as f64 * system.scenario.planner.dt},
        "replay": replay,
    });
    let tree = serde_json::json!({
        "vertices": data.vertices.iter().map(|v| [v.state.pose.x, v.state.pose.y, v.state.pose.theta_deg]).collect::<Vec<_>>(),
        "edges": data.edges().map(|(p, c, i)| serde_json::json!({"parent": p, "child": c, "input": i})).collect::<Vec<_>>(),
    });
    let mut csv = String::from("time,x_u,y_u,theta_deg");
    for n in system.sim.robot().actuator_names() {
        csv.push_str(&format!(",{n}_deg"));
    }
    csv.push('\n');
    for r in &replay.steps {
        for ((t, p), j) in r.times.iter().zip(&r.poses).zip(&r.joints) {
            csv.push_str(&format!("{t:.4},{:.5},{:.5},{:.3}", p.x, p.y, p.theta_deg));
            for a in j {
                csv.push_str(&format!(",{a:.3}"));
            }
            csv.push('\n');
        }
    }
    let svg = tree_svg(&system, &data, &sol.path);
    let out = args.out.unwrap_or_else(|| Path::new("out").join(&name));
    if let Err(e) = write_atomically(
        &out,
        &[
            ("plan.json", serde_json::to_string_pretty(&plan).expect("json")),
            ("tree.json", tree.to_string()),
            ("trajectory.csv", csv),
            ("tree.svg", svg),
        ],
    ) {
        return fail(format!("cannot write {}: {e}", out.display()));
    }
    eprintln!(
        "{}: {} iterations, {} nodes, {} rollouts, {:.1} s wall ({:.1} s in rollouts), path {} steps = {:.0} s simulated",
        sol.status.name(),
        sol.iterations,
        data.vertices.len(),
        sol.rollouts,
        wall,
        sol.propagation_time.as_secs_f64(),
        path_inputs.len(),
        path_inputs.len() as f64 * system.scenario.planner.dt
    );
    eprintln!(
        "replay: reached_goal {} collisions {} final pose {:?}; written to {}",
        replay.reached_goal,
        replay.collisions,
        replay.final_pose,
        out.display()
    );
    let solved = sol.status == mtran_rrt::PlannerStatus::Exact && replay.reached_goal && replay.collisions == 0;
    if solved { ExitCode::SUCCESS } else { ExitCode::from(1) }
}

/// Writes files into a fresh sibling folder, then swaps it into place, so that a failed run
/// never leaves a half-written or missing result of an earlier run.
fn write_atomically(dir: &Path, files: &[(&str, String)]) -> std::io::Result<()> {
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    let leaf = dir.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = parent.join(format!(".{leaf}.tmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp)?;
    for (name, text) in files {
        std::fs::write(tmp.join(name), text)?;
    }
    let old = parent.join(format!(".{leaf}.old-{}", std::process::id()));
    if dir.exists() {
        std::fs::rename(dir, &old)?;
    }
    std::fs::rename(&tmp, dir)?;
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}

/// The explored tree on the X-Y plane, the path thick, obstacles, start and goal (Fig. 13).
fn tree_svg(system: &System, data: &mtran_rrt::PlannerData<mtran::Node>, path: &[usize]) -> String {
    let b = system.scenario.bounds;
    let s = 20.0; // pixels per u
    let (w, h) = ((b.max[0] - b.min[0]) * s, (b.max[1] - b.min[1]) * s);
    let px = |x: f64| (x - b.min[0]) * s;
    let py = |y: f64| (b.max[1] - y) * s;
    let mut o = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\" stroke=\"black\"/>\n"
    );
    for ob in &system.scenario.obstacles {
        o.push_str(&format!(
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#bbb\" transform=\"rotate({:.1} {:.1} {:.1})\"/>\n",
            px(ob.center[0] - ob.size[0] / 2.0),
            py(ob.center[1] + ob.size[1] / 2.0),
            ob.size[0] * s,
            ob.size[1] * s,
            -ob.yaw_deg,
            px(ob.center[0]),
            py(ob.center[1])
        ));
    }
    for (p, c, _) in data.edges() {
        let (a, z) = (data.vertices[p].state.pose, data.vertices[c].state.pose);
        o.push_str(&format!(
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#49c\" stroke-width=\"1\"/>\n",
            px(a.x),
            py(a.y),
            px(z.x),
            py(z.y)
        ));
    }
    let pts: Vec<String> = path
        .iter()
        .map(|&v| format!("{:.1},{:.1}", px(data.vertices[v].state.pose.x), py(data.vertices[v].state.pose.y)))
        .collect();
    o.push_str(&format!("<polyline points=\"{}\" fill=\"none\" stroke=\"#c22\" stroke-width=\"4\"/>\n", pts.join(" ")));
    let (sx, sy, _) = system.scenario.start;
    let g = system.goal;
    o.push_str(&format!("<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"6\" fill=\"green\"/>\n", px(sx), py(sy)));
    o.push_str(&format!(
        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"orange\" stroke-width=\"3\"/>\n</svg>\n",
        px(g.position[0]),
        py(g.position[1]),
        g.position_tolerance * s
    ));
    o
}
