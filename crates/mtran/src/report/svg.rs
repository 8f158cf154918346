//! `tree.svg` (what the planner explored on the X-Y plane, the paper's Fig. 13) and
//! `snapshots.svg` (a handful of frames of the replayed motion from above and from the side,
//! Figs. 11-12). Both carry a title line, axes in u with a light grid, and a legend.

use super::PlanRun;
use crate::model::WAYPOINT_TOLERANCE;
use crate::system::System;
use mtran_rrt::PlannerKind;
use mtran_sim::{Frame, Obstacle};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::collections::HashSet;
use std::fmt::Write as _;

/// Pixels per u of the views from above.
const SCALE: f64 = 20.0;
/// Margins around a plot: left (tick labels, axis title), top (title lines), right, bottom.
const LEFT: f64 = 58.0;
const TOP: f64 = 54.0;
const RIGHT: f64 = 16.0;
const BOTTOM: f64 = 44.0;
/// Width of the legend column.
const LEGEND_W: f64 = 300.0;

/// Segments per `<path>` of the model edges in `tree.svg`.
const EDGES_PER_PATH: usize = 2000;

/// Most frames `snapshots.svg` draws.
pub const MAX_SNAPSHOTS: usize = 8;
/// A frame's panels: width, height from above and from the side (u), pixels per u, and how
/// many frames per row.
const PANEL_W: f64 = 10.0;
const ABOVE_H: f64 = 8.0;
const SIDE_H: f64 = 4.0;
const PANEL_SCALE: f64 = 16.0;
const PANELS_PER_ROW: usize = 4;
/// The side view draws the obstacles whose footprint is this near the robot's centre, u.
const SIDE_NEAR: f64 = 2.5;

const FONT: &str = "font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\"";
const PATH_RED: &str = "#c0392b";
const TREE_BLUE: &str = "#4a90c8";
const EXPLORED: &str = "#b39ddb";
const EXPANDED: &str = "#5e35b1";
/// Colour of the waypoints in `tree.svg`.
const WAYPOINT: &str = "#00897b";
const WALL: &str = "#8c8c8c";
const OVERHEAD: &str = "#d5d5d5";
const START: &str = "#1e8c3a";
const GOAL: &str = "#e67e22";

impl PlanRun {
    /// `tree.svg`: what the planner explored on the X-Y plane with the path thick, the
    /// obstacles, start and goal with their headings, axes in u, a legend and a title line
    /// (the paper's Fig. 13). For the RRT the tree; for the model planner the lattice states
    /// its searches expanded, the model edges of its first search, the paths it planned on
    /// the model, and the path executed in physics.
    pub fn tree_svg(&self, system: &System) -> String {
        let plot = Plot::new(system, LEFT, TOP, SCALE);
        let width = plot.x0 + plot.w + RIGHT + LEGEND_W;
        let height = plot.y0 + plot.h + BOTTOM;
        let mut o = svg_header(width, height);
        self.title(&mut o, system, "explored");
        plot.axes(&mut o);
        plot.obstacles(&mut o, &system.scenario.obstacles);
        let mut legend = Vec::new();
        if self.settings.kind == PlannerKind::Model && !self.explored.is_empty() {
            self.model_explored(&mut o, &plot, &mut legend);
        } else {
            let mut d = String::new();
            for (p, c, _) in self.data.edges() {
                let (a, z) = (self.data.vertices[p].state.pose, self.data.vertices[c].state.pose);
                let _ = write!(d, "M{:.1} {:.1}L{:.1} {:.1}", plot.px(a.x), plot.py(a.y), plot.px(z.x), plot.py(z.y));
            }
            let _ =
                writeln!(o, "<path id=\"tree\" d=\"{d}\" fill=\"none\" stroke=\"{TREE_BLUE}\" stroke-width=\"0.8\"/>");
            legend.push((
                Swatch::Line(TREE_BLUE, 0.8, false),
                format!("tree edges ({} nodes)", self.data.vertices.len()),
            ));
        }
        let pts: Vec<String> = self
            .solution
            .path
            .iter()
            .map(|&v| {
                let p = self.data.vertices[v].state.pose;
                format!("{:.1},{:.1}", plot.px(p.x), plot.py(p.y))
            })
            .collect();
        let _ = writeln!(
            o,
            "<polyline id=\"path\" points=\"{}\" fill=\"none\" stroke=\"{PATH_RED}\" stroke-width=\"3.5\" stroke-linejoin=\"round\"/>",
            pts.join(" ")
        );
        let steps = self.path_inputs().len();
        let path_label = if self.settings.kind == PlannerKind::Model {
            format!("executed path ({steps} steps, physics)")
        } else {
            format!("path ({steps} steps)")
        };
        legend.push((Swatch::Line(PATH_RED, 3.5, false), path_label));
        plot.start_goal(&mut o, system);
        legend.extend(scene_legend(system));
        draw_legend(&mut o, plot.x0 + plot.w + RIGHT + 8.0, plot.y0, &legend);
        o.push_str("</svg>\n");
        o
    }

