use mtran::model::{MotionModel, model_simulator, prep_states};
use mtran::{Scenario, System};
use rand::{RngExt, SeedableRng};
use rayon::prelude::*;
fn main() {
    let m = MotionModel::builtin().unwrap().unwrap();
    let sys = System::new(Scenario::builtin_default()).unwrap();
    let sim = model_simulator(sys.sim.robot(), *sys.sim.config()).unwrap();
    let preps = prep_states(&sim, &sys.inputs, &m.contexts, 2.0).unwrap();
    let next = m.contexts_after(&sys.inputs).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    let ins: Vec<usize> = (0..40).map(|_| rng.random_range(0..2160)).collect();
    let res: Vec<(f64, f64, f64, f64, f64)> = ins.par_iter().map(|&i| {
        let c = next[i];
        let mut first = Vec::new(); let mut second = Vec::new(); let mut third = Vec::new();
        for s in &preps[c] {
            let a = sim.rollout(s, &sys.inputs[i], 2.0).unwrap();
            let b = sim.rollout(&a.end, &sys.inputs[i], 2.0).unwrap();
            let cc = sim.rollout(&b.end, &sys.inputs[i], 2.0).unwrap();
            let d = |r: &mtran::mtran_sim::Rollout| { let (f, l, t) = r.displacement(); [f, l, t] };
            first.push(d(&a)); second.push(d(&b)); third.push(d(&cc));
        }
        let spread = |v: &Vec<[f64;3]>| { let n = v.len() as f64; let mx = v.iter().map(|m| m[0]).sum::<f64>()/n; let my = v.iter().map(|m| m[1]).sum::<f64>()/n;
            (v.iter().map(|m| (m[0]-mx).hypot(m[1]-my)).fold(0.0, f64::max), mx.hypot(my)) };
        // error predicting the third from the second's mean
        let (s1, d1) = spread(&first); let (s2, d2) = spread(&second);
        let n = 3.0; let mx = second.iter().map(|m| m[0]).sum::<f64>()/n; let my = second.iter().map(|m| m[1]).sum::<f64>()/n;
        let e3 = third.iter().map(|m| (m[0]-mx).hypot(m[1]-my)).sum::<f64>()/n;
        (s1, d1, s2, d2, e3)
    }).collect();
    let mut v: Vec<Vec<f64>> = vec![Vec::new(); 5];
    for r in &res { v[0].push(r.0); v[1].push(r.1); v[2].push(r.2); v[3].push(r.3); v[4].push(r.4); }
    for (k, name) in ["spread first", "dist first", "spread second", "dist second", "err third vs second mean"].iter().enumerate() {
        let mut x = v[k].clone(); x.sort_by(f64::total_cmp);
        println!("{name}: median {:.3} p90 {:.3}", x[x.len()/2], x[(x.len()-1)*9/10]);
    }
}
