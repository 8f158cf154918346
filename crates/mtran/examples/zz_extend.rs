// One-off: add the repeat entries to a format-1 model (same computation as build_model).
use mtran::model::*;
use mtran::{Scenario, System};
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let bytes = std::fs::read(&a[1]).unwrap();
    #[derive(serde::Deserialize)]
    struct Old { key: ModelKey, dt: f64, inputs: usize, contexts: Vec<ModelContext>, entries: Vec<Entry>, build_seconds: f64, build_rollouts: usize }
    let (_f, old): (u32, Old) = postcard::from_bytes(&bytes[8..]).unwrap();
    let sys = System::new(Scenario::builtin_default()).unwrap();
    let t0 = std::time::Instant::now();
    let sim = model_simulator(sys.sim.robot(), *sys.sim.config()).unwrap();
    let preps = prep_states(&sim, &sys.inputs, &old.contexts, old.dt).unwrap();
    let pool = rayon::ThreadPoolBuilder::new().build().unwrap();
    let reps = repeats_of(&sim, &sys.inputs, &old.contexts, &preps, old.dt, &pool, &|| {}, None).unwrap();
    let secs = t0.elapsed().as_secs_f64();
    let _ = old.key;
    let m = MotionModel { key: sys.model_key(), dt: old.dt, inputs: old.inputs, contexts: old.contexts, entries: old.entries, repeats: reps,
        build_seconds: old.build_seconds + secs, build_rollouts: old.build_rollouts + old.inputs * SAMPLES * 2 };
    m.write(std::path::Path::new(&a[2])).unwrap();
    eprintln!("repeats in {secs:.0} s; total {:.0} s, {} rollouts", m.build_seconds, m.build_rollouts);
}
