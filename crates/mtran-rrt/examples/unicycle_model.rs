//! The model planner for a system of your own: a unicycle with nine discrete inputs gets
//! round a wall to a goal pose. Its motion model is learned from the unicycle's own
//! executions in open ground; its execution is noisy (the wheels slip now and then, by a
//! seeded amount), so the executed steps drift from the plan and the planner repairs; and a
//! patch of rough ground that the planner's world does not show refuses the steps that touch
//! it, which the planner discards and bans. `cargo run -p mtran-rrt --example unicycle_model`
//! (also run by `cargo test`: `tests/unicycle_model.rs`).

use mtran_rrt::model::{
    BoxObstacle, BoxWorld, Execution, Follows, ModelPlanner, MotionModel, Prediction, Rect, StepExecutor, Verdict,
};
use mtran_rrt::{Events, Planned, Planner, PlannerSettings, Pose2, PoseGoal, Termination, turn_deg};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A unicycle's state: its pose.
pub type State = Pose2;

/// The unicycle: inputs `(speed, turn rate in deg/s)`, a wall the planner knows of, a rough
/// patch it does not, and the seed of its wheel slip.
pub struct Unicycle {
    /// The inputs.
    pub inputs: Vec<[f64; 2]>,
    /// What the planner sees: the bounds, the wall, the unicycle's radius.
    pub world: BoxWorld,
    /// Ground that refuses a step crossing it, unknown to the planner.
    pub rough: Option<BoxObstacle>,
    /// The seed of the slip.
    pub seed: u64,
    /// Whether the wheels spin without moving it (nothing the model was learned from).
    pub stalled: bool,
    /// An input that topples the unicycle once it is past `x` = this input's second field
    /// (`(input, x)`): unfit, as a robot that tips over, which the model learns.
    pub topples: Option<(usize, f64)>,
    /// How far the slip may turn it off its input's turn rate either way, deg/s.
    pub turn_slip: f64,
}

/// One execution as the model learns it: the pose at the start, at the quarter points and
/// at the end, and whether it stayed fit (did not topple).
pub struct Trace(pub Vec<Pose2>, pub bool);

impl Unicycle {
    /// The unicycle of the example.
    pub fn new(seed: u64) -> Self {
        let inputs = [0.5, 1.0, 1.5].iter().flat_map(|&v| [-45.0, 0.0, 45.0].map(|w| [v, w])).collect();
        let wall = BoxObstacle { center: [5.0, 0.0], size: [1.0, 6.0], yaw_deg: 0.0, underside: 0.0 };
        let world = BoxWorld { min: [-2.0, -8.0], max: [14.0, 8.0], obstacles: vec![wall], body_radius: 0.3 };
        let rough = Some(BoxObstacle { center: [3.0, -2.8], size: [1.0, 1.0], yaw_deg: 0.0, underside: 0.0 });
        Self { inputs, world, rough, seed, stalled: false, topples: None, turn_slip: 4.0 }
    }

    /// The slip of a step from `from` with `input`: a factor on the speed and a turn rate
    /// added (deg/s), drawn from the seed, the pose and the input, so that executing the same
    /// step again gives the same motion.
    fn slip(&self, from: &State, input: usize) -> (f64, f64) {
        let bits = from.x.to_bits() ^ from.y.to_bits().rotate_left(21) ^ from.theta_deg.to_bits().rotate_left(42);
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed ^ bits ^ (input as u64).wrapping_mul(0x9e37_79b9_7f4a_7c15));
        let factor = if rng.random::<f64>() < 0.2 { 0.5 } else { 1.0 + 0.1 * (rng.random::<f64>() - 0.5) };
        (factor, 2.0 * self.turn_slip * (rng.random::<f64>() - 0.5))
    }

    fn touches(&self, o: &BoxObstacle, p: &Pose2) -> bool {
        o.footprint_distance(p.x, p.y) <= self.world.body_radius
    }
}

