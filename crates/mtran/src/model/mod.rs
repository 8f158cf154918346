//! The motion model of a robot and its input set: what one planning step (an input held for
//! `dt`) does, learned from physics rollouts, for each input and each *situation* the step
//! starts in.
//!
//! A step holds one input for `dt` (2 s) while the oscillator network re-synchronises within
//! a fraction of a second, so what the step does depends mostly on the input and on the stance
//! the robot starts from (the first seconds of a change of stance go into the change). The
//! model's situations are therefore the settled start ([`START_SITUATION`]) and one per
//! stance of the input set ([`mtran_core::stance::Stance::key`]): the stance of the input
//! that led to the state (the model planner's [`mtran_rrt::model::MotionModel`] situations).
//! Each entry (situation, input) holds [`SAMPLES`] physics samples, each rolled out from a
//! different start state of that situation (a different earlier history), so the entry
//! carries the step's motion in the robot's frame *with its spread*, the swept footprint of
//! all blocks, the highest point and how often the step was valid. Besides, each input has a
//! *repeat* entry ([`MotionModel::repeats`]): its step when the previous step held the same
//! input, which the stance alone predicts poorly and the previous input well. `BENCHMARKS.md` reports
//! how well this predicts physics, and why the previous input is not part of the situation.
//!
//! Where things are: `build.rs` (building a model by rollouts, in parallel), `file.rs` (the
//! versioned file, keyed by [`ModelKey`]), `planning.rs` (the model as the planner of
//! [`mtran_rrt::model`] reads it, the physics as its executor, the scenario as its world),
//! this file (the model and its predictions).

mod build;
mod file;
mod planning;

pub use build::{
    BuildProgress, build_model, entry_of, extend_model, histories, model_simulator, prep_states, repeat_of, repeats_of,
};
pub use file::{MODEL_FORMAT, ModelError};
pub use mtran_rrt::model::{ModelStats, Prediction, Rect};
pub use mtran_rrt::{Explored, wrap_deg};
pub use planning::{MtranModelPlanner, StanceModel, box_world, centre_world};

use mtran_core::params::CoherentParams;
use mtran_core::robot::Robot;
use mtran_sim::{Rollout, SimConfig};
use serde::{Deserialize, Serialize};
use std::collections::HashSet;

/// Physics samples per (context, input) entry: each from a different start state of the
/// context.
pub const SAMPLES: usize = 3;

/// The context index of the settled start (before any input of the set has acted).
pub const START_SITUATION: usize = 0;

/// The fixed seed of the random histories a model is built from (recorded in every file).
pub const PREP_SEED: u64 = 0x6d74_7261_6e30;

/// Half the diagonal of a block seen from above, u: a block's centre lies at least this far
/// inside the footprint of anything it touches.
pub const BLOCK_RADIUS: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// What a model is a model of: the hash of the robot description, the input set (each input
/// as enumerated), the physics settings, `dt`, the physics engine and its version
/// ([`mtran_sim::PHYSICS_ENGINE`]) and the way models are built (file format,
/// [`BUILD_VERSION`], samples, seed). A model is only ever used for the key it was built for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ModelKey(pub u64);

impl std::fmt::Display for ModelKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:016x}", self.0)
    }
}

/// The version of the way models are built (the histories, the samples, what a sample
/// records): part of every [`ModelKey`], raised whenever the build changes what it measures.
/// 3: a sample's height leaves out the start posture it inherited ([`Sample::max_height`]).
pub const BUILD_VERSION: u32 = 3;

#[derive(Serialize)]
struct KeyMaterial<'a> {
    format: u32,
    build: u32,
    engine: &'a str,
    robot: &'a mtran_core::robot::RobotDescription,
    inputs: &'a [CoherentParams],
    physics: &'a SimConfig,
    dt: f64,
    settle: f64,
    samples: usize,
    seed: u64,
}

impl ModelKey {
    /// The key of a model of `robot` with `inputs` under `physics`, steps of `dt` seconds.
    pub fn of(robot: &Robot, inputs: &[CoherentParams], physics: &SimConfig, dt: f64) -> Self {
        let material = KeyMaterial {
            format: MODEL_FORMAT,
            build: BUILD_VERSION,
            engine: mtran_sim::PHYSICS_ENGINE,
            robot: robot.description(),
            inputs,
            physics,
            dt,
            settle: crate::system::SETTLE_SECONDS,
            samples: SAMPLES,
            seed: PREP_SEED,
        };
        Self::hash(&material)
    }

    fn hash(material: &impl Serialize) -> Self {
        use std::hash::Hasher;
        let bytes = postcard::to_allocvec(material).expect("plain data serialises");
        let mut h = fnv::FnvHasher::default();
        h.write(&bytes);
        ModelKey(h.finish())
    }
}

