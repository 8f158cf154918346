//! Joint paths: every actuator's angle over time, piecewise linear, for motions that are not
//! oscillator gaits (a module carrying its free block to a new face, say), and the
//! block-against-block check such motions need ([`Simulator::follow`]).

use crate::error::SimError;
use crate::simulator::Simulator;
use crate::world::Sets;
use mtran_core::robot::Block;
use nalgebra::Isometry3;
use rapier3d::parry::query;
use rapier3d::prelude::*;
use serde::{Deserialize, Serialize};

/// Every actuator's angle at a few times, followed piecewise linearly ([`Simulator::follow`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointPath {
    /// Times from the start of the motion, s: the first 0, increasing.
    pub times: Vec<f64>,
    /// At each time, every actuator's angle, degrees, in actuator order and in the actuators'
    /// convention (the output `a` an oscillator would give; the physical angle is `sign * a`).
    pub angles: Vec<Vec<f64>>,
}

impl JointPath {
    /// The path's duration, s.
    pub fn duration(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }

    /// Whether the path can be followed by a robot of `actuators` actuators.
    pub fn validate(&self, actuators: usize) -> Result<(), SimError> {
        let bad = |why: String| Err(SimError::BadPath(why));
        if self.times.len() < 2 || self.times.len() != self.angles.len() {
            return bad(format!(
                "{} times and {} angle rows: at least two of each, as many",
                self.times.len(),
                self.angles.len()
            ));
        }
        if self.times[0] != 0.0 || self.times.windows(2).any(|w| !(w[1] > w[0] && w[1].is_finite())) {
            return bad("the times start at 0 and increase".into());
        }
        if let Some(k) = self.angles.iter().position(|a| a.len() != actuators) {
            return bad(format!("row {k} has {} angles, the robot {actuators} actuators", self.angles[k].len()));
        }
        let limit = mtran_core::robot::JOINT_LIMIT_DEG;
        if self.angles.iter().flatten().any(|a| !(a.is_finite() && a.abs() <= limit + 1e-9)) {
            return bad(format!("an angle is not within +-{limit} deg"));
        }
        Ok(())
    }

    /// Every actuator's angle (rad) and rate (rad/s) at `t` s from the start (held at the
    /// last row after the end).
    pub(crate) fn at_into(&self, t: f64, a: &mut [f64], da: &mut [f64]) {
        let k = self.times.partition_point(|&x| x <= t).clamp(1, self.times.len() - 1);
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let s = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
        for i in 0..a.len() {
            let (x0, x1) = (self.angles[k - 1][i], self.angles[k][i]);
            // Exactly the row's angle at either end and along a held stretch (bit for bit).
            a[i] = if x0 == x1 { x0 } else { x0 * (1.0 - s) + x1 * s }.to_radians();
            da[i] = if t < t1 { ((x1 - x0) / (t1 - t0)).to_radians() } else { 0.0 };
        }
    }
}

/// How deep (m) one block may go into another of another module before they count as passing
/// through each other: the connector's distance tolerance, so that faces latching may meet.
const SELF_PENETRATION_M: f64 = 0.01;

impl Simulator {
    /// The first pair of blocks of different modules and different bodies that go into each
    /// other deeper than the connector tolerance, as block indices (`module * 2 + block`).
    pub(crate) fn blocks_through_each_other(&self, sets: &Sets) -> Option<(usize, usize)> {
        let shapes: Vec<(usize, Isometry3<f32>, &dyn Shape)> = self
            .block_colliders
            .iter()
            .enumerate()
            .map(|(i, h)| {
                let c = &sets.colliders[*h];
                (i, (*c.position()).into(), c.shape())
            })
            .collect();
        for (i, (a, pa, sa)) in shapes.iter().enumerate() {
            for (b, pb, sb) in &shapes[i + 1..] {
                if a / 2 == b / 2 || self.blocks[*a].0 == self.blocks[*b].0 {
                    continue;
                }
                if let Ok(Some(c)) = query::contact(&(*pa).into(), *sa, &(*pb).into(), *sb, 0.0) {
                    if (c.dist as f64) < -SELF_PENETRATION_M {
                        return Some((*a, *b));
                    }
                }
            }
        }
        None
    }

    /// The robot `state` is in: this simulator's, or the structure a change of bonds made
    /// ([`SimState::topology`](crate::SimState::topology)).
    pub fn robot_of(&self, state: &crate::SimState) -> Result<mtran_core::robot::Robot, SimError> {
        Ok(self.for_state(state)?.robot.as_ref().clone())
    }

