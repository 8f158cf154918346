//! `replay.glb`: read back with the `gltf` crate's importer (which validates the file), it
//! holds one node per rigid body plus the scene, one animation as long as the path, and at
//! sampled times the bodies where the simulator puts them.

use mtran::glb::RECORD_RATE_HZ;
use mtran::mtran_sim::{BodyPose, RolloutOptions};
use mtran::{Overrides, Scenario, Start, System};
use std::path::Path;

/// A body's animation: translations and rotations at the sample times.
type Track = (Vec<[f32; 3]>, Vec<[f32; 4]>);

fn scenario(name: &str) -> Scenario {
    Scenario::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(format!("{name}.ron"))).unwrap()
}

/// A node's transform as a packed pose in the physics' frame (Z up): undoes the file's Y up.
fn node_pose(t: [f32; 3], r: [f32; 4]) -> BodyPose {
    [t[0], -t[2], t[1], r[0], -r[2], r[1], r[3]]
}

fn assert_close(a: &BodyPose, b: &BodyPose, what: &str) {
    let dt = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
    // q and -q are the same turn.
    let dot: f32 = (3..7).map(|k| a[k] * b[k]).sum();
    assert!(dt < 1e-5, "{what}: translation differs by {dt} m: {a:?} vs {b:?}");
    assert!(1.0 - dot.abs() < 1e-5, "{what}: rotation differs: {a:?} vs {b:?}");
}

#[test]
fn replay_glb_holds_the_bodies_the_scene_and_the_replayed_motion() {
    // fig12: the model planner, three physics steps, so the path is a few steps long.
    let system = System::new(scenario("fig12_under_obstacle")).unwrap();
    let settings = system.settings(&Overrides::default()).unwrap();
    let start = system.start(Start::Seeded(&settings)).unwrap();
    let overrides = Overrides::default().with("max_iterations", 3).unwrap();
    let run = system.run(start.clone(), &overrides, &mut |_| {}).unwrap();
    let inputs = run.path_inputs();
    assert!(!inputs.is_empty(), "three steps of the model planner make a path");

    let dir = std::env::temp_dir().join(format!("mtran-glb-test-{}", std::process::id()));
    run.write(&system, &dir).unwrap();
    let bytes = std::fs::read(dir.join("replay.glb")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    let (doc, buffers) = crate::glb::read_glb(&bytes).expect("a valid glTF binary");

    // Nodes: the nine-module robot's rigid bodies (bonded block groups and nine links), then
    // the ground, fig12's bar and the start and goal markers.
    let bodies = system.sim.robot().bodies().len();
    let obstacles = system.scenario.obstacles.len();
    assert_eq!(obstacles, 1, "fig12 has one obstacle, the bar");
    assert_eq!(bodies, 19, "the nine-module robot: 10 bonded block groups and 9 links");
    assert_eq!(doc.nodes().count(), bodies + 1 + obstacles + 2);
    let names: Vec<String> = doc.nodes().map(|n| n.name().unwrap_or("").to_string()).collect();
    assert_eq!(&names[bodies..], ["ground", "obstacle 1", "start", "goal"]);
    for (n, info) in doc.nodes().zip(system.sim.robot().bodies()) {
        assert_eq!(n.name(), Some(info.name.as_str()));
        let mesh = n.mesh().expect("every body has a mesh");
        // One primitive per block, or the link's connector.
        assert_eq!(mesh.primitives().count(), info.blocks.len().max(1), "{}", info.name);
    }
    // The bar where the scenario puts it: its box in the file's frame (Y up, metres) spans
    // the obstacle's extents, the height along +Y.
    let bar = doc.nodes().nth(bodies + 1).unwrap();
    let (t, _, _) = bar.transform().decomposed();
    let bb = bar.mesh().unwrap().primitives().next().unwrap().bounding_box();
    let o = &system.scenario.obstacles[0];
    let u = mtran::mtran_core::units::U as f32;
    let want_lo = [o.center[0] - o.size[0] / 2.0, o.center[2] - o.size[2] / 2.0, -(o.center[1] + o.size[1] / 2.0)];
    let want_hi = [o.center[0] + o.size[0] / 2.0, o.center[2] + o.size[2] / 2.0, -(o.center[1] - o.size[1] / 2.0)];
    for k in 0..3 {
        assert!((t[k] + bb.min[k] - want_lo[k] as f32 * u).abs() < 1e-5, "bar min {k}: {:?} {:?}", bb, t);
        assert!((t[k] + bb.max[k] - want_hi[k] as f32 * u).abs() < 1e-5, "bar max {k}: {:?} {:?}", bb, t);
    }
    // The robot rests on the ground (Y = 0 is the ground's top) at the start: its lowest
    // block corner is within a few mm of it.
    let lowest = doc
        .nodes()
        .take(bodies)
        .filter_map(|n| {
            let (t, r, _) = n.transform().decomposed();
            let q = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r[3], r[0], r[1], r[2]));
            let bb = n.mesh()?.primitives().map(|p| p.bounding_box()).next()?;
            let corners = (0..8).map(move |c| {
                let p = nalgebra::Vector3::new(
                    if c & 1 == 0 { bb.min[0] } else { bb.max[0] },
                    if c & 2 == 0 { bb.min[1] } else { bb.max[1] },
                    if c & 4 == 0 { bb.min[2] } else { bb.max[2] },
                );
                (q * p).y + t[1]
            });
            corners.reduce(f32::min)
        })
        .fold(f32::INFINITY, f32::min);
    assert!(lowest.abs() < 0.005, "lowest point {lowest} m off the ground");
    // Every block is coloured by its module: 9 block colours (and 9 link shades).
    let block_colours: std::collections::HashSet<String> = doc
        .nodes()
        .take(bodies)
        .flat_map(|n| {
            n.mesh()
                .unwrap()
                .primitives()
                .map(|p| format!("{:?}", p.material().pbr_metallic_roughness().base_color_factor()))
                .collect::<Vec<_>>()
        })
        .collect();
    assert_eq!(block_colours.len(), 18);

    // One animation, a translation and a rotation channel per body, as long as the path.
    assert_eq!(doc.animations().count(), 1);
    let anim = doc.animations().next().unwrap();
    assert_eq!(anim.channels().count(), 2 * bodies);
    let dt = system.scenario.planner.dt;
    let mut times = Vec::new();
    let mut tracks: Vec<Track> = vec![(Vec::new(), Vec::new()); bodies];
    for ch in anim.channels() {
        let reader = ch.reader(|b| Some(buffers[b.index()].as_slice()));
        times = reader.read_inputs().unwrap().collect();
        let node = ch.target().node().index();
        match reader.read_outputs().unwrap() {
            gltf::animation::util::ReadOutputs::Translations(t) => tracks[node].0 = t.collect(),
            gltf::animation::util::ReadOutputs::Rotations(r) => tracks[node].1 = r.into_f32().collect(),
            _ => panic!("only translations and rotations"),
        }
    }
    let duration = *times.last().unwrap() as f64;
    assert!((duration - inputs.len() as f64 * dt).abs() < 1e-4, "{duration} s for {} steps", inputs.len());
    let per_step = (dt * RECORD_RATE_HZ).round() as usize;
    assert_eq!(times.len(), inputs.len() * per_step + 1, "30 samples per second");

    // At step boundaries and mid-step, the node transforms are the simulator's body poses:
    // an independent rollout of the path, cut at the sampled time.
    let sim = &system.sim;
    let mut state = start.state.clone();
    for (k, &i) in inputs.iter().enumerate() {
        for frac in [0.0, 0.5] {
            let sample = k * per_step + (frac * per_step as f64) as usize;
            let t = times[sample] as f64;
            assert!((t - (k as f64 + frac) * dt).abs() < 1e-4);
            let poses = if frac == 0.0 {
                sim.body_poses_of(&state).unwrap()
            } else {
                let r = sim.rollout(&state, &system.inputs[i], frac * dt, &RolloutOptions::default()).unwrap();
                sim.body_poses_of(&r.end).unwrap()
            };
            for (b, pose) in poses.iter().enumerate() {
                let got = node_pose(tracks[b].0[sample], tracks[b].1[sample]);
                assert_close(&got, pose, &format!("body {b} at {t} s"));
            }
        }
        state = sim.rollout(&state, &system.inputs[i], dt, &RolloutOptions::default()).unwrap().end;
    }
    let last = sim.body_poses_of(&state).unwrap();
    for (b, pose) in last.iter().enumerate() {
        let got = node_pose(*tracks[b].0.last().unwrap(), *tracks[b].1.last().unwrap());
        assert_close(&got, pose, &format!("body {b} at the end"));
    }
}