/// One physics sample of a step.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sample {
    /// Motion of Module 1 in the robot's frame at the step's start: forward (u), left (u),
    /// turn (degrees, in `[-180, 180)`).
    pub motion: [f64; 3],
    /// Highest point of the robot above the ground during the step, u, the posture the step
    /// started in left out where that was higher than anything the step itself reaches later
    /// ([`mtran_sim::Rollout::gait_height`]): a context's start state may be one another
    /// input left mid-stride with its legs raised, which says nothing of how high this
    /// input's step goes from the posture the robot is in (under a bar, a low one).
    pub max_height: f64,
    /// Whether the step was valid (did not tip over or blow up; the model is built on open
    /// ground).
    pub valid: bool,
}

/// What the model knows of one input from one context.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// The physics samples, one per start state of the context (more once planning has
    /// taught the model, [`MotionModel::learn`]).
    pub samples: Vec<Sample>,
    /// The swept footprint of the block centres: per snapshot of the step (start, quarter
    /// points, end), the rectangle holding every block centre of every valid sample, in the
    /// robot's frame at the step's start. Grown by [`BLOCK_RADIUS`] it holds the blocks
    /// whichever way they are turned (the problem generator's footprint).
    pub rects: Vec<Rect>,
    /// The swept footprint of the blocks themselves: per snapshot, the rectangle holding
    /// every corner of every block's bounding cube (seen from above) of every valid sample,
    /// in the same frame. It holds the blocks as they were turned (the planner's footprint).
    pub corners: Vec<Rect>,
}

impl Entry {
    /// The prediction; `None` if no sample was valid.
    pub fn prediction(&self) -> Option<Prediction> {
        let valid: Vec<&Sample> = self.samples.iter().filter(|s| s.valid).collect();
        if valid.is_empty() {
            return None;
        }
        let n = valid.len() as f64;
        let (fx, fy) =
            (valid.iter().map(|s| s.motion[0]).sum::<f64>() / n, valid.iter().map(|s| s.motion[1]).sum::<f64>() / n);
        // Mean turn about the first sample's, so that +179 and -179 average to 180, not 0.
        let t0 = valid[0].motion[2];
        let dt = valid.iter().map(|s| wrap_deg(s.motion[2] - t0)).sum::<f64>() / n;
        let turn = wrap_deg(t0 + dt);
        let spread = valid.iter().map(|s| (s.motion[0] - fx).hypot(s.motion[1] - fy)).fold(0.0, f64::max);
        let turn_spread = valid.iter().map(|s| wrap_deg(s.motion[2] - turn).abs()).fold(0.0, f64::max);
        Some(Prediction {
            motion: [fx, fy, turn],
            spread,
            turn_spread,
            max_height: valid.iter().map(|s| s.max_height).fold(f64::MIN, f64::max),
            valid_fraction: n / self.samples.len() as f64,
        })
    }

    /// Adds a physics sample (a rollout of this entry's input from a state of this entry's
    /// context) to the entry: its motion, height and validity, and its blocks to the swept
    /// footprint.
    pub fn add(&mut self, rollout: &Rollout) {
        let (sample, rects) = sample_of(rollout);
        self.samples.push(sample);
        if let Some(r) = rects {
            merge_rects(&mut self.rects, &r.centres);
            merge_rects(&mut self.corners, &r.corners);
        }
    }
}

/// A valid sample's per-snapshot rectangles (see [`Entry::rects`] and [`Entry::corners`]).
pub(crate) struct SampleRects {
    pub(crate) centres: Vec<Rect>,
    pub(crate) corners: Vec<Rect>,
}

/// The corners of a block's bounding cube in its own frame, u.
const CUBE_CORNERS: [[f64; 3]; 8] = {
    let h = 0.5;
    [[-h, -h, -h], [h, -h, -h], [-h, h, -h], [h, h, -h], [-h, -h, h], [h, -h, h], [-h, h, h], [h, h, h]]
};

/// A rectangle that holds nothing yet.
const EMPTY_RECT: Rect = [f32::INFINITY, f32::NEG_INFINITY, f32::INFINITY, f32::NEG_INFINITY];

/// `rect` grown to hold `(u, v)`.
fn hold(rect: Rect, [u, v]: [f64; 2]) -> Rect {
    let (u, v) = (u as f32, v as f32);
    [rect[0].min(u), rect[1].max(u), rect[2].min(v), rect[3].max(v)]
}

