//! A finished planning run and everything written about it: `plan.json`, `tree.json`,
//! `trajectory.csv`, `tree.svg` and `snapshots.svg`. The `plan` command and the Python
//! bindings both produce their outputs here, so the two never disagree.

use crate::{Node, Overrides, Replay, System};
use mtran_rrt::{PlannerData, PlannerStatus, Progress, Solution};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use std::fmt::Write as _;
use std::path::Path;
use std::time::Instant;

/// One planning run: the planner's solution and tree, the replay of its path and timings.
pub struct PlanRun {
    /// The settled start node.
    pub start: Node,
    /// The planner's answer.
    pub solution: Solution,
    /// The explored tree.
    pub data: PlannerData<Node>,
    /// The replay of the path from the start in a fresh simulation.
    pub replay: Replay,
    /// The seed used.
    pub seed: u64,
    /// Wall time of the whole run (settling, planning, replay), s.
    pub wall_seconds: f64,
}

impl System {
    /// The steps of a replayed path (`inputs` in order) that have the robot under an overhead
    /// obstacle (one whose underside is above the ground) at any of the step's snapshots, with
    /// whether the step's input keeps the flat stance (leg offsets beta2..4 all at or below
    /// zero). In fig12 a step with the robot's middle under the bar must be flat (the legged
    /// stance does not fit); one with only an end of the robot under it need not be.
    pub fn steps_under_overhead(&self, replay: &Replay, inputs: &[usize]) -> Vec<UnderStep> {
        let overhead = self.overhead_obstacles();
        let mut out = Vec::new();
        for (k, (step, &input)) in replay.steps.iter().zip(inputs).enumerate() {
            let under = step.frames.iter().any(|f| {
                f.blocks.iter().any(|b| overhead.iter().any(|o| crate::footprint_distance(o, b[0], b[1]) == 0.0))
            });
            if under {
                let beta = self.inputs[input].beta();
                out.push(UnderStep { step: k, input, flat: beta[1..4].iter().all(|&v| v <= 0.0) });
            }
        }
        out
    }

    /// Plans from `start` (see [`System::start`]) with `overrides`, and replays the path.
    pub fn run(&self, start: Node, overrides: &Overrides, progress: &mut (dyn FnMut(&Progress) + Send)) -> PlanRun {
        let t0 = Instant::now();
        let (solution, data) = self.plan(start.clone(), overrides, progress);
        let inputs = path_inputs(&solution, &data);
        let replay = self.replay(&start, &inputs);
        PlanRun {
            start,
            solution,
            data,
            replay,
            seed: overrides.seed.unwrap_or(self.scenario.planner.seed),
            wall_seconds: t0.elapsed().as_secs_f64(),
        }
    }
}

fn path_inputs(solution: &Solution, data: &PlannerData<Node>) -> Vec<usize> {
    solution.path.iter().skip(1).filter_map(|&v| data.vertices[v].input).collect()
}

impl PlanRun {
    /// The input indices along the path, in order.
    pub fn path_inputs(&self) -> Vec<usize> {
        path_inputs(&self.solution, &self.data)
    }

    /// Solved: an exact solution whose replay reaches the goal without touching anything.
    pub fn solved(&self) -> bool {
        self.solution.status == PlannerStatus::Exact && self.replay.reached_goal && self.replay.collisions == 0
    }

    /// The path's steps that have the robot under an overhead obstacle, with their stance:
    /// see [`System::steps_under_overhead`].
    pub fn steps_under_overhead(&self, system: &System) -> Vec<UnderStep> {
        system.steps_under_overhead(&self.replay, &self.path_inputs())
    }

