//! The figures of a plan in several legs (a plan that changes shape): `tree.svg` with every
//! leg's search and path on one field and the places where the legs meet.

use super::plot::{Plot, Swatch, draw_legend, scene_legend, svg_header, xml};
use super::{BOTTOM, FONT, LEFT, LEGEND_W, PATH_RED, RIGHT, SCALE, TOP};
use crate::report::PlanRun;
use crate::system::System;
use std::fmt::Write as _;

/// Colour of the places where a plan changes shape.
const CHANGE: &str = "#8e24aa";

/// `tree.svg` of a plan in legs on `system`'s field: `title`'s lines, what each leg's
/// planner explored (the model planner's searches), each leg's executed path, and a ring at
/// each of `changes` (`(x, y)` in u, a label) where the shape changed.
pub(crate) fn legs_tree_svg(
    system: &System,
    title: &dyn Fn(&mut String),
    legs: &[&PlanRun],
    changes: &[([f64; 2], String)],
) -> String {
    let plot = Plot::new(system, LEFT, TOP, SCALE);
    let mut o = svg_header(plot.x0 + plot.w + RIGHT + LEGEND_W, plot.y0 + plot.h + BOTTOM);
    title(&mut o);
    plot.axes(&mut o);
    plot.obstacles(&mut o, &system.scenario.obstacles);
    let mut legend = Vec::new();
    for (k, leg) in legs.iter().enumerate() {
        let mut own = Vec::new();
        if !leg.data.searches.is_empty() {
            leg.model_explored(&mut o, &plot, &mut own);
        }
        if k == 0 {
            legend.extend(own);
        } else if !own.is_empty() {
            legend.push((Swatch::Dot(super::EXPANDED), format!("leg {}'s searches, drawn alike", k + 1)));
        }
    }
    let mut steps = Vec::new();
    for (k, leg) in legs.iter().enumerate() {
        let pts: Vec<String> = leg
            .solution
            .path
            .iter()
            .map(|&v| {
                let p = leg.data.vertices[v].state.pose;
                format!("{:.1},{:.1}", plot.px(p.x), plot.py(p.y))
            })
            .collect();
        let dash = if k % 2 == 1 { " stroke-dasharray=\"9 4\"" } else { "" };
        let _ = writeln!(
            o,
            "<polyline class=\"path\" id=\"path-{}\" points=\"{}\" fill=\"none\" stroke=\"{PATH_RED}\" stroke-width=\"3.5\" stroke-linejoin=\"round\"{dash}/>",
            k + 1,
            pts.join(" ")
        );
        steps.push(leg.path_inputs().len());
        let what = format!("executed path of leg {} ({} steps, physics)", k + 1, steps[k]);
        legend.push((Swatch::Line(PATH_RED, 3.5, k % 2 == 1), what));
    }
    for (k, (at, label)) in changes.iter().enumerate() {
        let (x, y) = (plot.px(at[0]), plot.py(at[1]));
        let _ = writeln!(
            o,
            "<g class=\"change\" id=\"change-{}\"><circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"14\" fill=\"none\" stroke=\"{CHANGE}\" stroke-width=\"3\"/><text x=\"{:.1}\" y=\"{:.1}\" {FONT} font-size=\"11\" fill=\"{CHANGE}\">{}</text></g>",
            k + 1,
            x + 17.0,
            y - 10.0,
            xml(label)
        );
    }
    if !changes.is_empty() {
        legend.push((Swatch::Ring(CHANGE), "where the shape changed (in physics)".into()));
    }
    plot.start_goal(&mut o, system);
    legend.extend(scene_legend(system));
    draw_legend(&mut o, plot.x0 + plot.w + RIGHT + 8.0, plot.y0, &legend);
    o.push_str("</svg>\n");
    o
}