impl StepExecutor<State> for Unicycle {
    type Observation = Trace;

    fn execute(&self, from: &State, input: usize, duration: f64, stop: &dyn Fn() -> bool) -> Execution<State, Trace> {
        let [v, w] = self.inputs[input];
        let (factor, drift) = self.slip(from, input);
        let factor = if self.stalled { 0.0 } else { factor };
        let (mut p, mut trace, mut verdict) = (*from, vec![*from], Verdict::Valid);
        for k in 1..=20 {
            if stop() {
                return Execution::Stopped;
            }
            let h = duration / 20.0;
            p = p.apply([v * factor * h, 0.0, (w + drift) * h]);
            if self.world.obstacles.iter().any(|o| self.touches(o, &p)) {
                verdict = Verdict::Blocked("touched the wall".into());
            } else if self.rough.iter().any(|o| self.touches(o, &p)) {
                verdict = Verdict::Blocked("stuck in rough ground".into());
            } else if !self.world.inside(p.x, p.y, 0.0) {
                verdict = Verdict::Blocked("left the bounds".into());
            }
            if k % 5 == 0 {
                trace.push(p);
            }
        }
        let fit = self.topples.is_none_or(|(i, x)| i != input || from.x < x);
        if !fit {
            verdict = Verdict::Unfit("toppled".into());
        }
        Execution::Done { state: p, observation: Trace(trace, fit), verdict }
    }

    fn pose(&self, state: &State) -> Pose2 {
        *state
    }
}

/// A motion model of one situation: per input, the motions seen (in the frame of each
/// step's start) and the rectangle each quarter of the steps swept.
pub struct Learned {
    dt: f64,
    motions: Vec<Vec<[f64; 3]>>,
    /// Per input, how many of its executions toppled.
    unfit: Vec<usize>,
    swept: Vec<Vec<Rect>>,
}

impl Learned {
    /// Learns each input from `samples` executions of the unicycle in open ground (no wall,
    /// no rough patch), from start poses of its own.
    pub fn from_rollouts(unicycle: &Unicycle, samples: usize, dt: f64) -> Self {
        let open = Unicycle {
            inputs: unicycle.inputs.clone(),
            world: BoxWorld { obstacles: Vec::new(), ..unicycle.world.clone() },
            rough: None,
            seed: unicycle.seed,
            stalled: false,
            topples: None,
            turn_slip: unicycle.turn_slip,
        };
        let n = unicycle.inputs.len();
        let mut model = Learned { dt, motions: vec![Vec::new(); n], unfit: vec![0; n], swept: vec![Vec::new(); n] };
        for input in 0..n {
            for k in 0..samples {
                let start = Pose2::new(k as f64 * 0.37, 0.0, k as f64 * 17.0);
                if let Execution::Done { observation, .. } = open.execute(&start, input, dt, &|| false) {
                    model.learn(0, input, Follows::Other, &observation);
                }
            }
        }
        model
    }
}

impl MotionModel for Learned {
    type Observation = Trace;