    /// The content of `plan.json`.
    pub fn plan_json(&self, system: &System) -> serde_json::Value {
        let steps: Vec<_> = self
            .solution
            .path
            .iter()
            .skip(1)
            .map(|&v| {
                let vx = &self.data.vertices[v];
                serde_json::json!({
                    "input_index": vx.input,
                    "params": vx.input.map(|i| system.inputs[i]),
                    "pose": [vx.state.pose.x, vx.state.pose.y, vx.state.pose.theta_deg],
                })
            })
            .collect();
        let s = &self.solution;
        let n_steps = self.path_inputs().len();
        serde_json::json!({
            "scenario": system.scenario.name,
            "status": s.status.name(),
            "goal_distance": match s.status { PlannerStatus::Approximate { distance } => Some(distance), _ => None },
            "seed": self.seed,
            "settings": system.scenario.planner,
            "start": [self.start.pose.x, self.start.pose.y, self.start.pose.theta_deg],
            "path": steps,
            "counts": {"iterations": s.iterations, "nodes": self.data.vertices.len(), "rollouts": s.rollouts, "trapped": s.trapped},
            "timings": {"wall_seconds": self.wall_seconds, "planning_seconds": s.elapsed.as_secs_f64(),
                        "propagation_seconds": s.propagation_time.as_secs_f64(),
                        "path_sim_seconds": n_steps as f64 * system.scenario.planner.dt},
            "replay": self.replay,
            "under_overhead": self.steps_under_overhead(system),
        })
    }

    /// The content of `tree.json`: vertex poses `[X, Y, Theta]` and edges with their inputs.
    pub fn tree_json(&self) -> serde_json::Value {
        let d = &self.data;
        serde_json::json!({
            "vertices": d.vertices.iter().map(|v| [v.state.pose.x, v.state.pose.y, v.state.pose.theta_deg]).collect::<Vec<_>>(),
            "edges": d.edges().map(|(p, c, i)| serde_json::json!({"parent": p, "child": c, "input": i})).collect::<Vec<_>>(),
        })
    }

    /// The content of `trajectory.csv`: time, Module 1's pose and every joint angle along the
    /// replayed path, at the simulator's sample rate.
    pub fn trajectory_csv(&self, system: &System) -> String {
        let mut csv = String::from("time,x_u,y_u,theta_deg");
        for n in system.sim.robot().actuator_names() {
            let _ = write!(csv, ",{n}_deg");
        }
        csv.push('\n');
        for (k, r) in self.replay.steps.iter().enumerate() {
            // Each step starts where the last ended: skip the repeated first sample.
            let skip = usize::from(k > 0);
            for ((t, p), j) in r.times.iter().zip(&r.poses).zip(&r.joints).skip(skip) {
                let _ = write!(csv, "{t:.4},{:.5},{:.5},{:.3}", p.x, p.y, p.theta_deg);
                for a in j {
                    let _ = write!(csv, ",{a:.3}");
                }
                csv.push('\n');
            }
        }
        csv
    }

    /// `tree.svg`: the explored tree on the X-Y plane, the path thick, obstacles, start and goal
    /// (the paper's Fig. 13).
    pub fn tree_svg(&self, system: &System) -> String {
        let view = View::new(system, 20.0);
        let mut o = view.header(view.h);
        view.obstacles_top(&mut o, system);
        for (p, c, _) in self.data.edges() {
            let (a, z) = (self.data.vertices[p].state.pose, self.data.vertices[c].state.pose);
            let _ = writeln!(
                o,
                "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"#49c\" stroke-width=\"1\"/>",
                view.px(a.x),
                view.py(a.y),
                view.px(z.x),
                view.py(z.y)
            );
        }
        let pts: Vec<String> = self
            .solution
            .path
            .iter()
            .map(|&v| {
                let p = self.data.vertices[v].state.pose;
                format!("{:.1},{:.1}", view.px(p.x), view.py(p.y))
            })
            .collect();
        let _ =
            writeln!(o, "<polyline points=\"{}\" fill=\"none\" stroke=\"#c22\" stroke-width=\"4\"/>", pts.join(" "));
        view.start_goal(&mut o, system);
        o.push_str("</svg>\n");
        o
    }

