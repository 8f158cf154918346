//! `snapshots.svg`: a handful of frames of the replayed motion, on the field from above and
//! each in two panels (from above and from the side), the blocks in their modules' colours.

use super::plot::{Plot, Swatch, badge, draw_legend, obstacle_from_above, scene_legend, svg_header};
use super::{BOTTOM, FONT, LEFT, LEGEND_W, OVERHEAD, PATH_RED, RIGHT, SCALE, TOP, WALL};
use crate::report::PlanRun;
use crate::system::System;
use mtran_sim::Frame;
use nalgebra::Vector3;
use std::fmt::Write as _;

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

impl PlanRun {
    /// `snapshots.svg`: up to [`MAX_SNAPSHOTS`] frames of the replayed path, spread over its
    /// time (one of them under an overhead obstacle if the path passes under one): on the
    /// field from above, lightly, each with its number; then per frame two panels labelled
    /// with its number and time, the robot from above and from the side (X-Z, looking along
    /// +Y) with the obstacles at true scale, so that its posture shows. Blocks are coloured
    /// by module, as in `replay.glb`.
    pub fn snapshots_svg(&self, system: &System) -> String {
        let frames = self.snapshot_frames(system);
        let path: Vec<(f64, f64)> = self.replay.steps.iter().flat_map(|r| r.poses.iter()).map(|p| (p.x, p.y)).collect();
        snapshots_page(system, &|o| self.title(o, system, "replay"), &path, &frames)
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

/// The page of `snapshots.svg`: `title`'s lines, the field from above with `path` (u) thin
/// and the `frames` on it lightly, each numbered; then per frame its two panels
/// ([`frame_panels`]). Blocks are coloured by their index in the frame (module `i / 2` of the
/// system's robot).
pub(crate) fn snapshots_page(
    system: &System,
    title: &dyn Fn(&mut String),
    path: &[(f64, f64)],
    frames: &[&Frame],
) -> String {
    let plot = Plot::new(system, LEFT, TOP, SCALE);
    let rows = frames.len().div_ceil(PANELS_PER_ROW).max(1);
    let (pw, ah, sh) = (PANEL_W * PANEL_SCALE, ABOVE_H * PANEL_SCALE, SIDE_H * PANEL_SCALE);
    let (gap_x, gap_y) = (14.0, 40.0);
    let panels_top = plot.y0 + plot.h + BOTTOM + 40.0;
    let width = (plot.x0 + plot.w + RIGHT + LEGEND_W).max(LEFT + PANELS_PER_ROW as f64 * (pw + gap_x));
    let height = panels_top + rows as f64 * (ah + sh + gap_y + 6.0) + 4.0;
    let mut o = svg_header(width, height);
    title(&mut o);
    plot.axes(&mut o);
    plot.obstacles(&mut o, &system.scenario.obstacles);
    plot.start_goal(&mut o, system);
    // The whole path, thin, under the frames.
    let pts: Vec<String> = path.iter().map(|p| format!("{:.1},{:.1}", plot.px(p.0), plot.py(p.1))).collect();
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
    panel_frames(o, frame, number, (x, y), ys, (cx, cy));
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

/// The labels over a frame's panels (its number and time, the robot's centre `(cx, cy)` in u)
/// and the two panels' backgrounds and clip paths: the panel from above with its top left at
/// `(x, y)`, the side panel under it with its top at `ys` (px).
fn panel_frames(o: &mut String, frame: &Frame, number: usize, (x, y): (f64, f64), ys: f64, (cx, cy): (f64, f64)) {
    let s = PANEL_SCALE;
    let (pw, ah, sh) = (PANEL_W * s, ABOVE_H * s, SIDE_H * s);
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
}

/// Legend of `snapshots.svg`: the path, the modules' colours, the scene.
fn snapshot_legend(system: &System) -> Vec<(Swatch, String)> {
    let desc = system.sim.robot().description();
    // The path is the reference module's (Module 1 of the nine-module robot).
    let mut out = vec![(Swatch::Line(PATH_RED, 1.2, false), format!("path of module {} (replay)", desc.reference))];
    let names: Vec<String> = desc.modules.iter().map(|m| m.name.clone()).collect();
    for (m, name) in names.iter().enumerate() {
        out.push((Swatch::Block(module_colour(m)), format!("module {name}")));
    }
    out.push((Swatch::Badge, "a frame, numbered as in the panels".to_string()));
    out.extend(scene_legend(system));
    out
}

fn polygon(o: &mut String, pts: &[(f64, f64)], fill: &str, opacity: f64) {
    let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
    let _ = writeln!(
        o,
        "<polygon points=\"{}\" fill=\"{fill}\" fill-opacity=\"{opacity}\" stroke=\"#222\" stroke-width=\"0.5\"/>",
        p.join(" ")
    );
}

/// A module's colour (sRGB hex): the palette of `replay.glb`.
pub(super) fn module_colour(m: usize) -> String {
    let [r, g, b] = crate::glb::module_srgb(m);
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// The points (u) of a block's shape ([`mtran_sim::block_shape`]) placed by its frame entry
/// (`block_a`: the end is at the block's `-x`).
fn block_outline(b: &[f64; 7], block_a: bool) -> Vec<Vector3<f64>> {
    let end = if block_a { -1.0 } else { 1.0 };
    mtran_sim::block_shape(end).into_iter().map(|p| mtran_sim::Frame::place(b, p)).collect()
}

/// Draws the blocks `order` of `frame` as the hulls of their outlines projected by
/// `project` (u to px), in their modules' colours; returns the topmost projected point.
pub(super) fn draw_blocks(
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
