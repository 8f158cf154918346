//! The same state and parameters give a bit-identical rollout on any thread, in any world,
//! whatever ran before; states survive serialisation exactly.

mod common;
use common::*;

fn fingerprint(r: &mtran_sim::Rollout) -> String {
    serde_json::to_string(r).unwrap()
}

#[test]
fn rollouts_are_bit_identical_across_threads_and_history() {
    let s = settled();
    let p = preset("fig6");
    let reference = fingerprint(&sim().rollout(s, &p, 1.0).unwrap());
    // After unrelated rollouts in the same simulator.
    sim().rollout(s, &preset("fig5"), 0.5).unwrap();
    sim().rollout(s, &preset("fig8").reversed(), 0.7).unwrap();
    assert_eq!(fingerprint(&sim().rollout(s, &p, 1.0).unwrap()), reference);
    // On other threads, in their own simulators and in the shared one.
    let handles: Vec<_> = (0..3)
        .map(|i| {
            let s = s.clone();
            std::thread::spawn(move || {
                if i == 0 {
                    fingerprint(&sim().rollout(&s, &p, 1.0).unwrap())
                } else {
                    let own = mtran_sim::Simulator::new(
                        mtran_core::robot::Robot::nine_module(),
                        mtran_sim::SimConfig::default(),
                        vec![],
                        None,
                    )
                    .unwrap();
                    own.rollout(&s, &preset("fig5"), 0.3).unwrap();
                    fingerprint(&own.rollout(&s, &p, 1.0).unwrap())
                }
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
}

#[test]
fn a_state_continues_exactly_after_a_serde_round_trip() {
    let s = settled();
    let first = sim().rollout(s, &preset("fig5"), 0.5).unwrap();
    let json = serde_json::to_string(&first.end).unwrap();
    let back: mtran_sim::SimState = serde_json::from_str(&json).unwrap();
    assert_eq!(back, first.end);
    let a = sim().rollout(&first.end, &preset("fig7"), 0.5).unwrap();
    let b = sim().rollout(&back, &preset("fig7"), 0.5).unwrap();
    assert_eq!(fingerprint(&a), fingerprint(&b));
    // Phases continue across the change of input.
    assert_eq!(a.end.time, first.end.time + 0.5);
    let bytes = bincode::serde::encode_to_vec(&first.end, bincode::config::standard()).unwrap();
    assert!(bytes.len() <= 4096, "state is {} bytes", bytes.len());
    println!("SimState: {} bytes (bincode), {} bytes in memory", bytes.len(), first.end.approx_bytes());
}
