//! `reconfiguration.svg`: a reconfiguration sequence, one panel per configuration (the start,
//! then the robot after each motion), each from above and from the side, the blocks in their
//! modules' colours, the bond each motion made marked.

use super::plot::{Swatch, draw_legend, svg_header, xml};
use super::snapshots::{draw_blocks, module_colour};
use super::{FONT, LEGEND_W, PATH_RED};
use mtran_core::robot::Bond;
use mtran_sim::Frame;
use nalgebra::Vector3;
use std::fmt::Write as _;

/// Pixels per u of the panels.
const S: f64 = 40.0;

/// One panel of the sequence: the robot in `frame`, captioned, with `made` (the bond the
/// motion that led here made, and the centre of its faces, u) marked.
pub struct SequencePanel {
    /// The caption: `start`, or the motion.
    pub caption: String,
    /// Where every block is.
    pub frame: Frame,
    /// The bond the motion made and the midpoint of its two faces (u), if any.
    pub made: Option<(Bond, [f64; 3])>,
}

/// The sequence as an SVG document: `title` over a row of panels, each from above (X-Y) and
/// from the side (X-Z, looking along +Y) on a 1 u grid, then a legend naming the modules.
pub fn sequence_svg(title: &str, panels: &[SequencePanel], modules: &[String]) -> String {
    // One window for every panel: the blocks' extent over the whole sequence, 1 u around.
    let all = panels.iter().flat_map(|p| p.frame.blocks.iter());
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for b in all {
        for k in 0..3 {
            lo[k] = lo[k].min(b[k] - 1.0);
            hi[k] = hi[k].max(b[k] + 1.0);
        }
    }
    lo[2] = 0.0;
    let (w, h, d) = ((hi[0] - lo[0]) * S, (hi[1] - lo[1]) * S, (hi[2] - lo[2]) * S);
    let (gap, top) = (24.0, 64.0);
    let width = panels.len() as f64 * (w + gap) + gap + LEGEND_W;
    let height = top + h + 18.0 + d + 40.0;
    let mut o = svg_header(width, height.max(top + modules.len() as f64 * 18.0 + 60.0));
    let _ =
        writeln!(o, "<text x=\"{gap}\" y=\"24\" {FONT} font-size=\"15\" font-weight=\"bold\">{}</text>", xml(title));
    let _ = writeln!(
        o,
        "<text x=\"{gap}\" y=\"42\" {FONT} font-size=\"11\" fill=\"#444\">each panel from above (top) and from the side, looking along +Y (bottom); 1 u grid</text>"
    );
    for (i, p) in panels.iter().enumerate() {
        let x0 = gap + i as f64 * (w + gap);
        let (ya, ys) = (top, top + h + 18.0);
        let above = |v: &Vector3<f64>| (x0 + (v.x - lo[0]) * S, ya + (hi[1] - v.y) * S);
        let side = |v: &Vector3<f64>| (x0 + (v.x - lo[0]) * S, ys + (hi[2] - v.z) * S);
        let _ = writeln!(
            o,
            "<text x=\"{x0:.1}\" y=\"{:.1}\" {FONT} font-size=\"11\" font-weight=\"bold\">{}</text>",
            ya - 6.0,
            xml(&p.caption)
        );
        for (y, hh) in [(ya, h), (ys, d)] {
            let _ = writeln!(
                o,
                "<rect x=\"{x0:.1}\" y=\"{y:.1}\" width=\"{w:.1}\" height=\"{hh:.1}\" fill=\"#fcfcfc\" stroke=\"#999\"/>"
            );
        }
        for k in (lo[0].ceil() as i64)..=(hi[0].floor() as i64) {
            let x = x0 + (k as f64 - lo[0]) * S;
            let _ = writeln!(
                o,
                "<line x1=\"{x:.1}\" y1=\"{ya:.1}\" x2=\"{x:.1}\" y2=\"{:.1}\" stroke=\"#ececec\"/>",
                ya + h
            );
        }
        for k in (lo[1].ceil() as i64)..=(hi[1].floor() as i64) {
            let y = ya + (hi[1] - k as f64) * S;
            let _ = writeln!(
                o,
                "<line x1=\"{x0:.1}\" y1=\"{y:.1}\" x2=\"{:.1}\" y2=\"{y:.1}\" stroke=\"#ececec\"/>",
                x0 + w
            );
        }
        let n = p.frame.blocks.len();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| p.frame.blocks[a][2].total_cmp(&p.frame.blocks[b][2]));
        draw_blocks(&mut o, &p.frame, &order, &above, 0.72);
        order.sort_by(|&a, &b| p.frame.blocks[b][1].total_cmp(&p.frame.blocks[a][1]));
        draw_blocks(&mut o, &p.frame, &order, &side, 0.85);
        let ground = ys + hi[2] * S;
        let _ = writeln!(
            o,
            "<line x1=\"{x0:.1}\" y1=\"{ground:.1}\" x2=\"{:.1}\" y2=\"{ground:.1}\" stroke=\"black\" stroke-width=\"1.5\"/>",
            x0 + w
        );
        if let Some((bond, c)) = &p.made {
            let v = Vector3::new(c[0], c[1], c[2]);
            for (px, py) in [above(&v), side(&v)] {
                let _ = writeln!(
                    o,
                    "<circle cx=\"{px:.1}\" cy=\"{py:.1}\" r=\"6\" fill=\"none\" stroke=\"{PATH_RED}\" stroke-width=\"2\" stroke-dasharray=\"3 2\"/>"
                );
            }
            let _ = writeln!(
                o,
                "<text x=\"{x0:.1}\" y=\"{:.1}\" {FONT} font-size=\"9.5\" fill=\"#444\">bonded {} to {}</text>",
                ys + d + 14.0,
                xml(&bond.0.to_string()),
                xml(&bond.1.to_string())
            );
        }
    }
    let mut items: Vec<(Swatch, String)> = modules
        .iter()
        .enumerate()
        .map(|(m, name)| (Swatch::Block(module_colour(m)), format!("module {name}")))
        .collect();
    items.push((Swatch::Ring(PATH_RED), "the bond the motion made".into()));
    draw_legend(&mut o, width - LEGEND_W, top, &items);
    o.push_str("</svg>\n");
    o
}