    /// `snapshots.svg`: the robot seen from above (top panel) and from the side (bottom panel,
    /// X-Z) at every step of the replayed path and at its end, with the obstacles; early
    /// snapshots light, late ones dark (the paper's Figs. 11-12).
    pub fn snapshots_svg(&self, system: &System) -> String {
        let view = View::new(system, 20.0);
        let side_h = 6.0 * view.s; // 6 u of height
        let gap = 30.0;
        let total_h = view.h + gap + side_h;
        let mut o = view.header(total_h);
        let _ = writeln!(o, "<text x=\"6\" y=\"16\" font-family=\"sans-serif\" font-size=\"14\">from above</text>");
        view.obstacles_top(&mut o, system);
        view.start_goal(&mut o, system);
        // Side view: X to the right, Z up, ground line at the bottom.
        let y0 = view.h + gap;
        let gz = |z: f64| y0 + side_h - z * view.s;
        let _ = writeln!(
            o,
            "<rect x=\"0\" y=\"{y0:.1}\" width=\"{:.1}\" height=\"{side_h:.1}\" fill=\"white\" stroke=\"black\"/>",
            view.w
        );
        let _ = writeln!(
            o,
            "<text x=\"6\" y=\"{:.1}\" font-family=\"sans-serif\" font-size=\"14\">from the side (X-Z)</text>",
            y0 + 16.0
        );
        for ob in &system.scenario.obstacles {
            let (x0, x1) = rotated_x_extent(ob);
            let (z0, z1) = (ob.center[2] - ob.size[2] / 2.0, ob.center[2] + ob.size[2] / 2.0);
            let (z0, z1) = (z0.max(0.0), z1.min(6.0));
            if z1 > z0 {
                let _ = writeln!(
                    o,
                    "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#bbb\"/>",
                    view.px(x0),
                    gz(z1),
                    (x1 - x0) * view.s,
                    (z1 - z0) * view.s
                );
            }
        }
        let frames: Vec<&mtran_sim::Frame> = {
            let mut f: Vec<_> = self.replay.steps.iter().filter_map(|r| r.frames.first()).collect();
            if let Some(last) = self.replay.steps.last().and_then(|r| r.frames.last()) {
                f.push(last);
            }
            f
        };
        let n = frames.len().max(2) as f64 - 1.0;
        for (k, frame) in frames.iter().enumerate() {
            let shade = 200.0 - 170.0 * (k as f64 / n);
            let colour = format!("rgb({:.0},{:.0},{:.0})", shade * 0.6, shade * 0.8, shade.min(255.0));
            for b in &frame.blocks {
                let corners = block_corners(b);
                let top: Vec<(f64, f64)> = corners.iter().map(|p| (view.px(p.x), view.py(p.y))).collect();
                let side: Vec<(f64, f64)> = corners.iter().map(|p| (view.px(p.x), gz(p.z))).collect();
                for hull in [convex_hull(top), convex_hull(side)] {
                    let pts: Vec<String> = hull.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
                    let _ = writeln!(
                        o,
                        "<polygon points=\"{}\" fill=\"{colour}\" fill-opacity=\"0.35\" stroke=\"{colour}\" stroke-width=\"0.6\"/>",
                        pts.join(" ")
                    );
                }
            }
        }
        let _ = writeln!(
            o,
            "<line x1=\"0\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"black\" stroke-width=\"1.5\"/>",
            gz(0.0),
            view.w,
            gz(0.0)
        );
        o.push_str("</svg>\n");
        o
    }

    /// Writes the five outputs into `dir` atomically: into a fresh sibling folder first, then
    /// swapped into place, so a failed run never leaves a half-written or missing result of an
    /// earlier one.
    pub fn write(&self, system: &System, dir: &Path) -> std::io::Result<()> {
        let plan = serde_json::to_string_pretty(&self.plan_json(system)).map_err(std::io::Error::other)?;
        write_atomically(
            dir,
            &[
                ("plan.json", plan),
                ("tree.json", self.tree_json().to_string()),
                ("trajectory.csv", self.trajectory_csv(system)),
                ("tree.svg", self.tree_svg(system)),
                ("snapshots.svg", self.snapshots_svg(system)),
            ],
        )
    }
}

