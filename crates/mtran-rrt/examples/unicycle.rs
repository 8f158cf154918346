//! Embedding the planner for a system of your own: a unicycle with nine discrete inputs that
//! must get round a disc. `cargo run -p mtran-rrt --example unicycle`
use mtran_rrt::*;

type State = [f64; 3]; // x, y, heading in degrees

fn main() {
    let bounds = Se2Bounds::new([-2.0, -6.0], [14.0, 6.0], 1.0, 1.0);
    let pose = |s: &State| (s[0], s[1], s[2]);
    let space = Se2Space::new(bounds, pose);
    // Inputs: (speed, turn rate deg/s).
    let inputs: Vec<[f64; 2]> = [0.5, 1.0, 1.5].iter().flat_map(|&v| [-45.0, 0.0, 45.0].map(|w| [v, w])).collect();
    // The propagator: integrate, and the motion is invalid if it enters the disc.
    let propagate = |s: &State, u: &[f64; 2], dt: f64| {
        let (mut x, mut valid) = (*s, true);
        for _ in 0..20 {
            let t = x[2].to_radians();
            x = [x[0] + u[0] * dt / 20.0 * t.cos(), x[1] + u[0] * dt / 20.0 * t.sin(), x[2] + u[1] * dt / 20.0];
            valid &= (x[0] - 5.0).hypot(x[1]) > 1.5;
        }
        Outcome { state: x, valid }
    };
    let region =
        PoseGoal { position: [12.0, 0.0], heading_deg: 0.0, position_tolerance: 0.8, heading_tolerance_deg: 60.0 };
    let goal = Se2Goal::new(region, &bounds, pose);
    // The paper's planner: a goal bias, K random candidates, the nearest one kept. Threads 0
    // is one per core; the tree is the same for any count.
    let settings = PlannerSettings {
        dt: 1.0,
        termination: mtran_rrt::settings::Limits { seed: 42, threads: 0, ..PlannerSettings::paper().termination },
        rrt: mtran_rrt::settings::RrtSettings { candidates: 4, goal_bias: 0.1, ..PlannerSettings::paper().rrt },
        ..PlannerSettings::paper()
    };
    let rrt = Rrt::new(&space, &inputs, &propagate, &goal).settings(settings);
    let (solution, tree) = rrt.solve([0.0, 0.0, 0.0], &Termination::iterations(5000));
    println!("{} after {} iterations, {} vertices", solution.status.name(), solution.iterations, tree.vertices.len());
    for &v in &solution.path {
        let s = tree.vertices[v].state;
        println!(
            "  ({:6.2}, {:6.2}, {:7.1} deg)  input {:?}",
            s[0],
            s[1],
            s[2],
            tree.vertices[v].input.map(|i| inputs[i])
        );
    }
}