    /// The model planner's searches on `plot`.
    fn model_explored(&self, o: &mut String, plot: &Plot, legend: &mut Vec<(Swatch, String)>) {
        // Model edges of the first search (the plan from the start), merged when their ends
        // fall in the same 2 px cells.
        let first = &self.explored[0];
        let mut seen = HashSet::new();
        let mut segments = Vec::new();
        for (pose, parent) in &first.states {
            let Some(p) = parent else { continue };
            let a = first.states[*p].0;
            let q = |v: f64| (v / 2.0).round() as i32 * 2;
            let key = (q(plot.px(a[0])), q(plot.py(a[1])), q(plot.px(pose[0])), q(plot.py(pose[1])));
            if key.0 == key.2 && key.1 == key.3 || !seen.insert(key) {
                continue;
            }
            segments.push(key);
        }
        // In paths of at most EDGES_PER_PATH segments: renderers stroke one path of a few
        // hundred thousand segments very slowly (minutes), the same in pieces in seconds.
        let _ = writeln!(
            o,
            "<g id=\"model-edges\" fill=\"none\" stroke=\"{EXPLORED}\" stroke-width=\"0.5\" stroke-opacity=\"0.7\">"
        );
        for chunk in segments.chunks(EDGES_PER_PATH) {
            let mut d = String::new();
            for k in chunk {
                let _ = write!(d, "M{} {}l{} {}", k.0, k.1, k.2 - k.0, k.3 - k.1);
            }
            let _ = writeln!(o, "<path d=\"{d}\"/>");
        }
        o.push_str("</g>\n");
        legend.push((
            Swatch::Line(EXPLORED, 0.8, false),
            format!("model edges of search 1 ({} states)", first.states.len()),
        ));
        // States expanded by every search (those with children), one dot per 2 px cell.
        let mut dots = HashSet::new();
        let mut expanded = 0usize;
        for e in &self.explored {
            let mut has_child = vec![false; e.states.len()];
            for (_, p) in &e.states {
                if let Some(p) = p {
                    has_child[*p] = true;
                }
            }
            for (k, (pose, _)) in e.states.iter().enumerate() {
                if has_child[k] {
                    expanded += 1;
                    dots.insert(((plot.px(pose[0]) / 2.0) as i32 * 2, (plot.py(pose[1]) / 2.0) as i32 * 2));
                }
            }
        }
        let mut dots: Vec<_> = dots.into_iter().collect();
        dots.sort_unstable();
        let mut d = String::new();
        for (x, y) in dots {
            let _ = write!(d, "M{x} {y}h1.3v1.3h-1.3z");
        }
        let _ = writeln!(o, "<path id=\"expanded\" d=\"{d}\" fill=\"{EXPANDED}\" fill-opacity=\"0.45\"/>");
        legend.push((Swatch::Dot(EXPANDED), format!("states expanded ({expanded}, {} searches)", self.explored.len())));
        // The path each search chose on the model.
        for e in &self.explored {
            let pts: Vec<String> =
                e.path.iter().map(|p| format!("{:.1},{:.1}", plot.px(p[0]), plot.py(p[1]))).collect();
            let _ = writeln!(
                o,
                "<polyline class=\"planned\" points=\"{}\" fill=\"none\" stroke=\"#333\" stroke-width=\"1\" stroke-dasharray=\"4 3\"/>",
                pts.join(" ")
            );
        }
        legend.push((Swatch::Line("#333", 1.0, true), "paths planned on the model".into()));
        // The waypoints headed for where searches ran out short of the goal (each once: the
        // repairs on the way search for it again).
        let mut waypoints: Vec<[f64; 2]> =
            self.explored.iter().filter(|e| e.reached).filter_map(|e| e.waypoint).collect();
        waypoints.dedup();
        if !waypoints.is_empty() {
            let _ = writeln!(o, "<g id=\"waypoints\">");
            for w in &waypoints {
                let _ = writeln!(
                    o,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"{WAYPOINT}\" stroke-width=\"1.5\" stroke-dasharray=\"3 2\"/>",
                    plot.px(w[0]),
                    plot.py(w[1]),
                    WAYPOINT_TOLERANCE * plot.s
                );
            }
            o.push_str("</g>\n");
            legend.push((
                Swatch::Ring(WAYPOINT),
                format!("waypoints headed for ({}, within {WAYPOINT_TOLERANCE} u)", waypoints.len()),
            ));
        }
    }

