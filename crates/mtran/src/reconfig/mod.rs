//! Reconfiguration: M-TRAN's own way of moving a module to a new site, planned in the
//! module's joint space and confirmed in physics ([`plan_motion`]).
//!
//! A module attached to the rest of the robot by one of its blocks turns its two joints to
//! carry its other block to a free face of another module, latches there and releases the
//! bonds of the block it was attached by, at one physics step ([`mtran_sim::RolloutOptions::docks`]).
//! The joint angles that put the free block's face on the site are found on a 1 deg grid of
//! the two joints (the face aligned within the connector tolerance, the closest first); the
//! joint path to them by joint-grid A* ([`mtran_rrt::joint_grid`]), every configuration along
//! it checked to keep the moving block out of the other modules' blocks, the ground and the
//! obstacles; the path is followed in physics at a joint speed, the rest of the robot holding
//! its angles ([`mtran_sim::Simulator::follow`]), and the motion counts only if the bond is
//! made and nothing made the rollout invalid (obstacles, tipping, blocks through each other).

mod pivot;
mod report;
mod search;
mod statics;

pub use pivot::{Motion, MotionError, MotionSettings, Pivot, plan_motion, plan_motion_until, plan_pivot_until};
pub use report::{sequence_json, sequence_panels, start_state};
pub use search::{
    Move, ReconfigError, SearchSettings, Sequence, confirm, confirm_prefix, confirm_until, plan_reconfiguration,
    plan_reconfiguration_to, plan_reconfiguration_until,
};
