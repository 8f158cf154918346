//! The check after every physics step of a rollout: is the motion still acceptable?
//!
//! In this order, the first that applies wins: a numerical blow-up (a body not finite or too
//! fast), touching an obstacle, Module 1 tipped over, Module 1 out of the bounds.

use crate::geometry::from_pose;
use crate::simulator::Simulator;
use crate::world::Sets;
use mtran_core::units::U;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Why a rollout's motion is not acceptable to a planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Invalid {
    /// A part of the robot touched an obstacle: the first one touched, by its index in the
    /// scenario's (the simulator's) obstacles.
    Collision {
        /// The obstacle's index.
        obstacle: usize,
    },
    /// Module 1 left the bounds.
    OutOfBounds,
    /// Module 1's up axis turned further from vertical than the configured angle.
    Tipped,
    /// The simulation produced NaN or an absurd velocity.
    BlowUp,
    /// Two blocks of different modules went through each other (deeper than the connector's
    /// distance tolerance), by their indices `module * 2 + block` (A = 0, B = 1). Checked only
    /// by [`Simulator::follow`](crate::Simulator::follow): the physics has no contacts between
    /// the robot's own blocks, so a gait cannot do it and a joint path must not.
    SelfCollision {
        /// The first block.
        first: usize,
        /// The second.
        second: usize,
    },
}

/// Touching: a contact point closer than this (m), or one the solver pushed on. (Rapier also
/// reports predictive contacts up to 2 cm apart; those are near misses, not touches.)
const TOUCH_M: f32 = 1e-3;

impl Invalid {
    /// A short name: `collision`, `out_of_bounds`, `tipped`, `blow_up`, `self_collision`.
    pub fn name(&self) -> &'static str {
        match self {
            Invalid::Collision { .. } => "collision",
            Invalid::OutOfBounds => "out_of_bounds",
            Invalid::Tipped => "tipped",
            Invalid::BlowUp => "blow_up",
            Invalid::SelfCollision { .. } => "self_collision",
        }
    }

    /// The obstacle touched, for a collision.
    pub fn obstacle(&self) -> Option<usize> {
        match self {
            Invalid::Collision { obstacle } => Some(*obstacle),
            _ => None,
        }
    }
}

impl std::fmt::Display for Invalid {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Invalid::Collision { obstacle } => write!(f, "touched obstacle {obstacle}"),
            Invalid::OutOfBounds => f.write_str("left the bounds"),
            Invalid::Tipped => f.write_str("tipped over"),
            Invalid::BlowUp => f.write_str("the physics blew up"),
            Invalid::SelfCollision { first, second } => {
                write!(f, "blocks {first} and {second} went through each other")
            }
        }
    }
}

/// Any body turning faster than this is a numerical blow-up, rad/s.
const MAX_ANGULAR_SPEED: f32 = 200.0;

impl Simulator {
    /// The cosine of the tip angle: Module 1 has tipped over when its up axis's vertical
    /// component falls below it.
    pub fn tip_cos(&self) -> f64 {
        self.config.tip_angle_deg.to_radians().cos()
    }

    /// What, if anything, makes the current step invalid; `tip_cos` is [`Simulator::tip_cos`].
    /// With `tip`, a block (its index, `module * 2 + block`) and the vector of its frame that
    /// points up when it is upright: that block's tilt is the one checked, instead of the
    /// reference body's.
    pub(crate) fn check(&self, sets: &Sets, tip_cos: f64, tip: Option<(usize, Vector3<f64>)>) -> Option<Invalid> {
        if self.blown_up(sets) {
            return Some(Invalid::BlowUp);
        }
        if let Some(obstacle) = self.touched_obstacle(sets) {
            return Some(Invalid::Collision { obstacle });
        }
        let r = from_pose(sets.bodies[self.body_handles[self.robot.reference_body()]].position());
        let up = match tip {
            Some((block, up)) => {
                let (body, local) = &self.blocks[block];
                (from_pose(sets.bodies[self.body_handles[*body]].position()) * local).rotation * up
            }
            None => r.rotation * self.reference_up,
        };
        if up.z < tip_cos {
            return Some(Invalid::Tipped);
        }
        if let Some(b) = self.bounds {
            if !b.contains(r.translation.x / U, r.translation.y / U) {
                return Some(Invalid::OutOfBounds);
            }
        }
        None
    }

    /// Whether any body's pose or velocity is not finite, or it moves absurdly fast.
    fn blown_up(&self, sets: &Sets) -> bool {
        self.body_handles.iter().any(|h| {
            let b = &sets.bodies[*h];
            let (t, v, w) = (b.translation(), b.linvel(), b.angvel());
            let finite = t.is_finite() && v.is_finite() && w.is_finite();
            !finite || v.length() as f64 > self.config.max_speed || w.length() > MAX_ANGULAR_SPEED
        })
    }

    /// The first obstacle touched, if any.
    fn touched_obstacle(&self, sets: &Sets) -> Option<usize> {
        self.obstacle_colliders.iter().position(|h| {
            sets.narrow_phase.contact_pairs_with(*h).any(|p| {
                p.solver_manifolds()
                    .iter()
                    .chain(p.manifolds())
                    .any(|m| m.points.iter().any(|c| c.dist <= TOUCH_M || c.data.impulse > 0.0))
            })
        })
    }
}
