//! Temporary probe.
use mtran_core::prelude::*;
use mtran_sim::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut cfg = SimConfig::default();
    if args.len() > 1 { cfg.motor.max_torque = args[1].parse().unwrap(); }
    if args.len() > 2 { cfg.motor.stiffness = args[2].parse().unwrap(); }
    if args.len() > 3 { cfg.motor.damping = args[3].parse().unwrap(); }
    if let Ok(v) = std::env::var("FRICTION") { cfg.friction = v.parse().unwrap(); }
    if let Ok(v) = std::env::var("DT") { cfg.dt = 1.0 / v.parse::<f64>().unwrap(); }
    if let Ok(v) = std::env::var("ITERS") { cfg.solver_iterations = v.parse().unwrap(); }
    let sim = Simulator::new(Robot::nine_module(), cfg, vec![], None).unwrap();
    let s = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0).unwrap();
    let names = sim.robot().actuator_names();
    let stance = CoherentParams::new([0.0;6], [0.0,10.0,20.0,40.0,-90.0,90.0], [90.0,-90.0,90.0,90.0,-90.0], 180.0).unwrap();
    let r = sim.rollout(&s, &stance, 2.0).unwrap();
    println!("stance: height {:.2}", r.max_height);
    let f = r.frames.last().unwrap();
    for (i, b) in f.blocks.iter().enumerate() { print!("{i}:({:.2},{:.2},{:.2}) ", b[0], b[1], b[2]); }
    println!();
    let f = &s;
    println!("settled root {:?}", f.root_pose);
    let j = r.joints.last().unwrap();
    for (n, a) in names.iter().zip(j) { print!("{n}:{a:.1} "); }
    println!();
    let p = CoherentParams::preset("fig5").unwrap();
    let r = sim.rollout(&s, &p, 2.0).unwrap();
    for (t, j) in r.times.iter().zip(&r.joints).step_by(4) {
        print!("t={t:.2} ");
        for (n, a) in names.iter().zip(j).take(4) { print!("{n}:{a:.1} "); }
        println!();
    }
    for name in std::env::var("GAITS").unwrap_or("fig5,fig6,fig7,fig8".into()).split(",") {
        for rev in [false, true] {
            let mut p = CoherentParams::preset(name).unwrap();
            if rev { p = p.reversed(); }
            let r = sim.rollout(&s, &p, 20.0).unwrap();
            let f = r.final_pose();
            println!("{name} rev={rev}: {:.2} {:.2} {:.1} h={:.2} inv={:?}", f.x, f.y, f.theta_deg, r.max_height, r.invalid);
        }
    }
}
