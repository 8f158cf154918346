//! What a plan that changes shape writes: `plan.json` (the legs, the change, the counts),
//! `replay.glb` (every block and link through the change), `snapshots.svg` and `tree.svg`
//! (both legs and the change on one field), and each leg's own outputs under `legs/`.

use super::plan::{Leg, Reshaped, Tried};
use crate::glb::{Stretch, write_glb_changing};
use crate::reconfig::{sequence_json, sequence_panels};
use crate::report::sequence_svg;
use mtran_core::robot::{Robot, RobotDescription};
use mtran_sim::{BodyFrame, Frame, Rollout, Simulator};
use serde_json::{Value, json};
use std::path::Path;

/// The simulator a piece of the motion runs in.
#[derive(Clone, Copy)]
enum In<'a> {
    /// The first structure's.
    Home,
    /// One built for a structure a motion made ([`mtran_sim::SimState::topology`]).
    Made(&'a RobotDescription),
    /// The new structure's own.
    Target,
}

/// A piece of the motion in one structure: where it runs, the module playing each of its
/// modules, its rollouts, the part of them it is (the samples after `from` s and up to `to`
/// s: a motion splits where its bond is made), and its shift onto the plan's clock.
struct Piece<'a> {
    at: In<'a>,
    modules: Vec<String>,
    rollouts: Vec<&'a Rollout>,
    from: f64,
    to: f64,
    shift: f64,
}

impl Piece<'_> {
    /// Whether a sample at `time` (the rollouts' clock) belongs to this piece.
    fn holds(&self, time: f64) -> bool {
        time > self.from && time <= self.to
    }
}

fn names_in(d: &RobotDescription) -> Vec<String> {
    d.modules.iter().map(|m| m.name.clone()).collect()
}

impl Reshaped {
    /// The folder names of the legs under `legs/`: the locomotion before (if any), the
    /// change, the locomotion after.
    pub fn leg_folders(&self) -> (Option<String>, String, String) {
        let n = usize::from(self.before.is_some());
        (
            self.before.as_ref().map(|l| format!("1-{}", l.system.sim.robot().name())),
            format!("{}-change", n + 1),
            format!("{}-{}", n + 2, self.after.system.sim.robot().name()),
        )
    }

