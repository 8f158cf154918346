//! `tree.svg`: what the planner explored on the X-Y plane (the paper's Fig. 13).

use super::plot::{Plot, Swatch, draw_legend, scene_legend, svg_header};
use super::{BOTTOM, EXPANDED, EXPLORED, LEFT, LEGEND_W, PATH_RED, RIGHT, SCALE, TOP, TREE_BLUE, WAYPOINT};
use crate::report::PlanRun;
use crate::system::System;
use std::collections::HashSet;
use std::fmt::Write as _;

/// Segments per `<path>` of the model edges in `tree.svg`.
const EDGES_PER_PATH: usize = 2000;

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
        if !self.data.searches.is_empty() {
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
        // A planner that searches a model executes every step of its path before it joins.
        let path_label = if !self.data.searches.is_empty() {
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
    pub(super) fn model_explored(&self, o: &mut String, plot: &Plot, legend: &mut Vec<(Swatch, String)>) {
        // Model edges of the first search (the plan from the start), merged when their ends
        // fall in the same 2 px cells.
        let first = &self.data.searches[0];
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
        for e in &self.data.searches {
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
        legend.push((
            Swatch::Dot(EXPANDED),
            format!("states expanded ({expanded}, {} searches)", self.data.searches.len()),
        ));
        // The path each search chose on the model.
        for e in &self.data.searches {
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
            self.data.searches.iter().filter(|e| e.reached).filter_map(|e| e.waypoint).collect();
        waypoints.dedup();
        if !waypoints.is_empty() {
            let _ = writeln!(o, "<g id=\"waypoints\">");
            for w in &waypoints {
                let _ = writeln!(
                    o,
                    "<circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{:.1}\" fill=\"none\" stroke=\"{WAYPOINT}\" stroke-width=\"1.5\" stroke-dasharray=\"3 2\"/>",
                    plot.px(w[0]),
                    plot.py(w[1]),
                    self.settings.model.waypoint_tolerance * plot.s
                );
            }
            o.push_str("</g>\n");
            legend.push((
                Swatch::Ring(WAYPOINT),
                format!(
                    "waypoints headed for ({}, within {} u)",
                    waypoints.len(),
                    self.settings.model.waypoint_tolerance
                ),
            ));
        }
    }
}
