//! `tree.svg` (the explored tree on the X-Y plane, the paper's Fig. 13) and `snapshots.svg`
//! (the robot from above and from the side along the path, Figs. 11-12).

use super::PlanRun;
use crate::system::System;
use nalgebra::{Point3, UnitQuaternion, Vector3};
use std::fmt::Write as _;

impl PlanRun {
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
            let (x0, x1) = ob.x_extent();
            let (z0, z1) = (ob.underside(), ob.top());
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