#[test]
fn simulate_writes_the_gait_as_an_animated_glb() {
    let path = std::env::temp_dir().join(format!("mtran-fig7-{}.glb", std::process::id()));
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_simulate"))
        .args(["--preset", "fig7", "--seconds", "2", "--json", "--glb", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    let _ = std::fs::remove_file(&path);
    let (doc, buffers) = crate::glb::read_glb(&bytes).expect("a valid glTF binary");
    // The 19 bodies and the ground; no obstacles or markers without a scenario.
    assert_eq!(doc.nodes().count(), 19 + 1);
    let anim = doc.animations().next().expect("one animation");
    let mut times = Vec::new();
    let mut reference = Vec::new();
    for ch in anim.channels() {
        let reader = ch.reader(|b| Some(buffers[b.index()].as_slice()));
        times = reader.read_inputs().unwrap().collect();
        if ch.target().node().name() == Some("M1.link") {
            if let Some(gltf::animation::util::ReadOutputs::Translations(t)) = reader.read_outputs() {
                reference = t.collect();
            }
        }
    }
    assert_eq!(times.len(), 61, "2 s at 30 Hz and the start");
    assert!((times[60] - 2.0).abs() < 1e-5);
    // The file's motion is the one simulate reports: Module 1's link (the reference body)
    // moves as far across the ground as the printed forward and lateral displacement.
    let (a, b) = (reference[0], reference[60]);
    let moved = ((b[0] - a[0]) as f64).hypot((b[2] - a[2]) as f64) / mtran::mtran_core::units::U;
    let said = v["forward_u"].as_f64().unwrap().hypot(v["lateral_u"].as_f64().unwrap());
    assert!((moved - said).abs() < 1e-4, "the file moves {moved} u, simulate says {said} u");
    assert!(said > 0.05, "fig7 moves in 2 s: {said} u");
}
