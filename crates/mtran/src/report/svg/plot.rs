//! The pieces both figures are drawn with: the field mapped to pixels with its axes, the
//! obstacles, start and goal; the legend and its swatches; a few SVG helpers.

use super::{FONT, GOAL, LEGEND_W, OVERHEAD, START, WALL};
use crate::system::System;
use mtran_sim::Obstacle;
use std::fmt::Write as _;

/// A numbered white disc (frame labels).
pub(super) fn badge(o: &mut String, x: f64, y: f64, number: usize) {
    let _ = writeln!(
        o,
        "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"8\" fill=\"white\" stroke=\"#222\" stroke-width=\"1.2\"/><text x=\"{x:.1}\" y=\"{:.1}\" {FONT} font-size=\"10\" font-weight=\"bold\" text-anchor=\"middle\">{number}</text>",
        y + 3.5
    );
}

/// The scenario's bounds mapped to pixels: plot origin `(x0, y0)`, `s` pixels per u, Y up.
pub(super) struct Plot {
    min: [f64; 2],
    max: [f64; 2],
    pub(super) s: f64,
    pub(super) x0: f64,
    pub(super) y0: f64,
    pub(super) w: f64,
    pub(super) h: f64,
}

impl Plot {
    pub(super) fn new(system: &System, x0: f64, y0: f64, s: f64) -> Self {
        let b = system.scenario.bounds;
        let (w, h) = ((b.max[0] - b.min[0]) * s, (b.max[1] - b.min[1]) * s);
        Self { min: b.min, max: b.max, s, x0, y0, w, h }
    }
    pub(super) fn px(&self, x: f64) -> f64 {
        self.x0 + (x - self.min[0]) * self.s
    }
    pub(super) fn py(&self, y: f64) -> f64 {
        self.y0 + (self.max[1] - y) * self.s
    }

    /// The bounds as a frame, a light grid and ticks every 2 or 5 u, and the axis titles.
    pub(super) fn axes(&self, o: &mut String) {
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
    pub(super) fn obstacles(&self, o: &mut String, obstacles: &[Obstacle]) {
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
    pub(super) fn start_goal(&self, o: &mut String, system: &System) {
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
pub(super) enum Swatch {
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
pub(super) fn scene_legend(system: &System) -> Vec<(Swatch, String)> {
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

/// Draws `items` from `(x, y)` down, one per 18 px.
pub(super) fn draw_legend(o: &mut String, x: f64, y: f64, items: &[(Swatch, String)]) {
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

pub(super) fn svg_header(w: f64, h: f64) -> String {
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    )
}

/// Escapes text for XML.
pub(super) fn xml(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// An obstacle seen from above, its corner and centre mapped by `map` (u to px) at `s` px
/// per u: walls dark, overhead obstacles light and dashed.
pub(super) fn obstacle_from_above(o: &mut String, ob: &Obstacle, map: &dyn Fn(f64, f64) -> (f64, f64), s: f64) {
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