    /// The motion piece by piece, each in the structure it is in: the locomotion before, the
    /// move to the assembled angles, each reconfiguration motion (split where its bond is
    /// made), the new structure's move to its assembled angles, the locomotion after.
    fn pieces(&self) -> Vec<Piece<'_>> {
        let all = |at, modules, rollouts, shift| Piece {
            at,
            modules,
            rollouts,
            from: f64::NEG_INFINITY,
            to: f64::INFINITY,
            shift,
        };
        let home = names_of(&self.home);
        let mut out = Vec::new();
        if let Some(l) = &self.before {
            out.push(all(In::Home, home.clone(), l.run.replay.steps.iter().collect(), 0.0));
        }
        out.push(all(In::Home, home.clone(), vec![&self.change.prepare], 0.0));
        let (mut at, mut modules) = (In::Home, home);
        for m in &self.change.motions {
            let t = m.rollout.bond_changes.first().map_or(f64::INFINITY, |e| e.time);
            let rollouts = vec![&m.rollout];
            out.push(Piece {
                at,
                modules: modules.clone(),
                rollouts: rollouts.clone(),
                from: f64::NEG_INFINITY,
                to: t,
                shift: 0.0,
            });
            if let Some(d) = m.rollout.end.topology.as_deref() {
                (at, modules) = (In::Made(d), names_in(d));
            }
            out.push(Piece { at, modules: modules.clone(), rollouts, from: t, to: f64::INFINITY, shift: 0.0 });
        }
        let modules = self.change.modules.clone();
        out.push(all(In::Target, modules.clone(), vec![&self.change.assemble], 0.0));
        out.push(all(In::Target, modules, self.after.run.replay.steps.iter().collect(), self.after_offset()));
        out
    }

    /// Where the locomotion after the change starts on the plan's clock (its own starts at 0;
    /// the legs before and the change run on the start's): the change's end.
    fn after_offset(&self) -> f64 {
        self.change.assemble.times.last().copied().unwrap_or(0.0)
    }

    /// Every recorded frame of the plan on one clock (from 0 at the start), its blocks in the
    /// order of the first structure's modules (so that each keeps its colour).
    fn frames(&self) -> std::io::Result<Vec<Frame>> {
        let home = names_of(&self.home);
        let mut out: Vec<Frame> = Vec::new();
        for p in self.pieces() {
            for f in p.rollouts.iter().flat_map(|r| r.frames.iter()).filter(|f| p.holds(f.time)) {
                let time = f.time + p.shift;
                if out.last().is_some_and(|l| time <= l.time) {
                    continue;
                }
                let mut blocks = Vec::with_capacity(f.blocks.len());
                for n in &home {
                    let i = p.modules.iter().position(|m| m == n).ok_or_else(|| {
                        std::io::Error::other(format!("module {n} is missing from a stretch of the motion"))
                    })?;
                    blocks.extend_from_slice(&f.blocks[2 * i..2 * i + 2]);
                }
                out.push(Frame { time, blocks });
            }
        }
        Ok(out)
    }

    /// The two title lines of the plan's figures.
    fn title(&self, o: &mut String, what: &str) {
        let c = &self.change;
        let status = if self.solved() { "solved" } else { "not solved" };
        let line1 = format!("{} \u{00b7} seed {} \u{00b7} {status}", self.home.scenario.name, self.after.run.seed);
        let before = self.before.as_ref().map_or(0, |l| l.run.path_inputs().len());
        let line2 = format!(
            "{what}: {before} steps as {}, {} motions to {} ({:.1} s, {} bond changes), {} steps as {} \u{00b7} {:.0} s of motion",
            c.from,
            c.motions.len(),
            c.to,
            c.seconds(),
            c.bond_changes(),
            self.after.run.path_inputs().len(),
            c.to,
            self.seconds()
        );
        crate::report::title_lines(o, &line1, &line2);
    }

    /// `snapshots.svg` of the whole plan ([`crate::report::MAX_SNAPSHOTS`] frames at most):
    /// the start, frames of the locomotion before, of the change (its start, each motion's
    /// end, the new structure assembled) and of the locomotion after, each module in its
    /// colour throughout.
    pub fn snapshots_svg(&self) -> std::io::Result<String> {
        let frames = self.frames()?;
        let mut path: Vec<(f64, f64)> = Vec::new();
        if let Some(l) = &self.before {
            path.extend(l.run.replay.steps.iter().flat_map(|r| r.poses.iter()).map(|p| (p.x, p.y)));
        }
        path.extend(self.after.run.replay.steps.iter().flat_map(|r| r.poses.iter()).map(|p| (p.x, p.y)));
        // The times to show: spread over the legs, and the change's start and end.
        let change_start = self.change.prepare.times.first().copied().unwrap_or(0.0);
        let change_end = self.after_offset();
        let end = frames.last().map_or(0.0, |f| f.time);
        let mut want = vec![0.0, change_start, (change_start + change_end) / 2.0, change_end];
        let spare = crate::report::MAX_SNAPSHOTS.saturating_sub(want.len() + 1);
        let (b, a) = if self.before.is_some() { (spare / 2, spare - spare / 2) } else { (0, spare) };
        want.extend((1..=b).map(|k| change_start * k as f64 / (b + 1) as f64));
        want.extend((1..=a).map(|k| change_end + (end - change_end) * k as f64 / (a + 1) as f64));
        want.push(end);
        want.sort_by(f64::total_cmp);
        let mut picked: Vec<usize> = want
            .iter()
            .filter_map(|&t| {
                (0..frames.len()).min_by(|&x, &y| (frames[x].time - t).abs().total_cmp(&(frames[y].time - t).abs()))
            })
            .collect();
        picked.dedup();
        let shown: Vec<&Frame> = picked.iter().map(|&i| &frames[i]).collect();
        Ok(crate::report::snapshots_page(&self.home, &|o| self.title(o, "replay"), &path, &shown))
    }

    /// `tree.svg` of the whole plan: both legs' searches and executed paths, and where the
    /// shape changed.
    pub fn tree_svg(&self) -> String {
        let mut legs: Vec<&crate::report::PlanRun> = self.before.iter().map(|l| &l.run).collect();
        legs.push(&self.after.run);
        let p = self.change.prepare.final_pose();
        let label = format!("{} to {}", self.change.from, self.change.to);
        crate::report::legs_tree_svg(&self.home, &|o| self.title(o, "explored"), &legs, &[([p.x, p.y], label)])
    }

    /// `replay.glb` of the whole plan ([`write_glb_changing`]): every block and link
    /// through both legs and the change, over the scenario's ground with its obstacles,
    /// start and goal.
    pub fn replay_glb(&self) -> std::io::Result<Vec<u8>> {
        let pieces = self.pieces();
        // A simulator for each structure a motion made; the two others are the legs' own.
        let home = &self.home.sim;
        let made: Vec<Option<Simulator>> = pieces
            .iter()
            .map(|p| match p.at {
                In::Made(d) => {
                    let robot = Robot::new(d.clone()).map_err(std::io::Error::other)?;
                    Simulator::new(robot, *home.config(), home.obstacles().to_vec(), home.bounds())
                        .map(Some)
                        .map_err(std::io::Error::other)
                }
                _ => Ok(None),
            })
            .collect::<std::io::Result<_>>()?;
        let stretches: Vec<Stretch<'_>> = pieces
            .iter()
            .zip(&made)
            .map(|(p, own)| {
                let sim = match (&p.at, own) {
                    (_, Some(s)) => s,
                    (In::Target, None) => &self.after.system.sim,
                    _ => home,
                };
                // A rollout's first sample repeats the one before's last: the writer drops it.
                let frames = p.rollouts.iter().flat_map(|r| r.bodies.iter()).filter(|f| p.holds(f.time));
                let frames = frames.map(|f| BodyFrame { time: f.time + p.shift, poses: f.poses.clone() }).collect();
                Stretch { sim, modules: p.modules.clone(), frames }
            })
            .collect();
        write_glb_changing(&stretches, &crate::report::surroundings(&self.home))
    }

    /// The content of `plan.json`: the status of the whole plan, the structures along it,
    /// `counts` (locomotion `path_steps`, `reconfigurations`, `bond_changes` made and
    /// released, reconfiguration `motions`), its duration, the place of the change, the legs
    /// (each locomotion's steps and folder; the change's sequence, motions and the module
    /// playing each part of the new structure), and what else was tried (`tried`).
    pub fn plan_json(&self, tried: Value) -> Value {
        let (before_dir, change_dir, after_dir) = self.leg_folders();
        let leg = |l: &Leg, dir: &str| {
            json!({
                "kind": "locomotion",
                "robot": l.system.sim.robot().name(),
                "status": l.run.solution.status.name(),
                "solved": l.run.solved(),
                "steps": l.run.path_inputs().len(),
                "inputs": l.run.path_inputs(),
                "seconds": l.seconds(),
                "start": [l.run.start.pose.x, l.run.start.pose.y, l.run.start.pose.theta_deg],
                "end": l.run.replay.final_pose,
                "folder": format!("legs/{dir}"),
            })
        };
        let c = &self.change;
        let mut legs = Vec::new();
        if let (Some(l), Some(d)) = (&self.before, &before_dir) {
            legs.push(leg(l, d));
        }
        legs.push(json!({
            "kind": "reconfiguration",
            "from": c.from,
            "to": c.to,
            "seconds": c.seconds(),
            "bond_changes": c.bond_changes(),
            "modules": c.modules,
            "search_seconds": c.search_seconds,
            "sequence": sequence_json(&c.sequence, &c.motions),
            "folder": format!("legs/{change_dir}"),
        }));
        legs.push(leg(&self.after, &after_dir));
        let s = &self.switch;
        json!({
            "scenario": self.home.scenario.name,
            "status": self.after.run.solution.status.name(),
            "solved": self.solved(),
            "seed": self.after.run.seed,
            "structures_along": [c.from, c.to],
            "counts": {
                "path_steps": self.path_steps(),
                "reconfigurations": 1,
                "bond_changes": c.bond_changes(),
                "motions": c.motions.len(),
            },
            "path_seconds": self.seconds(),
            "switch": {"pose": [s.pose.0, s.pose.1, s.pose.2], "at_start": s.at_start},
            "start": [self.start.pose.x, self.start.pose.y, self.start.pose.theta_deg],
            "legs": legs,
            "replay": {"confirmed": self.solved(), "final_pose": self.after.run.replay.final_pose},
            "tried": tried,
        })
    }

    /// Writes the plan into `dir` (`plan.json`, `replay.glb`, `snapshots.svg`, `tree.svg`,
    /// and each leg's own outputs under `legs/`: a locomotion's six files, the change's
    /// `reconfig.json` and `reconfig.svg`), into a fresh sibling folder first, then swapped
    /// into place.
    pub fn write(&self, dir: &Path, tried: Value) -> std::io::Result<()> {
        let plan = serde_json::to_string_pretty(&self.plan_json(tried)).map_err(std::io::Error::other)?;
        let c = &self.change;
        let seq =
            serde_json::to_string_pretty(&sequence_json(&c.sequence, &c.motions)).map_err(std::io::Error::other)?;
        let panels = sequence_panels(&self.home.sim, &c.prepare.end, &c.motions).map_err(std::io::Error::other)?;
        let title = format!("{} to {}: {} motions, each confirmed in physics", c.from, c.to, c.motions.len());
        let figure = sequence_svg(&title, &panels, &names_of(&self.home));
        let (glb, snapshots, tree) = (self.replay_glb()?, self.snapshots_svg()?, self.tree_svg());
        let (before_dir, change_dir, after_dir) = self.leg_folders();
        crate::report::fill_atomically(dir, &|tmp| {
            if let (Some(l), Some(d)) = (&self.before, &before_dir) {
                l.run.write(&l.system, &tmp.join("legs").join(d))?;
            }
            self.after.run.write(&self.after.system, &tmp.join("legs").join(&after_dir))?;
            let change = tmp.join("legs").join(&change_dir);
            std::fs::create_dir_all(&change)?;
            std::fs::write(change.join("reconfig.json"), &seq)?;
            std::fs::write(change.join("reconfig.svg"), &figure)?;
            std::fs::write(tmp.join("plan.json"), &plan)?;
            std::fs::write(tmp.join("replay.glb"), &glb)?;
            std::fs::write(tmp.join("snapshots.svg"), &snapshots)?;
            std::fs::write(tmp.join("tree.svg"), &tree)
        })
    }
}

