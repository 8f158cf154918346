use mtran::model::MotionModel;
use mtran::{Scenario, System};
fn main() {
    let m = MotionModel::builtin().unwrap().unwrap();
    let sys = System::new(Scenario::builtin_default()).unwrap();
    let next = m.contexts_after(&sys.inputs).unwrap();
    for c in 0..m.contexts.len() {
        for same in [true, false] {
            let mut d = Vec::new(); let mut sp = Vec::new(); let mut rel = Vec::new();
            for i in 0..m.inputs {
                if (next[i] == c) != same { continue; }
                let p = m.entry(c, i).prediction().unwrap();
                let dist = p.motion[0].hypot(p.motion[1]);
                d.push(dist); sp.push(p.spread); if dist > 0.5 { rel.push(p.spread / dist); }
            }
            if d.is_empty() { continue; }
            let q = |v: &mut Vec<f64>, f: f64| { v.sort_by(f64::total_cmp); v[((v.len()-1) as f64 * f) as usize] };
            println!("{} same={same}: n {} dist med {:.2} p90 {:.2}; spread med {:.2} p90 {:.2}; rel spread (dist>0.5, n={}) med {:.2}",
                m.contexts[c].name, d.len(), q(&mut d,0.5), q(&mut d,0.9), q(&mut sp,0.5), q(&mut sp,0.9), rel.len(), q(&mut rel, 0.5));
        }
    }
}
