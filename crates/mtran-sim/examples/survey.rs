//! Rolls every input of Table I out from the settled flat robot and prints what it does.
//!
//! `cargo run --release -p mtran-sim --example survey -- [SECONDS] > survey.csv`
//!
//! One CSV row per input: its index and parameters, the forward and lateral displacement (u)
//! and heading change (degrees) over SECONDS (default 4), the highest point reached (u), and
//! why the motion was invalid, if it was. Rollouts run in parallel; each row is independent
//! of the thread that computed it.

use mtran_core::prelude::*;
use mtran_sim::*;
use rayon::prelude::*;

fn main() {
    let seconds: f64 = std::env::args().nth(1).map(|s| s.parse().expect("SECONDS must be a number")).unwrap_or(4.0);
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).expect("default model");
    let start = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).expect("settles");
    let set = InputSet::table1();
    let rows: Vec<String> = (0..set.len())
        .into_par_iter()
        .map(|i| {
            let p = set.get(i).expect("index in range");
            let r = sim.rollout(&start, &p, seconds, &RolloutOptions::default()).expect("valid rollout arguments");
            let (f, l, h) = r.displacement();
            let a = p.alpha();
            let b = p.beta();
            let ph = p.phi();
            format!(
                "{i},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.3},{:.3},{:.2},{:.3},{}",
                a[0],
                a[4],
                b[1],
                b[4],
                ph[0],
                ph[1],
                ph[2],
                ph[3],
                ph[4],
                p.omega(),
                b[2],
                b[3],
                a[1],
                f,
                l,
                h,
                r.max_height,
                r.invalid.map(|v| format!("{v:?}")).unwrap_or_default()
            )
        })
        .collect();
    println!(
        "index,alpha1,alpha5,beta2,beta5,phi1,phi2,phi3,phi4,phi5,omega,beta3,beta4,alpha2,forward_u,lateral_u,heading_deg,max_height_u,invalid"
    );
    for r in rows {
        println!("{r}");
    }
}