/// A path step with the robot under an overhead obstacle: see
/// [`PlanRun::steps_under_overhead`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub struct UnderStep {
    /// Index of the step along the path (0 is the first input).
    pub step: usize,
    /// The step's input index.
    pub input: usize,
    /// Whether that input keeps the flat stance.
    pub flat: bool,
}

/// The scenario's bounds mapped to pixels, `s` pixels per u, Y up.
struct View {
    min: [f64; 2],
    max: [f64; 2],
    s: f64,
    w: f64,
    h: f64,
}

impl View {
    fn new(system: &System, s: f64) -> Self {
        let b = system.scenario.bounds;
        let (w, h) = ((b.max[0] - b.min[0]) * s, (b.max[1] - b.min[1]) * s);
        Self { min: b.min, max: b.max, s, w, h }
    }
    fn px(&self, x: f64) -> f64 {
        (x - self.min[0]) * self.s
    }
    fn py(&self, y: f64) -> f64 {
        (self.max[1] - y) * self.s
    }
    fn header(&self, total_h: f64) -> String {
        let w = self.w;
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{total_h:.0}\" viewBox=\"0 0 {w:.0} {total_h:.0}\">\n<rect width=\"{w:.0}\" height=\"{:.0}\" fill=\"white\" stroke=\"black\"/>\n",
            self.h
        )
    }
    fn obstacles_top(&self, o: &mut String, system: &System) {
        for ob in &system.scenario.obstacles {
            let _ = writeln!(
                o,
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"#bbb\" transform=\"rotate({:.1} {:.1} {:.1})\"/>",
                self.px(ob.center[0] - ob.size[0] / 2.0),
                self.py(ob.center[1] + ob.size[1] / 2.0),
                ob.size[0] * self.s,
                ob.size[1] * self.s,
                -ob.yaw_deg,
                self.px(ob.center[0]),
                self.py(ob.center[1])
            );
        }
    }
    fn start_goal(&self, o: &mut String, system: &System) {
        let (sx, sy, _) = system.scenario.start;
        let g = system.goal;
        let _ = writeln!(o, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"6\" fill=\"green\"/>", self.px(sx), self.py(sy));
        let _ = writeln!(
            o,
            "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"orange\" stroke-width=\"3\"/>",
            self.px(g.position[0]),
            self.py(g.position[1]),
            g.position_tolerance * self.s
        );
    }
}

/// The X extent (u) of an obstacle turned by its yaw.
fn rotated_x_extent(ob: &mtran_sim::Obstacle) -> (f64, f64) {
    let (c, s) = (ob.yaw_deg.to_radians().cos().abs(), ob.yaw_deg.to_radians().sin().abs());
    let half = (ob.size[0] * c + ob.size[1] * s) / 2.0;
    (ob.center[0] - half, ob.center[0] + half)
}

/// The eight corners (u) of a block's bounding cube from its frame entry.
fn block_corners(b: &[f64; 7]) -> Vec<Point3<f64>> {
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(b[6], b[3], b[4], b[5]));
    let c = Vector3::new(b[0], b[1], b[2]);
    let mut out = Vec::with_capacity(8);
    for x in [-0.5, 0.5] {
        for y in [-0.5, 0.5] {
            for z in [-0.5, 0.5] {
                out.push(Point3::from(c + q * Vector3::new(x, y, z)));
            }
        }
    }
    out
}

/// Andrew's monotone chain on a handful of points.
fn convex_hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    pts.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut hull: Vec<(f64, f64)> = Vec::with_capacity(pts.len() * 2);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &(f64, f64)>> =
            if pass == 0 { Box::new(pts.iter()) } else { Box::new(pts.iter().rev()) };
        for &p in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0 {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    hull
}

/// Writes files into a fresh sibling folder, then swaps it into place.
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

#[cfg(test)]
mod tests {
    use super::convex_hull;

    #[test]
    fn hull_of_a_square_with_an_inner_point() {
        let h = convex_hull(vec![(0.0, 0.0), (1.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
        let d = convex_hull(vec![(0.0, 0.0), (0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (1.0, 1.0)]);
        assert_eq!(d.len(), 3, "{d:?}");
    }
}