    /// The two title lines: scenario, seed, status; planner, counts, time.
    fn title(&self, o: &mut String, system: &System, what: &str) {
        let status = if self.solved() {
            "solved".to_string()
        } else {
            match self.solution.status {
                mtran_rrt::PlannerStatus::Approximate { distance } => {
                    format!("not solved, {distance:.2} u from the goal")
                }
                s => format!("not solved ({})", s.name()),
            }
        };
        let planner = match self.settings.kind {
            PlannerKind::Model => "model planner",
            PlannerKind::Rrt => "RRT",
        };
        let steps = self.path_inputs().len();
        let line1 = format!("{} \u{00b7} seed {} \u{00b7} {status}", system.scenario.name, self.seed);
        let line2 = format!(
            "{planner}, {what}: {} nodes \u{00b7} {} rollouts \u{00b7} {} steps ({:.0} s of motion) \u{00b7} {:.1} s",
            self.data.vertices.len(),
            self.solution.rollouts,
            steps,
            steps as f64 * self.settings.dt,
            self.wall_seconds
        );
        let _ = writeln!(
            o,
            "<text id=\"title\" x=\"{LEFT}\" y=\"20\" {FONT} font-size=\"15\" font-weight=\"bold\">{}</text>",
            xml(&line1)
        );
        let _ = writeln!(o, "<text x=\"{LEFT}\" y=\"38\" {FONT} font-size=\"12\" fill=\"#444\">{}</text>", xml(&line2));
    }

    /// `snapshots.svg`: up to [`MAX_SNAPSHOTS`] frames of the replayed path, spread over its
    /// time (one of them under an overhead obstacle if the path passes under one): on the
    /// field from above, lightly, each with its number; then per frame two panels labelled
    /// with its number and time, the robot from above and from the side (X-Z, looking along
    /// +Y) with the obstacles at true scale, so that its posture shows. Blocks are coloured
    /// by module, as in `replay.glb`.
    pub fn snapshots_svg(&self, system: &System) -> String {
        let plot = Plot::new(system, LEFT, TOP, SCALE);
        let frames = self.snapshot_frames(system);
        let rows = frames.len().div_ceil(PANELS_PER_ROW).max(1);
        let (pw, ah, sh) = (PANEL_W * PANEL_SCALE, ABOVE_H * PANEL_SCALE, SIDE_H * PANEL_SCALE);
        let (gap_x, gap_y) = (14.0, 40.0);
        let panels_top = plot.y0 + plot.h + BOTTOM + 40.0;
        let width = (plot.x0 + plot.w + RIGHT + LEGEND_W).max(LEFT + PANELS_PER_ROW as f64 * (pw + gap_x));
        let height = panels_top + rows as f64 * (ah + sh + gap_y + 6.0) + 4.0;
        let mut o = svg_header(width, height);
        self.title(&mut o, system, "replay");
        plot.axes(&mut o);
        plot.obstacles(&mut o, &system.scenario.obstacles);
        plot.start_goal(&mut o, system);
        // The whole path, thin, under the frames.
        let pts: Vec<String> = self
            .replay
            .steps
            .iter()
            .flat_map(|r| r.poses.iter())
            .map(|p| format!("{:.1},{:.1}", plot.px(p.x), plot.py(p.y)))
            .collect();
        let _ = writeln!(
            o,
            "<polyline id=\"path\" points=\"{}\" fill=\"none\" stroke=\"{PATH_RED}\" stroke-width=\"1.2\" stroke-opacity=\"0.7\"/>",
            pts.join(" ")
        );
        for (n, f) in frames.iter().enumerate() {
            let _ = writeln!(o, "<g class=\"overview\" id=\"overview-{}\">", n + 1);
            let all: Vec<usize> = (0..f.blocks.len()).collect();
            let top = draw_blocks(&mut o, f, &all, &|p| (plot.px(p.x), plot.py(p.y)), 0.3);
            badge(&mut o, top.0, top.1 - 9.0, n + 1);
            o.push_str("</g>\n");
        }
        draw_legend(&mut o, plot.x0 + plot.w + RIGHT + 8.0, plot.y0, &snapshot_legend(system));
        let _ = writeln!(
            o,
            "<text x=\"{LEFT}\" y=\"{:.1}\" {FONT} font-size=\"13\" font-weight=\"bold\">{} frames of the replay, each from above ({PANEL_W} u x {ABOVE_H} u around the robot) and from the side (X-Z, looking along +Y)</text>",
            panels_top - 26.0,
            frames.len()
        );
        for (n, f) in frames.iter().enumerate() {
            let (row, col) = (n / PANELS_PER_ROW, n % PANELS_PER_ROW);
            let x = LEFT + col as f64 * (pw + gap_x);
            let y = panels_top + row as f64 * (ah + sh + gap_y + 6.0);
            frame_panels(&mut o, system, f, n + 1, x, y);
        }
        o.push_str("</svg>\n");
        o
    }

