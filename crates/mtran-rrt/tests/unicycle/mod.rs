//! A unicycle among disc obstacles: a cheap analytic system for the planner tests.
#![allow(dead_code)]

use mtran_rrt::*;

/// `(x, y, theta_deg)`.
pub type State = [f64; 3];
/// `(speed, turn rate in deg/s)`.
pub type Input = [f64; 2];

/// Disc obstacles `(x, y, r)`.
pub const DISCS: [[f64; 3]; 3] = [[5.0, 0.0, 1.5], [9.0, 3.0, 1.2], [9.0, -3.0, 1.2]];
/// The bounds.
pub const BOUNDS: Se2Bounds = Se2Bounds::new([-2.0, -6.0], [14.0, 6.0], 1.0, 1.0);

/// Nine inputs: three speeds times three turn rates.
pub fn inputs() -> Vec<Input> {
    let mut v = Vec::new();
    for s in [0.5, 1.0, 1.5] {
        for w in [-45.0, 0.0, 45.0] {
            v.push([s, w]);
        }
    }
    v
}

/// Integrates exactly in small steps, checking discs and bounds.
pub fn propagate(s: &State, u: &Input, dt: f64) -> Outcome<State> {
    let n = 20;
    let h = dt / n as f64;
    let mut x = *s;
    let mut valid = true;
    for _ in 0..n {
        let t = x[2].to_radians();
        x = [x[0] + u[0] * h * t.cos(), x[1] + u[0] * h * t.sin(), x[2] + u[1] * h];
        if x[2] > 180.0 {
            x[2] -= 360.0;
        }
        if x[2] <= -180.0 {
            x[2] += 360.0;
        }
        if hits(&x) {
            valid = false;
        }
    }
    Outcome { state: x, valid }
}

/// Whether a state is inside a disc or out of bounds.
pub fn hits(x: &State) -> bool {
    let out = x[0] < BOUNDS.min[0] || x[0] > BOUNDS.max[0] || x[1] < BOUNDS.min[1] || x[1] > BOUNDS.max[1];
    out || DISCS.iter().any(|d| (x[0] - d[0]).hypot(x[1] - d[1]) < d[2])
}

/// The goal region.
pub fn goal() -> PoseGoal {
    PoseGoal { position: [12.0, 0.0], heading_deg: 0.0, position_tolerance: 0.8, heading_tolerance_deg: 60.0 }
}

/// Plans with `seed` and `threads` for at most `iterations`.
pub fn plan(seed: u64, threads: usize, term: &Termination) -> (Solution, PlannerData<State>) {
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(BOUNDS, pose);
    let g = goal();
    let goal = Se2Goal::new(g, &BOUNDS, pose);
    let inputs = inputs();
    let validity = |s: &State| !hits(s);
    let settings = PlannerSettings {
        dt: 1.0,
        termination: mtran_rrt::settings::Limits { seed, threads, ..PlannerSettings::paper().termination },
        rrt: mtran_rrt::settings::RrtSettings { candidates: 4, goal_bias: 0.1, ..PlannerSettings::paper().rrt },
        ..PlannerSettings::paper()
    };
    let rrt = Rrt::new(&space, &inputs, &propagate, &goal).validity(&validity).settings(settings);
    rrt.solve([0.0, 0.0, 0.0], term)
}
