//! `tree.svg` (what the planner explored on the X-Y plane, the paper's Fig. 13) and
//! `snapshots.svg` (a handful of frames of the replayed motion from above and from the side,
//! Figs. 11-12). Both carry a title line, axes in u with a light grid, and a legend.
//!
//! Where things are: this file (the layout, the colours and the title lines both share),
//! `plot.rs` (the field mapped to pixels with its axes, obstacles, start and goal; the legend;
//! small SVG helpers), `tree.rs` (`tree.svg`), `snapshots.rs` (`snapshots.svg`: the frames
//! it picks, their panels, the blocks drawn in their modules' colours), `sequence.rs`
//! (`reconfiguration.svg`: a reconfiguration sequence, a panel per configuration), `legs.rs`
//! (`tree.svg` of a plan in legs, a plan that changes shape).

mod legs;
mod plot;
mod sequence;
mod snapshots;
mod tree;

pub(crate) use legs::legs_tree_svg;
pub use sequence::{SequencePanel, sequence_svg};
pub use snapshots::MAX_SNAPSHOTS;
pub(crate) use snapshots::snapshots_page;

use super::PlanRun;
use crate::system::System;
use plot::xml;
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
        let planner = self.planner;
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
        title_lines(o, &line1, &line2);
    }
}

/// A figure's two title lines (escaped here), as every figure of a plan has them.
pub(crate) fn title_lines(o: &mut String, line1: &str, line2: &str) {
    let _ = writeln!(
        o,
        "<text id=\"title\" x=\"{LEFT}\" y=\"20\" {FONT} font-size=\"15\" font-weight=\"bold\">{}</text>",
        xml(line1)
    );
    let _ = writeln!(o, "<text x=\"{LEFT}\" y=\"38\" {FONT} font-size=\"12\" fill=\"#444\">{}</text>", xml(line2));
}