    /// The frames drawn by `snapshots.svg`: up to [`MAX_SNAPSHOTS`] spread evenly over the
    /// replayed motion's time, with the one nearest the middle of the steps under an
    /// overhead obstacle (if any) in place of the nearest evenly spread one.
    pub fn snapshot_frames(&self, system: &System) -> Vec<&Frame> {
        let all: Vec<&Frame> =
            self.replay.steps.iter().enumerate().flat_map(|(k, r)| r.frames.iter().skip(usize::from(k > 0))).collect();
        if all.is_empty() {
            return Vec::new();
        }
        let steps = self.replay.steps.len();
        let n = (steps + 1).clamp(1, MAX_SNAPSHOTS).min(all.len());
        let (t0, t1) = (all[0].time, all[all.len() - 1].time);
        let nearest = |t: f64| {
            (0..all.len()).min_by(|&a, &b| (all[a].time - t).abs().total_cmp(&(all[b].time - t).abs())).unwrap_or(0)
        };
        let mut picked: Vec<usize> = (0..n)
            .map(|j| if n == 1 { all.len() - 1 } else { nearest(t0 + (t1 - t0) * j as f64 / (n - 1) as f64) })
            .collect();
        let under = self.steps_under_overhead(system);
        if !under.is_empty() && n >= 3 {
            let mid = &under[under.len() / 2];
            let r = &self.replay.steps[mid.step];
            let t = (r.times[0] + r.times[r.times.len() - 1]) / 2.0;
            let want = nearest(t);
            if !picked.contains(&want) {
                // Replace the nearest inner pick (keep the first and last frames).
                let j = (1..n - 1)
                    .min_by(|&a, &b| (all[picked[a]].time - t).abs().total_cmp(&(all[picked[b]].time - t).abs()))
                    .unwrap_or(1);
                picked[j] = want;
            }
        }
        picked.sort_unstable();
        picked.dedup();
        picked.into_iter().map(|i| all[i]).collect()
    }
}

/// A frame's two panels at `(x, y)`: from above in a window of [`PANEL_W`] x [`ABOVE_H`] u
/// centred on the robot (obstacles at true scale, 1 u grid), and under it from the side (X-Z,
/// looking along +Y) in a window of [`PANEL_W`] x [`SIDE_H`] u with the ground, the
/// obstacles near the robot and height ticks.
fn frame_panels(o: &mut String, system: &System, frame: &Frame, number: usize, x: f64, y: f64) {
    let s = PANEL_SCALE;
    let (pw, ah, sh) = (PANEL_W * s, ABOVE_H * s, SIDE_H * s);
    let n = frame.blocks.len().max(1) as f64;
    let cx = frame.blocks.iter().map(|b| b[0]).sum::<f64>() / n;
    let cy = frame.blocks.iter().map(|b| b[1]).sum::<f64>() / n;
    let (x_min, y_max) = (cx - PANEL_W / 2.0, cy + ABOVE_H / 2.0);
    let gx = |u: f64| x + (u - x_min) * s;
    let gy = |v: f64| y + (y_max - v) * s;
    let ys = y + ah + 6.0;
    let gz = |z: f64| ys + sh - 0.4 * s - z * s; // ground 0.4 u above the side panel's bottom
    let _ = writeln!(o, "<g class=\"frame\" id=\"frame-{number}\">");
    badge(o, x + 9.0, y - 12.0, number);
    let _ = writeln!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" {FONT} font-size=\"12\" font-weight=\"bold\">t = {:.1} s</text>",
        x + 22.0,
        y - 8.0,
        frame.time
    );
    let _ = writeln!(
        o,
        "<text x=\"{:.1}\" y=\"{:.1}\" {FONT} font-size=\"8.5\" text-anchor=\"end\" fill=\"#555\">({cx:.1}, {cy:.1}) u</text>",
        x + pw,
        y - 8.0
    );
    for (id, top, h) in [("above", y, ah), ("side", ys, sh)] {
        let _ = writeln!(
            o,
            "<clipPath id=\"clip-{id}-{number}\"><rect x=\"{x:.1}\" y=\"{top:.1}\" width=\"{pw:.1}\" height=\"{h:.1}\"/></clipPath>"
        );
        let _ = writeln!(
            o,
            "<rect x=\"{x:.1}\" y=\"{top:.1}\" width=\"{pw:.1}\" height=\"{h:.1}\" fill=\"#fcfcfc\" stroke=\"#999\"/>"
        );
    }
    // From above: 1 u grid, obstacles, the path nearby, the blocks (lowest first).
    let _ = writeln!(o, "<g clip-path=\"url(#clip-above-{number})\">");
    for k in (x_min.floor() as i64)..=((x_min + PANEL_W).ceil() as i64) {
        let _ = writeln!(
            o,
            "<line x1=\"{0:.1}\" y1=\"{y:.1}\" x2=\"{0:.1}\" y2=\"{1:.1}\" stroke=\"#ececec\"/>",
            gx(k as f64),
            y + ah
        );
    }
    for k in ((y_max - ABOVE_H).floor() as i64)..=(y_max.ceil() as i64) {
        let _ = writeln!(
            o,
            "<line x1=\"{x:.1}\" y1=\"{0:.1}\" x2=\"{1:.1}\" y2=\"{0:.1}\" stroke=\"#ececec\"/>",
            gy(k as f64),
            x + pw
        );
    }
    for ob in &system.scenario.obstacles {
        obstacle_from_above(o, ob, &|u, v| (gx(u), gy(v)), s);
    }
    let mut order: Vec<usize> = (0..frame.blocks.len()).collect();
    order.sort_by(|&a, &b| frame.blocks[a][2].total_cmp(&frame.blocks[b][2]));
    draw_blocks(o, frame, &order, &|p| (gx(p.x), gy(p.y)), 0.9);
    o.push_str("</g>\n");
    // From the side: 1 u height grid, the obstacles near the robot, the blocks (far first).
    let _ = writeln!(o, "<g clip-path=\"url(#clip-side-{number})\">");
    for k in 1..=SIDE_H as i32 {
        let z = gz(k as f64);
        let _ =
            writeln!(o, "<line x1=\"{x:.1}\" y1=\"{z:.1}\" x2=\"{:.1}\" y2=\"{z:.1}\" stroke=\"#e4e4e4\"/>", x + pw);
    }
    for ob in &system.scenario.obstacles {
        if ob.footprint_distance(cx, cy) > SIDE_NEAR {
            continue;
        }
        let (x0, x1) = ob.x_extent();
        let (z0, z1) = (ob.underside().max(0.0), ob.top());
        let fill = if ob.is_overhead() { OVERHEAD } else { WALL };
        let _ = writeln!(
            o,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{fill}\" stroke=\"#666\" stroke-width=\"0.8\"/>",
            gx(x0),
            gz(z1),
            (x1 - x0) * s,
            (z1 - z0) * s
        );
    }
    order.sort_by(|&a, &b| frame.blocks[b][1].total_cmp(&frame.blocks[a][1]));
    draw_blocks(o, frame, &order, &|p| (gx(p.x), gz(p.z)), 0.9);
    let _ = writeln!(
        o,
        "<line x1=\"{x:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"black\" stroke-width=\"1.5\"/>",
        gz(0.0),
        x + pw,
        gz(0.0)
    );
    o.push_str("</g>\n");
    for k in 0..=SIDE_H as i32 - 1 {
        let z = gz(k as f64);
        let _ = writeln!(
            o,
            "<text x=\"{:.1}\" y=\"{:.1}\" {FONT} font-size=\"9\" text-anchor=\"end\" fill=\"#555\">{k}</text>",
            x - 3.0,
            z + 3.0
        );
    }
    o.push_str("</g>\n");
}

