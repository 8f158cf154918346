//! A finished planning run ([`PlanRun`]) and everything written about it, one file per
//! output kind: `plan.json` and `tree.json` (`json.rs`), `trajectory.csv` (`csv.rs`),
//! `tree.svg` and `snapshots.svg` (`svg.rs`), `replay.glb` (`glb.rs`, over [`crate::glb`]). The `plan` command and the Python bindings both
//! produce their outputs here, so the two never disagree.

mod csv;
mod glb;
mod json;
mod svg;

pub(crate) use glb::surroundings;
pub use svg::{MAX_SNAPSHOTS, SequencePanel, sequence_svg};
pub(crate) use svg::{legs_tree_svg, snapshots_page, title_lines};

use crate::replay::{Replay, UnderStep};
use crate::system::{Node, System};
use mtran_rrt::{PlannerData, PlannerSettings, PlannerStatus, Solution};
use std::path::Path;

/// One planning run: the planner's solution and tree, the replay of its path and timings
/// (made by [`System::run`]).
pub struct PlanRun {
    /// The settled start node.
    pub start: Node,
    /// The planner's answer.
    pub solution: Solution,
    /// The explored tree, the planner's searches (if it searches a model) and its own counts.
    pub data: PlannerData<Node>,
    /// The replay of the path from the start in a fresh simulation.
    pub replay: Replay,
    /// The seed used.
    pub seed: u64,
    /// The planner settings used: the scenario's with the run's overrides in place.
    pub settings: PlannerSettings,
    /// Wall time of the whole run (planning and replay), s.
    pub wall_seconds: f64,
    /// The planner's name ([`mtran_rrt::Planner::name`]).
    pub planner: &'static str,
}

impl PlanRun {
    /// The input indices along the path of `solution` in `data`, in order.
    pub fn inputs_along(solution: &Solution, data: &PlannerData<Node>) -> Vec<usize> {
        solution.path.iter().skip(1).filter_map(|&v| data.vertices[v].input).collect()
    }

    /// The input indices along the path, in order.
    pub fn path_inputs(&self) -> Vec<usize> {
        Self::inputs_along(&self.solution, &self.data)
    }

    /// Solved: an exact solution whose replay confirms it ([`Replay::confirms`]: run to its
    /// end, in the goal, touching nothing; a cancelled replay never confirms).
    pub fn solved(&self) -> bool {
        self.solution.status == PlannerStatus::Exact && self.replay.confirms()
    }

    /// The path's steps that have the robot under an overhead obstacle, with their stance:
    /// see [`Replay::steps_under_overhead`].
    pub fn steps_under_overhead(&self, system: &System) -> Vec<UnderStep> {
        system.steps_under_overhead(&self.replay, &self.path_inputs())
    }

    /// Writes the six outputs into `dir` atomically: into a fresh sibling folder first, then
    /// swapped into place, so a failed run never leaves a half-written or missing result of an
    /// earlier one.
    pub fn write(&self, system: &System, dir: &Path) -> std::io::Result<()> {
        let plan = serde_json::to_string_pretty(&self.plan_json(system)).map_err(std::io::Error::other)?;
        write_atomically(
            dir,
            &[
                ("plan.json", plan.into_bytes()),
                ("tree.json", self.tree_json().to_string().into_bytes()),
                ("trajectory.csv", self.trajectory_csv(system).into_bytes()),
                ("tree.svg", self.tree_svg(system).into_bytes()),
                ("snapshots.svg", self.snapshots_svg(system).into_bytes()),
                ("replay.glb", self.replay_glb(system)?),
            ],
        )
    }
}

/// Writes files into a fresh sibling folder, then swaps it into place.
fn write_atomically(dir: &Path, files: &[(&str, Vec<u8>)]) -> std::io::Result<()> {
    fill_atomically(dir, &|tmp| {
        for (name, text) in files {
            std::fs::write(tmp.join(name), text)?;
        }
        Ok(())
    })
}

/// Fills a fresh sibling folder of `dir` with `fill`, then swaps it into place: a failure
/// leaves whatever `dir` held before.
pub(crate) fn fill_atomically(dir: &Path, fill: &dyn Fn(&Path) -> std::io::Result<()>) -> std::io::Result<()> {
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent)?;
    let leaf = dir.file_name().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "out".into());
    let tmp = parent.join(format!(".{leaf}.tmp-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    std::fs::create_dir_all(&tmp)?;
    fill(&tmp)?;
    let old = parent.join(format!(".{leaf}.old-{}", std::process::id()));
    if dir.exists() {
        std::fs::rename(dir, &old)?;
    }
    std::fs::rename(&tmp, dir)?;
    let _ = std::fs::remove_dir_all(&old);
    Ok(())
}
