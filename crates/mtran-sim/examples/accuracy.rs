//! Time-step accuracy: the 20 s displacement and heading change of the paper's gaits at the
//! model's step against the fixed reference. Prints its figures for BENCHMARKS.md.
//!
//! `cargo run --release -p mtran-sim --example accuracy [-- STEPS_PER_SECOND [ITERATIONS [PGS_SWEEPS [STABILISATION]]]]`
//! (default: the model, `SimConfig::default()`)
//!
//! The reference is fixed: the model as it was validated before the step was made coarser
//! (1/300 s with one stabilisation sweep, 100 N m/rad motors), run at 1/1200 s. A faster
//! setting must reproduce that motion, not its own at a finer step (without the
//! stabilisation sweep the model does not hold at 1/1200 s; see `SimConfig`).
use mtran_core::prelude::*;
use mtran_sim::{Pose2, RolloutOptions, SimConfig, Simulator};

fn run(cfg: SimConfig, name: &str, reversed: bool) -> (f64, f64, f64, f64) {
    let sim = Simulator::new(Robot::nine_module(), cfg, vec![], None).unwrap();
    let s = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let mut p = CoherentParams::preset(name).unwrap();
    if reversed {
        p = p.reversed();
    }
    let r = sim.rollout(&s, &p, 20.0, &RolloutOptions::default()).unwrap();
    let (a, b) = (r.poses[0], r.final_pose());
    (b.x - a.x, b.y - a.y, mtran_rrt::turn_deg(a.theta_deg, b.theta_deg), r.max_height)
}

fn main() {
    let mut args = std::env::args().skip(1).map(|a| a.parse::<f64>().expect("a number"));
    let mut base = SimConfig::default();
    if let Some(hz) = args.next() {
        base.dt = 1.0 / hz;
    }
    if let Some(it) = args.next() {
        base.solver_iterations = it as usize;
    }
    if let Some(pgs) = args.next() {
        base.pgs_iterations = pgs as usize;
    }
    if let Some(stab) = args.next() {
        base.stabilization_iterations = stab as usize;
    }
    println!(
        "step 1/{:.0} s, {} solver iterations, {} PGS sweeps and {} stabilisation sweeps each, motors {} N m/rad; \
         reference: 1/1200 s, 1 stabilisation sweep, 100 N m/rad",
        1.0 / base.dt,
        base.solver_iterations,
        base.pgs_iterations,
        base.stabilization_iterations,
        base.motor.stiffness
    );
    let fine = SimConfig::reference();
    for name in ["fig5", "fig6", "fig7", "fig8"] {
        for rev in [false, true] {
            let a = run(base, name, rev);
            let b = run(fine, name, rev);
            println!(
                "{name}{}: dx {:+.2} dy {:+.2} turn {:+.1} deg max height {:.2} u | reference: dx {:+.2} dy {:+.2} turn {:+.1} | dx off by {:+.1}%",
                if rev { " reversed" } else { "" },
                a.0,
                a.1,
                a.2,
                a.3,
                b.0,
                b.1,
                b.2,
                100.0 * (a.0 - b.0) / b.0.abs()
            );
        }
    }
}