/// The sample a rollout makes, and its per-snapshot rectangles when it was valid.
pub(crate) fn sample_of(r: &Rollout) -> (Sample, Option<SampleRects>) {
    let (fwd, left, turn) = r.displacement();
    let sample = Sample { motion: [fwd, left, turn], max_height: r.gait_height, valid: r.is_valid() };
    if !r.is_valid() {
        return (sample, None);
    }
    let p0 = r.poses[0];
    let (mut centres, mut corners) = (Vec::with_capacity(r.frames.len()), Vec::with_capacity(r.frames.len()));
    for f in &r.frames {
        let (mut centre, mut corner) = (EMPTY_RECT, EMPTY_RECT);
        for b in &f.blocks {
            centre = hold(centre, p0.to_local(b[0], b[1]));
            for c in CUBE_CORNERS {
                let w = mtran_sim::Frame::place(b, c);
                corner = hold(corner, p0.to_local(w.x, w.y));
            }
        }
        centres.push(centre);
        corners.push(corner);
    }
    (sample, Some(SampleRects { centres, corners }))
}

/// Grows `into` to hold `more` (snapshot by snapshot).
pub(crate) fn merge_rects(into: &mut Vec<Rect>, more: &[Rect]) {
    if into.is_empty() {
        into.extend_from_slice(more);
        return;
    }
    for (a, b) in into.iter_mut().zip(more) {
        *a = [a[0].min(b[0]), a[1].max(b[1]), a[2].min(b[2]), a[3].max(b[3])];
    }
}

/// A context of the model: the settled start, or a stance of the input set.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Situation {
    /// `start`, or the stance's `beta1..4` (for example `stance 0/10/20/40`).
    pub name: String,
    /// The stance's [`mtran_core::stance::Stance::key`] (`None` for the start).
    pub stance_key: Option<u64>,
    /// How each sample's start state was made: for the start, the heading (degrees) it was
    /// settled at; for a stance, the two inputs (indices into the set) run one after the
    /// other, `dt` each, from the start settled at heading 0.
    pub histories: Vec<Vec<f64>>,
}

/// The motion model of a robot and its input set (see the [module docs](self)). Load the
/// built-in one or a file with [`MotionModel::read`], build one with [`build_model`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MotionModel {
    /// What it models.
    pub key: ModelKey,
    /// The step duration, s.
    pub dt: f64,
    /// The number of inputs in the set.
    pub inputs: usize,
    /// The situations: [`START_SITUATION`] first, then the stances in the order the set first
    /// uses them.
    pub situations: Vec<Situation>,
    /// The entries, context-major: entry `(c, i)` is at `c * inputs + i`.
    pub entries: Vec<Entry>,
    /// Per input, its repeat entry: the input's second step when it is held for two steps
    /// in a row from a start state of its own stance, the gait in its steady state (see
    /// [`repeat_of`]). A held gait is far better predicted than a step after another input
    /// (`BENCHMARKS.md`), so the previous input is part of the context when it is the same.
    pub repeats: Vec<Entry>,
    /// How long the build took, s (for the record).
    pub build_seconds: f64,
    /// Rollouts the build made.
    pub build_rollouts: usize,
}

impl MotionModel {
    /// The entry of input `input` from context `context`.
    pub fn entry(&self, context: usize, input: usize) -> &Entry {
        &self.entries[context * self.inputs + input]
    }

    /// The context a state is in after `input` acted: its stance's context.
    pub fn situation_after(&self, input: &CoherentParams) -> Option<usize> {
        let key = input.stance().key();
        self.situations.iter().position(|c| c.stance_key == Some(key))
    }

    /// For each input of `inputs`, the context it leads to.
    pub fn situations_after(&self, inputs: &[CoherentParams]) -> Option<Vec<usize>> {
        inputs.iter().map(|p| self.situation_after(p)).collect()
    }

    /// Teaches the model a step seen in physics: `rollout` of input `input` from a state of
    /// `context` becomes one more sample of that entry (of the repeat entry if `repeat`: the
    /// previous step held the same input).
    pub fn learn(&mut self, context: usize, input: usize, repeat: bool, rollout: &Rollout) {
        let n = self.inputs;
        if repeat {
            self.repeats[input].add(rollout);
        } else {
            self.entries[context * n + input].add(rollout);
        }
    }

    /// The stances of `inputs` as model contexts (after [`START_SITUATION`]), in the order of
    /// first use: `(name, key, one input of that stance)`.
    pub fn stances_of(inputs: &[CoherentParams]) -> Vec<(String, u64)> {
        let mut seen = HashSet::new();
        let mut out = Vec::new();
        for p in inputs {
            let st = p.stance();
            if seen.insert(st.key()) {
                out.push((st.name(), st.key()));
            }
        }
        out
    }
}