/// A numbered white disc (frame labels).
fn badge(o: &mut String, x: f64, y: f64, number: usize) {
    let _ = writeln!(
        o,
        "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"8\" fill=\"white\" stroke=\"#222\" stroke-width=\"1.2\"/><text x=\"{x:.1}\" y=\"{:.1}\" {FONT} font-size=\"10\" font-weight=\"bold\" text-anchor=\"middle\">{number}</text>",
        y + 3.5
    );
}

/// The scenario's bounds mapped to pixels: plot origin `(x0, y0)`, `s` pixels per u, Y up.
struct Plot {
    min: [f64; 2],
    max: [f64; 2],
    s: f64,
    x0: f64,
    y0: f64,
    w: f64,
    h: f64,
}

impl Plot {
    fn new(system: &System, x0: f64, y0: f64, s: f64) -> Self {
        let b = system.scenario.bounds;
        let (w, h) = ((b.max[0] - b.min[0]) * s, (b.max[1] - b.min[1]) * s);
        Self { min: b.min, max: b.max, s, x0, y0, w, h }
    }
    fn px(&self, x: f64) -> f64 {
        self.x0 + (x - self.min[0]) * self.s
    }
    fn py(&self, y: f64) -> f64 {
        self.y0 + (self.max[1] - y) * self.s
    }

