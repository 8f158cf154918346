//! Draws every built-in robot as assembled, from above and from the side, one SVG each:
//! blocks coloured by module (as in `replay.glb`), each module's name on its link, the joint
//! axes as short dark strokes through the block centres.
//!
//! ```text
//! cargo run --release -p mtran --example robot_figures -- docs/robots
//! ```

use mtran::glb::module_srgb;
use mtran::mtran_core::robot::{Block, Robot};
use nalgebra::{Point3, Vector3};
use std::fmt::Write;

/// Pixels per unit length.
const SCALE: f64 = 28.0;

/// The convex hull of points in the plane (gift wrapping), counter-clockwise.
fn hull(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut pts = points.to_vec();
    pts.sort_by(|a, b| a.partial_cmp(b).expect("finite"));
    pts.dedup_by(|a, b| (a.0 - b.0).abs() < 1e-9 && (a.1 - b.1).abs() < 1e-9);
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0);
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 1e-12 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 1e-12 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// One view of the robot: `axes` picks the plane's two world coordinates (0 = x, 1 = y,
/// 2 = z), drawn right and up.
fn view(robot: &Robot, axes: (usize, usize), ox: f64, oy: f64, lo: (f64, f64), out: &mut String) {
    let corners: Vec<Point3<f64>> = (0..8)
        .map(|i| {
            let s = |bit: usize| if i & bit == 0 { -0.5 } else { 0.5 };
            Point3::new(s(1), s(2), s(4))
        })
        .collect();
    let px = |p: &Point3<f64>| (ox + (p[axes.0] - lo.0) * SCALE, oy - (p[axes.1] - lo.1) * SCALE);
    // Far blocks first: sort by the coordinate the view looks along.
    let depth = 3 - axes.0 - axes.1;
    let mut blocks: Vec<(usize, Block)> =
        (0..robot.module_count()).flat_map(|m| [(m, Block::A), (m, Block::B)]).collect();
    let sign = if depth == 2 { 1.0 } else { -1.0 };
    blocks.sort_by(|a, b| {
        let d = |(m, k): &(usize, Block)| sign * robot.block_pose(*m, *k).translation.vector[depth];
        d(a).partial_cmp(&d(b)).expect("finite")
    });
    for (m, b) in blocks {
        let pose = robot.block_pose(m, b);
        let poly = hull(&corners.iter().map(|c| px(&(pose * c))).collect::<Vec<_>>());
        let [r, g, bl] = module_srgb(m);
        let pts: Vec<String> = poly.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="rgb({r},{g},{bl})" fill-opacity="0.85" stroke="#222" stroke-width="1"/>"##,
            pts.join(" ")
        );
        let axis = pose * Vector3::y() * 0.35;
        let c = Point3::from(pose.translation.vector);
        let (a0, a1) = (px(&(c - axis)), px(&(c + axis)));
        let _ = writeln!(
            out,
            r##"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="#111" stroke-width="2.5"/>"##,
            a0.0, a0.1, a1.0, a1.1
        );
    }
    if axes == (0, 1) {
        for (m, md) in robot.description().modules.iter().enumerate() {
            let mid =
                robot.block_pose(m, Block::A).translation.vector + robot.block_pose(m, Block::B).translation.vector;
            let (x, y) = px(&Point3::from(mid / 2.0));
            let _ = writeln!(
                out,
                r##"<text x="{x:.1}" y="{:.1}" font-size="11" text-anchor="middle" font-family="sans-serif" fill="#000" stroke="#fff" stroke-width="2.5" paint-order="stroke">{}</text>"##,
                y + 4.0,
                md.name
            );
        }
    }
}

fn figure(robot: &Robot) -> String {
    let centres: Vec<Vector3<f64>> = (0..robot.module_count())
        .flat_map(|m| [Block::A, Block::B].map(|b| robot.block_pose(m, b).translation.vector))
        .collect();
    let lo = |k: usize| centres.iter().map(|c| c[k]).fold(f64::INFINITY, f64::min) - 1.0;
    let hi = |k: usize| centres.iter().map(|c| c[k]).fold(f64::NEG_INFINITY, f64::max) + 1.0;
    let (w, d, h) = (hi(0) - lo(0), hi(1) - lo(1), hi(2) - lo(2));
    let margin = 24.0;
    // Wide enough for the labels, however narrow the robot.
    let width = (w * SCALE + 2.0 * margin).max(420.0);
    let top_h = d * SCALE;
    let side_h = h * SCALE;
    let height = top_h + side_h + 3.0 * margin + 20.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0}" height="{height:.0}" viewBox="0 0 {width:.0} {height:.0}">"#
    );
    let _ = writeln!(out, r#"<rect width="100%" height="100%" fill="white"/>"#);
    let label = |out: &mut String, y: f64, text: &str| {
        let _ = writeln!(
            out,
            r##"<text x="{margin}" y="{y:.1}" font-size="12" font-family="sans-serif" fill="#444">{text}</text>"##
        );
    };
    label(&mut out, margin - 8.0, &format!("{}: from above (x right, y up), 1 u = {SCALE} px", robot.name()));
    view(robot, (0, 1), margin, margin + top_h, (lo(0), lo(1)), &mut out);
    let side_top = 2.0 * margin + top_h + 20.0;
    label(&mut out, side_top - 8.0, "from the side (x right, z up); dark strokes: joint axes");
    view(robot, (0, 2), margin, side_top + side_h, (lo(0), lo(2)), &mut out);
    out.push_str("</svg>\n");
    out
}

fn main() {
    let dir = std::env::args().nth(1).unwrap_or_else(|| "docs/robots".into());
    std::fs::create_dir_all(&dir).expect("the output folder can be made");
    for name in Robot::builtin_names() {
        let robot = Robot::builtin(name).expect("a built-in robot");
        let path = format!("{dir}/{name}.svg");
        std::fs::write(&path, figure(&robot)).expect("the figure can be written");
        println!("{path}");
    }
}
