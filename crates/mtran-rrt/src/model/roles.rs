//! The roles a user implements for the model planner: the [`MotionModel`] it searches on and
//! teaches, and the [`StepExecutor`] that carries a step out (physics, a real robot, another
//! simulator). The world it checks footprints against is a [`crate::model::BoxWorld`].

use crate::se2::Pose2;

/// What a motion model predicts of one step: the mean of its samples and how far they spread.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// Mean motion `[forward, left, turn]` in the frame of the step's start (turn in degrees).
    pub motion: [f64; 3],
    /// Largest distance of a sample's end position from the mean.
    pub spread: f64,
    /// Largest heading difference of a sample from the mean, degrees.
    pub turn_spread: f64,
    /// Highest point of the robot during any sample (for passing under overhead obstacles).
    pub max_height: f64,
    /// Valid samples over all samples.
    pub valid_fraction: f64,
}

/// A rectangle in the frame of a step's start: `[min forward, max forward, min left, max
/// left]` of the robot's bodies (their centres, or their full extent where the world's body
/// radius is 0) at one snapshot of the step.
pub type Rect = [f32; 4];

/// Which prediction of an input a step uses: the input was just held (the same input as the
/// step before, a gait in its steady state) or it follows something else.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Follows {
    /// The step after another input (or the first step): predicted per situation.
    Other,
    /// The same input held again: its repeat prediction.
    Itself,
}

/// A motion model: for each *situation* (what a step's outcome depends on besides its input:
/// for M-TRAN the settled start or the stance the robot stands in; later also a structure)
/// and each input, what one step does, with its spread and its swept footprint; it learns
/// from the steps the planner executes.
///
/// Situation 0 is the start's. Inputs are indices `0..inputs()`.
pub trait MotionModel {
    /// What an executed step gives the model to learn from (for M-TRAN: the physics rollout).
    type Observation;
    /// The number of inputs.
    fn inputs(&self) -> usize;
    /// The number of situations.
    fn situations(&self) -> usize;
    /// The situation a state is in after `input` acted (for M-TRAN: its stance's).
    fn situation_after(&self, input: usize) -> usize;
    /// How long one step takes (the cost of a step).
    fn step_duration(&self) -> f64;
    /// The prediction of `input` from `situation`; `None` if no sample was valid. With
    /// [`Follows::Itself`] the situation is the input's own and the repeat prediction is meant.
    fn predict(&self, situation: usize, input: usize, follows: Follows) -> Option<Prediction>;
    /// The swept footprint of the same step: per snapshot (the start first), the rectangle
    /// holding the bodies of every valid sample: their centres, grown by the body radius of
    /// the [`crate::model::BoxWorld`] for their extent, or their extent with a radius of 0.
    fn swept(&self, situation: usize, input: usize, follows: Follows) -> &[Rect];
    /// Learns an executed step: `observation` of `input` from `situation`.
    fn learn(&mut self, situation: usize, input: usize, follows: Follows, observation: &Self::Observation);
}

/// How an executed step ended; a refusal says why, in words (`touched obstacle 2`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// The step is acceptable: it joins the path.
    Valid,
    /// It touched an obstacle or left the bounds: where it started from, that input is not
    /// tried again.
    Blocked(String),
    /// It failed by itself (the robot tipped over, the physics blew up): a property of the
    /// input from there, which the model learns.
    Unfit(String),
}

/// What executing a step gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Execution<S, O> {
    /// The step ran to its end.
    Done {
        /// The state it ended in.
        state: S,
        /// What the model learns from it.
        observation: O,
        /// Whether it is acceptable.
        verdict: Verdict,
    },
    /// It could not be carried out (the propagator failed, for the reason given): treated as
    /// [`Verdict::Blocked`], with nothing to learn.
    Failed(String),
    /// The stop condition ended it (time limit, cancel): nothing happened.
    Stopped,
}

/// Carries out one step (OMPL's `StatePropagator`, with what a motion model learns from):
/// the model planner executes every step of its plan through it, and only executed steps
/// join its path.
pub trait StepExecutor<S> {
    /// What an execution gives the model to learn from.
    type Observation;
    /// Holds `input` for `duration` from `from`; stops at the first moment `stop()` is true.
    fn execute(
        &self,
        from: &S,
        input: usize,
        duration: f64,
        stop: &dyn Fn() -> bool,
    ) -> Execution<S, Self::Observation>;
    /// The planar pose of a state.
    fn pose(&self, state: &S) -> Pose2;
}