    /// The bounds as a frame, a light grid and ticks every 2 or 5 u, and the axis titles.
    fn axes(&self, o: &mut String) {
        let span = (self.max[0] - self.min[0]).max(self.max[1] - self.min[1]);
        let step = if span <= 16.0 {
            1.0
        } else if span <= 40.0 {
            2.0
        } else if span <= 100.0 {
            5.0
        } else {
            (span / 20.0).ceil()
        };
        let _ = writeln!(o, "<g id=\"axes\">");
        let _ = writeln!(
            o,
            "<rect id=\"bounds\" x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"white\"/>",
            self.x0, self.y0, self.w, self.h
        );
        let ticks = |lo: f64, hi: f64| {
            let mut v = (lo / step).ceil() * step;
            let mut out = Vec::new();
            while v <= hi + 1e-9 {
                out.push(v);
                v += step;
            }
            out
        };
        for x in ticks(self.min[0], self.max[0]) {
            let px = self.px(x);
            let colour = if x == 0.0 { "#c8c8c8" } else { "#ececec" };
            let _ = writeln!(
                o,
                "<line x1=\"{px:.1}\" y1=\"{:.1}\" x2=\"{px:.1}\" y2=\"{:.1}\" stroke=\"{colour}\"/>",
                self.y0,
                self.y0 + self.h
            );
            let _ = writeln!(
                o,
                "<line x1=\"{px:.1}\" y1=\"{:.1}\" x2=\"{px:.1}\" y2=\"{:.1}\" stroke=\"black\"/>",
                self.y0 + self.h,
                self.y0 + self.h + 4.0
            );
            let _ = writeln!(
                o,
                "<text x=\"{px:.1}\" y=\"{:.1}\" {FONT} font-size=\"10\" text-anchor=\"middle\">{x}</text>",
                self.y0 + self.h + 15.0
            );
        }
        for y in ticks(self.min[1], self.max[1]) {
            let py = self.py(y);
            let colour = if y == 0.0 { "#c8c8c8" } else { "#ececec" };
            let _ = writeln!(
                o,
                "<line x1=\"{:.1}\" y1=\"{py:.1}\" x2=\"{:.1}\" y2=\"{py:.1}\" stroke=\"{colour}\"/>",
                self.x0,
                self.x0 + self.w
            );
            let _ = writeln!(
                o,
                "<line x1=\"{:.1}\" y1=\"{py:.1}\" x2=\"{:.1}\" y2=\"{py:.1}\" stroke=\"black\"/>",
                self.x0 - 4.0,
                self.x0
            );
            let _ = writeln!(
                o,
                "<text x=\"{:.1}\" y=\"{:.1}\" {FONT} font-size=\"10\" text-anchor=\"end\">{y}</text>",
                self.x0 - 7.0,
                py + 3.5
            );
        }
        let _ = writeln!(
            o,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"black\"/>",
            self.x0, self.y0, self.w, self.h
        );
        let _ = writeln!(
            o,
            "<text x=\"{:.1}\" y=\"{:.1}\" {FONT} font-size=\"12\" text-anchor=\"middle\">X (u; 1 u = 60 mm, the module's block)</text>",
            self.x0 + self.w / 2.0,
            self.y0 + self.h + 32.0
        );
        let (ax, ay) = (self.x0 - 40.0, self.y0 + self.h / 2.0);
        let _ = writeln!(
            o,
            "<text x=\"{ax:.1}\" y=\"{ay:.1}\" {FONT} font-size=\"12\" text-anchor=\"middle\" transform=\"rotate(-90 {ax:.1} {ay:.1})\">Y (u)</text>"
        );
        o.push_str("</g>\n");
    }

    /// The obstacles from above: walls dark, overhead obstacles light with their underside.
    fn obstacles(&self, o: &mut String, obstacles: &[Obstacle]) {
        for ob in obstacles {
            obstacle_from_above(o, ob, &|u, v| (self.px(u), self.py(v)), self.s);
            if ob.is_overhead() {
                let (x, y) = (self.px(ob.center[0]), self.py(ob.center[1]));
                let _ = writeln!(
                    o,
                    "<text x=\"{x:.1}\" y=\"{y:.1}\" {FONT} font-size=\"10\" text-anchor=\"middle\" fill=\"#333\" transform=\"rotate(-90 {x:.1} {y:.1})\">overhead, underside {:.2} u</text>",
                    ob.underside()
                );
            }
        }
    }

    /// Start (disc and heading arrow) and goal (tolerance circle and heading arrow).
    fn start_goal(&self, o: &mut String, system: &System) {
        let (sx, sy, sh) = system.scenario.start;
        let g = system.goal;
        let _ = writeln!(o, "<g id=\"start\">");
        arrow(o, self.px(sx), self.py(sy), sh, 1.6 * self.s, START);
        let _ =
            writeln!(o, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"5\" fill=\"{START}\"/>\n</g>", self.px(sx), self.py(sy));
        let (gx, gy) = (self.px(g.position[0]), self.py(g.position[1]));
        let _ = writeln!(o, "<g id=\"goal\">");
        let _ = writeln!(
            o,
            "<circle cx=\"{gx:.1}\" cy=\"{gy:.1}\" r=\"{:.1}\" fill=\"{GOAL}\" fill-opacity=\"0.12\" stroke=\"{GOAL}\" stroke-width=\"2.5\"/>",
            g.position_tolerance * self.s
        );
        if g.heading_tolerance_deg < 180.0 {
            arrow(o, gx, gy, g.heading_deg, (g.position_tolerance * self.s).max(1.6 * self.s), GOAL);
        }
        let _ = writeln!(o, "<circle cx=\"{gx:.1}\" cy=\"{gy:.1}\" r=\"3\" fill=\"{GOAL}\"/>\n</g>");
    }
}

/// An arrow from `(x, y)` (px) along heading `deg` (counter-clockwise from +X), `len` px.
fn arrow(o: &mut String, x: f64, y: f64, deg: f64, len: f64, colour: &str) {
    let (s, c) = deg.to_radians().sin_cos();
    let (ex, ey) = (x + c * len, y - s * len);
    let head = 7.0;
    let (l, r) = ((deg + 150.0).to_radians(), (deg - 150.0).to_radians());
    let _ = writeln!(
        o,
        "<line x1=\"{x:.1}\" y1=\"{y:.1}\" x2=\"{ex:.1}\" y2=\"{ey:.1}\" stroke=\"{colour}\" stroke-width=\"2.2\"/><polygon points=\"{ex:.1},{ey:.1} {:.1},{:.1} {:.1},{:.1}\" fill=\"{colour}\"/>",
        ex + head * l.cos(),
        ey - head * l.sin(),
        ex + head * r.cos(),
        ey - head * r.sin()
    );
}