    /// Every block's frame in `state`, per module, A then B (u).
    pub fn block_frames_of(&self, state: &crate::SimState) -> Result<Vec<[Isometry3<f64>; 2]>, SimError> {
        let sim = self.for_state(state)?;
        let sets = sim.restore(state)?;
        Ok(sim.block_frames(&sets))
    }

    /// Every actuator's angle in `state`, degrees, in actuator order and convention (as a
    /// rollout samples them, and as a [`JointPath`] takes them).
    pub fn joint_angles_of(&self, state: &crate::SimState) -> Result<Vec<f64>, SimError> {
        let sim = self.for_state(state)?;
        let sets = sim.restore(state)?;
        Ok(sim.joint_angles(&sets))
    }

    /// What, if anything, block `block` of module `module` would go into at `pose` (its
    /// frame, u) with every other block at `blocks` (per module, A then B, u): another
    /// module's block (deeper than the connector's distance tolerance, so that faces about to
    /// latch may meet), the ground or an obstacle. `None`: clear. A kinematic check, for
    /// planning a motion before it is confirmed in physics.
    pub fn block_in_the_way(
        &self,
        module: usize,
        block: Block,
        pose: &Isometry3<f64>,
        blocks: &[[Isometry3<f64>; 2]],
    ) -> Option<String> {
        self.group_in_the_way(&[(module, block, *pose)], blocks)
    }

    /// [`Simulator::block_in_the_way`] for several blocks moving together (module, block,
    /// frame in u): what, if anything, one of them would go into among the blocks that do not
    /// move (a moving block is not checked against the other block of its own module), the
    /// ground or an obstacle.
    pub fn group_in_the_way(
        &self,
        moving: &[(usize, Block, Isometry3<f64>)],
        blocks: &[[Isometry3<f64>; 2]],
    ) -> Option<String> {
        let shape_of = |b: Block| self.template.colliders[self.block_colliders[b.index()]].shape();
        let to_m = |p: &Isometry3<f64>| -> Pose {
            let mut q = *p;
            q.translation.vector *= mtran_core::units::U;
            crate::geometry::to_pose(&q)
        };
        let moves = |m: usize, b: Block| moving.iter().any(|(mm, bb, _)| *mm == m && *bb == b);
        // Blocks whose bounding spheres are apart cannot meet (most pairs: checked first).
        let reach_u = |b: Block| {
            let s = shape_of(b).compute_local_bounding_sphere();
            (s.center.length() + s.radius) as f64 / mtran_core::units::U
        };
        let reach = [reach_u(Block::A), reach_u(Block::B)];
        for (module, block, pose) in moving {
            let (here, shape) = (to_m(pose), shape_of(*block));
            for (m, pair) in blocks.iter().enumerate() {
                for b in [Block::A, Block::B] {
                    if m == *module || moves(m, b) {
                        continue;
                    }
                    let apart = (pose.translation.vector - pair[b.index()].translation.vector).norm();
                    if apart > reach[block.index()] + reach[b.index()] {
                        continue;
                    }
                    if let Ok(Some(c)) = query::contact(&here, shape, &to_m(&pair[b.index()]), shape_of(b), 0.0) {
                        if (c.dist as f64) < -SELF_PENETRATION_M {
                            return Some(format!("block {}", self.block_name(m * 2 + b.index())));
                        }
                    }
                }
            }
            let lowest = shape.compute_aabb(&here).mins.z as f64;
            if lowest < -SELF_PENETRATION_M {
                return Some(format!("the ground ({:.3} u below it)", -lowest / mtran_core::units::U));
            }
            for (i, h) in self.obstacle_colliders.iter().enumerate() {
                let o = &self.template.colliders[*h];
                if let Ok(Some(c)) = query::contact(&here, shape, o.position(), o.shape(), 0.0) {
                    if c.dist <= 0.0 {
                        return Some(format!("obstacle {i}"));
                    }
                }
            }
        }
        None
    }

    /// The name of block `index` (`module * 2 + block`): `P1.A`.
    pub fn block_name(&self, index: usize) -> String {
        let m = &self.robot.description().modules[index / 2];
        format!("{}.{:?}", m.name, if index % 2 == 0 { Block::A } else { Block::B })
    }
}