/// The module names of a system's robot, in its order.
fn names_of(system: &crate::system::System) -> Vec<String> {
    system.sim.robot().description().modules.iter().map(|m| m.name.clone()).collect()
}

impl Tried {
    /// One row per plan tried: the plan that keeps its shape, then each change (the structure
    /// it becomes, where, whether it solved, its locomotion steps, its duration, or why not),
    /// `chosen` on the one kept.
    pub fn rows(&self, structures: &[String]) -> Value {
        let chosen = self.chosen();
        let mut rows = vec![match &self.alone {
            Ok(l) => json!({
                "structures": [structures[0]],
                "solved": l.run.solved(),
                "status": l.run.solution.status.name(),
                "path_steps": l.run.path_inputs().len(),
                "path_seconds": l.seconds(),
                "reason": l.run.solution.reason,
                "chosen": chosen == Some(super::Chosen::Alone),
            }),
            Err(e) => json!({"structures": [structures[0]], "solved": false, "error": e, "chosen": false}),
        }];
        for (k, (to, switch, r)) in self.changes.iter().enumerate() {
            let at = switch.map(|s| json!({"pose": [s.pose.0, s.pose.1, s.pose.2], "at_start": s.at_start}));
            let chosen = chosen == Some(super::Chosen::Change(k));
            rows.push(match r {
                Ok(p) => json!({
                    "structures": [structures[0], structures[*to]],
                    "switch": at,
                    "solved": p.solved(),
                    "status": p.after.run.solution.status.name(),
                    "path_steps": p.path_steps(),
                    "path_seconds": p.seconds(),
                    "reconfiguration_seconds": p.change.seconds(),
                    "reason": p.after.run.solution.reason,
                    "chosen": chosen,
                }),
                Err(e) => json!({
                    "structures": [structures[0], structures[*to]],
                    "switch": at,
                    "solved": false,
                    "error": e.why,
                    "steps_before": e.before.as_ref().map(|l| l.run.path_inputs().len()),
                    "motions_confirmed": e.change.as_ref().map(|c| c.motions.len()),
                    "chosen": false,
                }),
            });
        }
        Value::Array(rows)
    }
}

