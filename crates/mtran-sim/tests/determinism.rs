//! The same state and parameters give a bit-identical rollout on any thread, in any world,
//! whatever ran before; states survive serialisation exactly.

use crate::common::*;
use mtran_sim::{Pose2, Rollout, RolloutOptions, SimError};

fn fingerprint(r: &mtran_sim::Rollout) -> String {
    serde_json::to_string(r).unwrap()
}

#[test]
fn rollouts_are_bit_identical_across_threads_and_history() {
    let s = settled();
    let p = preset("fig6");
    let reference = fingerprint(&sim().rollout(s, &p, 1.0, &RolloutOptions::default()).unwrap());
    // After unrelated rollouts in the same simulator.
    sim().rollout(s, &preset("fig5"), 0.5, &RolloutOptions::default()).unwrap();
    sim().rollout(s, &preset("fig8").reversed(), 0.7, &RolloutOptions::default()).unwrap();
    assert_eq!(fingerprint(&sim().rollout(s, &p, 1.0, &RolloutOptions::default()).unwrap()), reference);
    // On other threads, in their own simulators and in the shared one.
    let handles: Vec<_> = (0..3)
        .map(|i| {
            let s = s.clone();
            std::thread::spawn(move || {
                if i == 0 {
                    fingerprint(&sim().rollout(&s, &p, 1.0, &RolloutOptions::default()).unwrap())
                } else {
                    let own = mtran_sim::Simulator::new(
                        mtran_core::robot::Robot::nine_module(),
                        mtran_sim::SimConfig::default(),
                        vec![],
                        None,
                    )
                    .unwrap();
                    own.rollout(&s, &preset("fig5"), 0.3, &RolloutOptions::default()).unwrap();
                    fingerprint(&own.rollout(&s, &p, 1.0, &RolloutOptions::default()).unwrap())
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
    let first = sim().rollout(s, &preset("fig5"), 0.5, &RolloutOptions::default()).unwrap();
    let json = serde_json::to_string(&first.end).unwrap();
    let back: mtran_sim::SimState = serde_json::from_str(&json).unwrap();
    assert_eq!(back, first.end);
    let a = sim().rollout(&first.end, &preset("fig7"), 0.5, &RolloutOptions::default()).unwrap();
    let b = sim().rollout(&back, &preset("fig7"), 0.5, &RolloutOptions::default()).unwrap();
    assert_eq!(fingerprint(&a), fingerprint(&b));
    // Phases continue across the change of input.
    assert_eq!(a.end.time, first.end.time + 0.5);
    let bytes = bincode::serde::encode_to_vec(&first.end, bincode::config::standard()).unwrap();
    assert!(bytes.len() <= 4096, "state is {} bytes", bytes.len());
    println!("SimState: {} bytes (bincode), {} bytes in memory", bytes.len(), first.end.approx_bytes());
}

#[test]
fn the_rollout_options_change_nothing_but_what_they_add() {
    let s = settled();
    let p = preset("fig6");
    let plain = sim().rollout(s, &p, 0.5, &RolloutOptions::default()).unwrap();
    assert!(plain.bodies.is_empty());
    // Recording fills the bodies (the start, then every 1/30 s of 1/150 s steps) and
    // nothing else; a stop that never fires changes nothing.
    let never = || false;
    let recorded = sim().rollout(s, &p, 0.5, &RolloutOptions::until(&never).recording(30.0)).unwrap();
    assert_eq!(recorded.bodies.len(), 16);
    assert_eq!(recorded.bodies[0].poses, sim().body_poses_of(s).unwrap());
    assert_eq!(recorded.bodies.last().unwrap().time, recorded.end.time);
    assert_eq!(Rollout { bodies: Vec::new(), ..recorded }, plain);
    let until = sim().rollout(s, &p, 0.5, &RolloutOptions::until(&never)).unwrap();
    assert_eq!(fingerprint(&until), fingerprint(&plain));
    // A stop asked before every step: the rollout gives up at the third.
    let asked = std::cell::Cell::new(0);
    let third = || {
        asked.set(asked.get() + 1);
        asked.get() == 3
    };
    let stopped = sim().rollout(s, &p, 0.5, &RolloutOptions::until(&third));
    assert!(matches!(stopped, Err(SimError::Cancelled)), "{stopped:?}");
    assert_eq!(asked.get(), 3);
    let stopped = sim().settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, Some(&|| true));
    assert!(matches!(stopped, Err(SimError::Cancelled)));
    // A bad rate is refused before anything runs.
    for hz in [0.0, -1.0, f64::NAN] {
        let r = sim().rollout(s, &p, 0.5, &RolloutOptions::default().recording(hz));
        assert!(matches!(r, Err(SimError::BadRate(_))), "{hz}: {r:?}");
    }
}

#[test]
fn the_physics_engine_named_in_model_keys_is_the_one_cargo_lock_pins() {
    // A motion model's key names the engine (mtran_sim::PHYSICS_ENGINE); when Cargo.lock moves
    // rapier3d or parry3d, this fails until the name (and with it every model's key) follows.
    let lock = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../Cargo.lock")).unwrap();
    let version = |name: &str| {
        let at =
            lock.find(&format!("name = \"{name}\"\nversion = \"")).unwrap_or_else(|| panic!("{name} in Cargo.lock"));
        let rest = &lock[at..];
        let v = rest.split("version = \"").nth(1).unwrap();
        v[..v.find('"').unwrap()].to_string()
    };
    let pinned = format!("rapier3d {}, parry3d {}", version("rapier3d"), version("parry3d"));
    assert_eq!(mtran_sim::PHYSICS_ENGINE, pinned);
}