    fn inputs(&self) -> usize {
        self.motions.len()
    }
    fn situations(&self) -> usize {
        1
    }
    fn situation_after(&self, _input: usize) -> usize {
        0
    }
    fn step_duration(&self) -> f64 {
        self.dt
    }
    fn predict(&self, _situation: usize, input: usize, _follows: Follows) -> Option<Prediction> {
        let ms = &self.motions[input];
        let n = ms.len() as f64;
        if ms.is_empty() {
            return None;
        }
        let mean = [0, 1, 2].map(|k| ms.iter().map(|m| m[k]).sum::<f64>() / n);
        let spread = ms.iter().map(|m| (m[0] - mean[0]).hypot(m[1] - mean[1])).fold(0.0, f64::max);
        let turn_spread = ms.iter().map(|m| (m[2] - mean[2]).abs()).fold(0.0, f64::max);
        let valid_fraction = n / (n + self.unfit[input] as f64);
        Some(Prediction { motion: mean, spread, turn_spread, max_height: 0.0, valid_fraction })
    }
    fn swept(&self, _situation: usize, input: usize, _follows: Follows) -> &[Rect] {
        &self.swept[input]
    }
    fn learn(&mut self, _situation: usize, input: usize, _follows: Follows, trace: &Trace) {
        if !trace.1 {
            self.unfit[input] += 1;
            return;
        }
        let (start, end) = (trace.0[0], *trace.0.last().expect("a trace has its start"));
        let mut motion = start.motion_to(end);
        motion[2] = turn_deg(start.theta_deg, end.theta_deg);
        self.motions[input].push(motion);
        let rects: Vec<Rect> = trace
            .0
            .iter()
            .map(|p| {
                let [u, v] = start.to_local(p.x, p.y).map(|c| c as f32);
                [u, u, v, v]
            })
            .collect();
        let into = &mut self.swept[input];
        if into.is_empty() {
            *into = rects;
        } else {
            for (a, b) in into.iter_mut().zip(&rects) {
                *a = [a[0].min(b[0]), a[1].max(b[1]), a[2].min(b[2]), a[3].max(b[3])];
            }
        }
    }
}

/// Plans the example with `seed`: the unicycle from `(0, 0)` heading east to `(12, 0)`
/// heading east, round the wall at `x = 5`.
pub fn plan(seed: u64) -> (Unicycle, Planned<State>) {
    plan_with(Unicycle::new(seed), PlannerSettings::default())
}

/// The model planner of the example for `unicycle`, its motion model learned from the same
/// unicycle moving freely in open ground (its inputs, seed and slip; no wall, no rough
/// patch, wheels that grip), with `settings` (their `dt`, `margin` and `max_iterations` set
/// here).
pub fn planner(unicycle: &Unicycle, settings: PlannerSettings) -> ModelPlanner<'_, State, Unicycle, Learned> {
    planner_through(unicycle, unicycle, settings)
}

/// [`planner`], its steps executed by `executor` (the unicycle itself, or something that
/// watches it).
pub fn planner_through<'a, E: StepExecutor<State, Observation = Trace>>(
    executor: &'a E,
    unicycle: &Unicycle,
    settings: PlannerSettings,
) -> ModelPlanner<'a, State, E, Learned> {
    let model = Learned::from_rollouts(unicycle, 3, 2.0);
    let goal =
        PoseGoal { position: [12.0, 0.0], heading_deg: 0.0, position_tolerance: 1.0, heading_tolerance_deg: 30.0 };
    let settings = PlannerSettings {
        dt: 2.0,
        termination: mtran_rrt::settings::Limits { max_iterations: 200, ..settings.termination },
        model: mtran_rrt::settings::ModelSettings { margin: 0.2, ..settings.model },
        ..settings
    };
    ModelPlanner::new(executor, model, unicycle.world.clone(), goal, settings)
}

/// Plans `unicycle` as [`plan`] does, with the [`planner`] of `settings`.
pub fn plan_with(unicycle: Unicycle, settings: PlannerSettings) -> (Unicycle, Planned<State>) {
    let planned = planner(&unicycle, settings).solve(
        Pose2::new(0.0, 0.0, 0.0),
        &Termination::iterations(200),
        &mut Events::progress(&mut |_| {}),
    );
    (unicycle, planned)
}

#[allow(dead_code)]
fn main() {
    let (unicycle, Planned { solution, data }) = plan(7);
    println!(
        "{} after {} executions ({} discarded): {:?}",
        solution.status.name(),
        solution.rollouts,
        solution.trapped,
        data.counts
    );
    for &v in &solution.path {
        let s = data.vertices[v].state;
        let input = data.vertices[v].input.map(|i| unicycle.inputs[i]);
        println!("  ({:6.2}, {:6.2}, {:7.1} deg)  input {input:?}", s.x, s.y, s.theta_deg);
    }
}