impl super::plan::Failed {
    /// Locomotion steps and reconfiguration motions confirmed before the plan was cut short.
    pub fn progress(&self) -> usize {
        self.before.as_ref().map_or(0, |l| l.run.path_inputs().len())
            + self.change.as_ref().map_or(0, |c| c.motions.len())
    }

    /// Writes what was confirmed of a plan cut short into `dir`: `plan.json` (status
    /// `stopped` when the change was begun, `not_reached` when the locomotion before it did
    /// not reach its place; why, the legs confirmed, `tried`), the locomotion before the change under
    /// `legs/` (its six files: a plan replayable to its last step) and the change's confirmed
    /// motions in `legs/*-change/reconfig.json`.
    pub fn write(&self, dir: &Path, scenario: &str, tried: Value) -> std::io::Result<()> {
        let mut legs = Vec::new();
        let before = self.before.as_ref().map(|l| (l, format!("1-{}", l.system.sim.robot().name())));
        if let Some((l, d)) = &before {
            legs.push(json!({
                "kind": "locomotion",
                "robot": l.system.sim.robot().name(),
                "steps": l.run.path_inputs().len(),
                "inputs": l.run.path_inputs(),
                "seconds": l.seconds(),
                "end": l.run.replay.final_pose,
                "folder": format!("legs/{d}"),
            }));
        }
        let change_dir = format!("{}-change", legs.len() + 1);
        let record = self.change.as_ref().map(|c| {
            let seq = c.sequence.clone().unwrap_or(crate::reconfig::Sequence { moves: vec![], expanded: 0, seen: 0 });
            sequence_json(&seq, &c.motions)
        });
        if let (Some(c), Some(r)) = (&self.change, &record) {
            let made: usize = c.motions.iter().map(|m| m.change.make.len() + m.change.release.len()).sum();
            legs.push(json!({
                "kind": "reconfiguration",
                "finished": false,
                "motions_confirmed": c.motions.len(),
                "bond_changes": made,
                "sequence": r,
                "folder": format!("legs/{change_dir}"),
            }));
        }
        let plan = json!({
            "scenario": scenario,
            "status": if self.change.is_some() { "stopped" } else { "not_reached" },
            "solved": false,
            "reason": self.why,
            "counts": {
                "path_steps": self.before.as_ref().map_or(0, |l| l.run.path_inputs().len()),
                "reconfigurations": 0,
                "motions": self.change.as_ref().map_or(0, |c| c.motions.len()),
            },
            "legs": legs,
            "tried": tried,
        });
        let text = serde_json::to_string_pretty(&plan).map_err(std::io::Error::other)?;
        crate::report::fill_atomically(dir, &|tmp| {
            if let Some((l, d)) = &before {
                l.run.write(&l.system, &tmp.join("legs").join(d))?;
            }
            if let Some(r) = &record {
                let change = tmp.join("legs").join(&change_dir);
                std::fs::create_dir_all(&change)?;
                std::fs::write(
                    change.join("reconfig.json"),
                    serde_json::to_string_pretty(r).map_err(std::io::Error::other)?,
                )?;
            }
            std::fs::write(tmp.join("plan.json"), &text)
        })
    }
}
