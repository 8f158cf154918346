//! The label of a node for the RRT's input model (its [`mtran_rrt::InputContext`]): what about
//! a node changes how the inputs act from it.

use crate::system::{Node, System};
use mtran_rrt::InputContext;
use mtran_sim::Obstacle;

/// How far beyond a block's edge an overhead obstacle counts as near for the input model, u:
/// about the longest step of the input set (2 s of the fastest gait).
pub const OVERHEAD_STEP_MARGIN: f64 = 1.0;

/// The label of a node for the input model: the stance in force
/// ([`mtran_core::stance::Stance::key`] of the parameters the node was reached with), since an
/// input moves the robot very differently from the flat and the legged stance (the first
/// seconds of a change of stance go into the change); and whether a block of the robot is
/// within a step ([`OVERHEAD_STEP_MARGIN`]) of an overhead obstacle's footprint, since there
/// the inputs that lift the robot high fail and the model learns which pass.
///
/// The blocks are placed round Module 1 as they lie in the start node ([`System::block_offsets`]),
/// turned with the node's heading: the posture changes little within a stance, and this keeps
/// the label free of a physics query.
pub struct StanceLabel<'a> {
    overhead: Vec<&'a Obstacle>,
    blocks: Vec<[f64; 2]>,
}

/// Mixed into the stance key of a node near an overhead obstacle.
const NEAR_OVERHEAD: u64 = 0x9e37_79b9_7f4a_7c15;

impl<'a> StanceLabel<'a> {
    /// The context of `system`'s scenario, with the robot's blocks as they lie in `start`.
    pub fn new(system: &'a System, start: &Node) -> Self {
        let overhead = system.overhead_obstacles();
        let blocks = if overhead.is_empty() { Vec::new() } else { system.block_offsets(start) };
        Self { overhead, blocks }
    }

    /// Whether a block of the robot at `node`'s pose is within a step of an overhead
    /// obstacle's footprint.
    pub fn near_overhead(&self, node: &Node) -> bool {
        let margin = OVERHEAD_STEP_MARGIN + std::f64::consts::FRAC_1_SQRT_2;
        self.blocks.iter().any(|&b| {
            let [x, y] = node.pose.to_world(b);
            self.overhead.iter().any(|o| o.footprint_distance(x, y) <= margin)
        })
    }
}

impl InputContext<Node> for StanceLabel<'_> {
    fn context(&self, node: &Node) -> u64 {
        let stance = node.state.params.stance().key();
        if self.near_overhead(node) { stance ^ NEAR_OVERHEAD } else { stance }
    }
}