/// A legend entry's sample.
enum Swatch {
    /// A line: colour, width, dashed.
    Line(&'static str, f64, bool),
    /// A small square dot.
    Dot(&'static str),
    /// A filled rectangle: fill, dashed outline.
    Area(&'static str, bool),
    /// A heading arrow with a disc (start) or a ring (goal).
    Marker(&'static str, bool),
    /// A block in a module's colour.
    Block(String),
    /// A frame's numbered disc.
    Badge,
    /// A dashed ring.
    Ring(&'static str),
}

/// Legend entries for what every view shows: obstacles, start, goal.
fn scene_legend(system: &System) -> Vec<(Swatch, String)> {
    let mut out = Vec::new();
    let obs = &system.scenario.obstacles;
    if obs.iter().any(|o| !o.is_overhead()) {
        out.push((Swatch::Area(WALL, false), "wall (on the ground)".to_string()));
    }
    if obs.iter().any(|o| o.is_overhead()) {
        out.push((Swatch::Area(OVERHEAD, true), "overhead obstacle (pass under)".to_string()));
    }
    out.push((Swatch::Marker(START, false), "start and its heading".to_string()));
    let g = system.goal;
    let heading = if g.heading_tolerance_deg < 180.0 {
        format!(", heading {:.0}\u{00b1}{:.0}\u{00b0}", g.heading_deg, g.heading_tolerance_deg)
    } else {
        " (any heading)".to_string()
    };
    out.push((Swatch::Marker(GOAL, true), format!("goal: within {:.1} u{heading}", g.position_tolerance)));
    out
}

/// Legend of `snapshots.svg`: the path, the modules' colours, the scene.
fn snapshot_legend(system: &System) -> Vec<(Swatch, String)> {
    let mut out = vec![(Swatch::Line(PATH_RED, 1.2, false), "path of Module 1 (replay)".to_string())];
    let names: Vec<String> = system.sim.robot().description().modules.iter().map(|m| m.name.clone()).collect();
    for (m, name) in names.iter().enumerate() {
        out.push((Swatch::Block(module_colour(m)), format!("module {name}")));
    }
    out.push((Swatch::Badge, "a frame, numbered as in the panels".to_string()));
    out.extend(scene_legend(system));
    out
}

/// Draws `items` from `(x, y)` down, one per 18 px.
fn draw_legend(o: &mut String, x: f64, y: f64, items: &[(Swatch, String)]) {
    let h = items.len() as f64 * 18.0 + 10.0;
    let _ = writeln!(o, "<g id=\"legend\">");
    let _ = writeln!(
        o,
        "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{h:.1}\" fill=\"white\" stroke=\"#bbb\"/>",
        LEGEND_W - 12.0
    );
    for (k, (swatch, label)) in items.iter().enumerate() {
        let (sx, sy) = (x + 8.0, y + 14.0 + k as f64 * 18.0);
        match swatch {
            Swatch::Line(c, w, dash) => {
                if *w > 0.0 {
                    let d = if *dash { " stroke-dasharray=\"4 3\"" } else { "" };
                    let _ = writeln!(
                        o,
                        "<line x1=\"{sx:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{c}\" stroke-width=\"{w}\"{d}/>",
                        sy - 4.0,
                        sx + 22.0,
                        sy - 4.0
                    );
                }
            }
            Swatch::Dot(c) => {
                let _ = writeln!(
                    o,
                    "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"3\" height=\"3\" fill=\"{c}\"/>",
                    sx + 9.0,
                    sy - 6.0
                );
            }
            Swatch::Area(c, dash) => {
                let d = if *dash { " stroke-dasharray=\"3 2\"" } else { "" };
                let _ = writeln!(
                    o,
                    "<rect x=\"{sx:.1}\" y=\"{:.1}\" width=\"22\" height=\"10\" fill=\"{c}\" stroke=\"#555\"{d}/>",
                    sy - 9.0
                );
            }
            Swatch::Marker(c, ring) => {
                if *ring {
                    let _ = writeln!(
                        o,
                        "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"5\" fill=\"none\" stroke=\"{c}\" stroke-width=\"2\"/>",
                        sx + 5.0,
                        sy - 4.0
                    );
                } else {
                    let _ = writeln!(o, "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"4\" fill=\"{c}\"/>", sx + 5.0, sy - 4.0);
                }
                arrow(o, sx + 5.0, sy - 4.0, 0.0, 16.0, c);
            }
            Swatch::Badge => badge(o, sx + 11.0, sy - 4.0, 1),
            Swatch::Ring(c) => {
                let _ = writeln!(
                    o,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"6\" fill=\"none\" stroke=\"{c}\" stroke-width=\"1.5\" stroke-dasharray=\"3 2\"/>",
                    sx + 11.0,
                    sy - 4.0
                );
            }
            Swatch::Block(c) => {
                let _ = writeln!(
                    o,
                    "<rect x=\"{sx:.1}\" y=\"{:.1}\" width=\"22\" height=\"10\" rx=\"4\" fill=\"{c}\" stroke=\"#333\" stroke-width=\"0.6\"/>",
                    sy - 9.0
                );
            }
        }
        let _ = writeln!(o, "<text x=\"{:.1}\" y=\"{sy:.1}\" {FONT} font-size=\"11\">{}</text>", sx + 30.0, xml(label));
    }
    o.push_str("</g>\n");
}

fn svg_header(w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    )
}

fn polygon(o: &mut String, pts: &[(f64, f64)], fill: &str, opacity: f64) {
    let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let _ = writeln!(
        o,
        "<polygon points=\"{}\" fill=\"{fill}\" fill-opacity=\"{opacity}\" stroke=\"#222\" stroke-width=\"0.5\"/>",
        p.join(" ")
    );
}

/// Escapes text for XML.
fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// A module's colour (sRGB hex): the palette of `replay.glb`.
fn module_colour(m: usize) -> String {
    let [r, g, b] = crate::glb::module_srgb(m);
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The points (u) of a block's shape ([`mtran_sim::block_shape`]) placed by its frame entry
/// (`block_a`: the end is at the block's `-x`).
fn block_outline(b: &[f64; 7], block_a: bool) -> Vec<Vector3<f64>> {
    let q = UnitQuaternion::from_quaternion(Quaternion::new(b[6], b[3], b[4], b[5]));
    let c = Vector3::new(b[0], b[1], b[2]);
    let end = if block_a { -1.0 } else { 1.0 };
    mtran_sim::block_shape(end).iter().map(|p| c + q * Vector3::new(p[0], p[1], p[2])).collect()
}

/// Draws the blocks `order` of `frame` as the hulls of their outlines projected by
/// `project` (u to px), in their modules' colours; returns the topmost projected point.
fn draw_blocks(
    o: &mut String,
    frame: &Frame,
    order: &[usize],
    project: &dyn Fn(&Vector3<f64>) -> (f64, f64),
    opacity: f64,
) -> (f64, f64) {
    let mut top = (0.0, f64::INFINITY);
    for &i in order {
        let pts: Vec<(f64, f64)> = block_outline(&frame.blocks[i], i % 2 == 0).iter().map(project).collect();
        for p in &pts {
            if p.1 < top.1 {
                top = *p;
            }
        }
        polygon(o, &convex_hull(pts), &module_colour(i / 2), opacity);
    }
    top
}

/// An obstacle seen from above, its corner and centre mapped by `map` (u to px) at `s` px
/// per u: walls dark, overhead obstacles light and dashed.
fn obstacle_from_above(o: &mut String, ob: &Obstacle, map: &dyn Fn(f64, f64) -> (f64, f64), s: f64) {
    let (fill, dash) = if ob.is_overhead() { (OVERHEAD, " stroke-dasharray=\"5 3\"") } else { (WALL, "") };
    let (x, y) = map(ob.center[0] - ob.size[0] / 2.0, ob.center[1] + ob.size[1] / 2.0);
    let (cx, cy) = map(ob.center[0], ob.center[1]);
    let _ = writeln!(
        o,
        "<rect class=\"obstacle\" x=\"{x:.1}\" y=\"{y:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{fill}\" fill-opacity=\"0.85\" stroke=\"#555\"{dash} transform=\"rotate({:.1} {cx:.1} {cy:.1})\"/>",
        ob.size[0] * s,
        ob.size[1] * s,
        -ob.yaw_deg
    );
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

#[cfg(test)]
mod tests {
    use super::{block_outline, convex_hull};

    #[test]
    fn hull_of_a_square_with_an_inner_point() {
        let h = convex_hull(vec![(0.0, 0.0), (1.0, 0.0), (0.5, 0.5), (1.0, 1.0), (0.0, 1.0)]);
        assert_eq!(h.len(), 4);
        assert!(!h.contains(&(0.5, 0.5)));
        let d = convex_hull(vec![(0.0, 0.0), (0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (1.0, 1.0)]);
        assert_eq!(d.len(), 3, "{d:?}");
    }

    #[test]
    fn a_block_outline_spans_one_unit_with_its_end_on_its_side() {
        let b = [2.0, 3.0, 0.5, 0.0, 0.0, 0.0, 1.0];
        for block_a in [true, false] {
            let pts = block_outline(&b, block_a);
            let (lo, hi) = pts.iter().fold((f64::MAX, f64::MIN), |(l, h), p| (l.min(p.x), h.max(p.x)));
            assert!((lo - 1.5).abs() < 1e-9 && (hi - 2.5).abs() < 1e-9);
            // The flat end: four corners at the end's x.
            let end = if block_a { lo } else { hi };
            assert_eq!(pts.iter().filter(|p| (p.x - end).abs() < 1e-9).count(), 4);
        }
    }
}
