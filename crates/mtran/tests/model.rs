//! The shipped motion models and the model planner: the models are those of the built-in
//! robot with Table I and with Table I followed by the evolved set (the shipped scenarios'),
//! their entries re-simulate bit for bit, a model of anything else is refused, and the model
//! planner's paths are physics paths that reach the goal.

use mtran::model::{
    MODEL_FORMAT, ModelError, ModelKey, MotionModel, entry_of, extend_model, model_simulator, prep_states, repeat_of,
};
use mtran::mtran_core::input_set::InputSet;
use mtran::mtran_rrt::{PlannerKind, PlannerStatus};
use mtran::mtran_sim::{SimState, Simulator};
use mtran::{Overrides, Scenario, ScenarioError, Start, System};
use rand::{RngExt, SeedableRng};
use std::path::Path;

fn scenario(name: &str) -> Scenario {
    Scenario::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(format!("{name}.ron"))).unwrap()
}

fn builtin() -> MotionModel {
    MotionModel::builtin().unwrap().expect("the library ships the nine-module robot's model")
}

fn combined() -> MotionModel {
    MotionModel::builtin_table1_evolved().unwrap().expect("the library ships the model of Table I and the evolved set")
}

/// The system of `scenario`, the simulator a model of it is built with, and the start states
/// of each of `m`'s contexts, as the build made them.
fn contexts_of(scenario: Scenario, m: &MotionModel) -> (System, Simulator, Vec<Vec<SimState>>) {
    let system = System::new(scenario).unwrap();
    let sim = model_simulator(system.sim.robot(), *system.sim.config()).unwrap();
    let preps = prep_states(&sim, &system.inputs, &m.situations, m.dt).unwrap();
    (system, sim, preps)
}

#[test]
fn the_shipped_models_are_those_of_the_shipped_scenarios() {
    let m = builtin();
    assert_eq!(m.inputs, 2160);
    // The start and Table I's three stances.
    assert_eq!(m.situations.len(), 4);
    assert_eq!(m.entries.len(), 4 * 2160);
    assert_eq!(m.repeats.len(), 2160);
    assert_eq!(System::new(Scenario::builtin_default()).unwrap().model_key(), m.key);
    let u = combined();
    assert_eq!(u.inputs, InputSet::table1_evolved().len());
    // Every shipped scenario (each `.ron` file of `scenarios/`).
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.unwrap().file_name().into_string().ok())
        .filter_map(|f| f.strip_suffix(".ron").map(str::to_owned))
        .collect();
    names.sort();
    assert!(names.len() >= 8, "the shipped scenarios: {names:?}");
    for name in &names {
        let system = System::new(scenario(name)).unwrap();
        assert_eq!(system.model_key(), u.key, "{name}: obstacles and goals do not enter the key");
    }
}

#[test]
fn the_model_of_table1_and_the_evolved_set_extends_table1s_and_its_new_entries_resimulate_bit_for_bit() {
    let (t, u) = (builtin(), combined());
    let n = t.inputs;
    // Table I's part is the Table I model's, context by context.
    assert_eq!(u.situations, t.situations);
    for c in 0..t.situations.len() {
        assert!((0..n).all(|i| u.entry(c, i) == t.entry(c, i)), "context {c}");
    }
    assert_eq!(&u.repeats[..n], &t.repeats[..]);
    // The evolved inputs' entries are physics from the same start states.
    let (system, sim, preps) = contexts_of(scenario("open_field"), &u);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(19);
    for (c, prep) in preps.iter().enumerate() {
        let i = rng.random_range(n..u.inputs);
        let fresh = entry_of(&sim, prep, &system.inputs[i], u.dt).unwrap();
        assert_eq!(&fresh, u.entry(c, i), "context {} input {i}", u.situations[c].name);
    }
    let i = rng.random_range(n..u.inputs);
    let c = u.situation_after(&system.inputs[i]).unwrap();
    assert_eq!(repeat_of(&sim, &preps[c], &system.inputs[i], u.dt).unwrap(), u.repeats[i], "repeat of input {i}");
    // A base that is not a model of the set's first inputs is refused, and says so.
    let evolved = MotionModel::builtin_evolved().unwrap().unwrap();
    let (robot, physics) = (system.sim.robot(), *system.sim.config());
    let e = extend_model(&evolved, robot, &system.inputs, physics, u.dt, 1, &|_| {}, &|| false).unwrap_err();
    assert!(matches!(e, ModelError::NotAPrefix { inputs: 19, .. }), "{e}");
    let e = extend_model(&t, robot, &system.inputs, physics, 1.0, 1, &|_| {}, &|| false).unwrap_err();
    assert!(e.to_string().contains("is not a model of the first 2160 inputs"), "{e}");
}

#[test]
fn entries_of_the_shipped_model_resimulate_bit_for_bit() {
    let m = builtin();
    let (system, sim, preps) = contexts_of(Scenario::builtin_default(), &m);
    // Two entries from every context, chosen by a fixed seed.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(14);
    for (c, prep) in preps.iter().enumerate() {
        for _ in 0..2 {
            let i = rng.random_range(0..m.inputs);
            let fresh = entry_of(&sim, prep, &system.inputs[i], m.dt).unwrap();
            assert_eq!(&fresh, m.entry(c, i), "context {} input {i}", m.situations[c].name);
        }
    }
    // And two repeat entries (an input held for a second step, from its own stance).
    for _ in 0..2 {
        let i = rng.random_range(0..m.inputs);
        let c = m.situation_after(&system.inputs[i]).unwrap();
        let fresh = repeat_of(&sim, &preps[c], &system.inputs[i], m.dt).unwrap();
        assert_eq!(fresh, m.repeats[i], "repeat of input {i}");
    }
}

#[test]
fn a_steps_height_leaves_out_the_tall_posture_its_start_state_inherited() {
    use mtran::mtran_sim::RolloutOptions;
    let m = builtin();
    let (system, sim, preps) = contexts_of(Scenario::builtin_default(), &m);
    let flat = m.situations.iter().position(|s| s.name == "stance 0/0/0/0").unwrap();
    // The flat stance's third start state is where Table I's inputs 1102 and 1472 left the
    // robot mid-stride: at its first physics step it is 2.64 u high, and within a fraction of
    // a second it lies low again. The step's own height leaves that posture out.
    let r = sim.rollout(&preps[flat][2], &system.inputs[0], m.dt, &RolloutOptions::default()).unwrap();
    assert!(r.max_height > 2.6, "{}", r.max_height);
    assert!(r.gait_height < 1.8, "{}", r.gait_height);
    assert_eq!(m.entry(flat, 0).samples[2].max_height, r.gait_height);
    // So Table I's flat steps, searched under a bar 2.09 u high, are not all refused as they
    // were when every one of them counted that posture: 637 of the 2160 pass under it in the
    // shipped model (build version 3), against none in build version 2's.
    let low = (0..m.inputs).filter(|&i| m.entry(flat, i).prediction().is_some_and(|p| p.max_height < 2.09)).count();
    assert_eq!(low, 637, "flat steps under 2.09 u, of {}", m.inputs);
}

#[test]
fn a_stale_corrupt_or_foreign_model_file_is_refused_with_its_reason() {
    let m = builtin();
    let dir = std::env::temp_dir().join(format!("mtran-model-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("a.mtm");
    m.write(&path).unwrap();
    assert_eq!(MotionModel::read_for(&path, m.key).unwrap(), m);
    let other = ModelKey(m.key.0 ^ 1);
    match MotionModel::read_for(&path, other) {
        Err(e @ ModelError::Stale { .. }) => assert!(e.to_string().contains("stale"), "{e}"),
        r => panic!("{r:?}"),
    }
    let bytes = m.to_bytes();
    for (what, b) in [
        ("garbage", b"not a model at all".to_vec()),
        ("truncated", bytes[..bytes.len() / 2].to_vec()),
        ("empty", Vec::new()),
    ] {
        std::fs::write(&path, &b).unwrap();
        assert!(matches!(MotionModel::read(&path), Err(ModelError::Format { .. })), "{what}");
    }
    // A file of another format version says which.
    let mut newer = bytes.clone();
    newer[8..12].copy_from_slice(&(MODEL_FORMAT + 1).to_le_bytes());
    std::fs::write(&path, &newer).unwrap();
    let e = MotionModel::read(&path).unwrap_err().to_string();
    assert!(e.contains(&format!("format version {}", MODEL_FORMAT + 1)), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_changed_byte_anywhere_in_a_model_file_is_refused_not_decoded() {
    // The evolved set's model is small enough to change every byte of it, one at a time.
    let m = MotionModel::builtin_evolved().unwrap().expect("the shipped evolved model");
    let bytes = m.to_bytes();
    assert_eq!(MotionModel::from_bytes(&bytes, Path::new("m")).unwrap(), m);
    let step = (bytes.len() / 4000).max(1);
    let mut tried = 0;
    for i in (0..bytes.len()).step_by(step).chain(0..32) {
        let mut b = bytes.clone();
        b[i] ^= 0x10;
        match MotionModel::from_bytes(&b, Path::new("m")) {
            Err(ModelError::Format { why, .. }) => {
                assert!(!why.is_empty());
                tried += 1;
            }
            r => panic!("byte {i} changed: {:?}", r.map(|m| m.key)),
        }
    }
    assert!(tried >= 4000, "{tried} bytes changed");
    let e = MotionModel::from_bytes(
        &{
            let mut b = bytes.clone();
            b[40] ^= 1;
            b
        },
        Path::new("m"),
    )
    .unwrap_err();
    assert!(e.to_string().contains("checksum"), "{e}");
}

/// A CRC-32 of everything a model holds but its key, its build time and its samples' heights
/// (what build version 2 measured differently), and the length of what it hashed.
fn digest_without_heights(m: &MotionModel) -> (u32, usize) {
    let strip = |es: &[mtran::model::Entry]| {
        es.iter()
            .map(|e| {
                let samples: Vec<([f64; 3], bool)> = e.samples.iter().map(|s| (s.motion, s.valid)).collect();
                (samples, e.rects.clone(), e.corners.clone())
            })
            .collect::<Vec<_>>()
    };
    let b =
        postcard::to_allocvec(&(m.dt, m.inputs, &m.situations, strip(&m.entries), strip(&m.repeats), m.build_rollouts))
            .unwrap();
    (crc32fast::hash(&b), b.len())
}

#[test]
fn the_shipped_models_were_rebuilt_with_gait_heights_and_nothing_else_changed() {
    // Digests of the build-version-2 files (whose samples' heights held the start posture),
    // computed on those files: the rebuild re-simulated every motion, validity and swept
    // rectangle bit for bit; only the heights are new.
    let version2 = [
        ("nine_module_table1", 0x454bafe9u32, 2_570_682usize),
        ("nine_module_evolved", 0x1ad4f4a3, 22_888),
        ("nine_module_table1_evolved", 0x14b53498, 2_593_292),
        ("caterpillar3_learned", 0x3cbfbd46, 11_610),
        ("caterpillar5_learned", 0x31a057aa, 15_418),
        ("caterpillar9_learned", 0xe7d7b532, 12_402),
        ("folded3_learned", 0x4d8fdfc8, 10_650),
        ("folded5_learned", 0x3cd6a825, 7_794),
        ("mini_walker_learned", 0x7b49f3ef, 13_363),
    ];
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for (name, crc, len) in version2 {
        let m = MotionModel::read(&data.join(format!("{name}.mtm"))).unwrap();
        assert_eq!(digest_without_heights(&m), (crc, len), "model {name} ({})", m.key);
        assert!(m.entries.iter().chain(&m.repeats).all(|e| e.corners.len() == e.rects.len()));
    }
}

#[test]
fn the_corner_rectangles_hold_every_block_as_it_is_turned_and_are_narrower_than_centres_grown() {
    use mtran::mtran_sim::{Frame, RolloutOptions, block_shape};
    let m = builtin();
    let (system, sim, preps) = contexts_of(Scenario::builtin_default(), &m);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
    for (c, prep) in preps.iter().enumerate() {
        let i = rng.random_range(0..m.inputs);
        let entry = m.entry(c, i);
        for state in prep {
            let r = sim.rollout(state, &system.inputs[i], m.dt, &RolloutOptions::default()).unwrap();
            assert_eq!(r.frames.len(), entry.corners.len());
            let p0 = r.poses[0];
            for (f, k) in r.frames.iter().zip(&entry.corners) {
                for b in &f.blocks {
                    for p in block_shape(-0.5).into_iter().chain(block_shape(0.5)) {
                        let w = Frame::place(b, p);
                        let [u, v] = p0.to_local(w.x, w.y);
                        let inside = u >= k[0] as f64 - 1e-4 && u <= k[1] as f64 + 1e-4;
                        assert!(inside && v >= k[2] as f64 - 1e-4 && v <= k[3] as f64 + 1e-4, "({u}, {v}) {k:?}");
                    }
                }
            }
        }
    }
    // The settled robot is 3 u across (three blocks side by side, square to its frame): its
    // corners say so, where the centres grown by half a block's diagonal say 3.41 u.
    let start = m.entry(0, 0);
    let (k, r) = (start.corners[0], start.rects[0]);
    let across = (k[3] - k[2]) as f64;
    assert!((across - 3.0).abs() < 0.02, "{across}");
    assert!((r[3] - r[2]) as f64 + 2.0 * mtran::model::BLOCK_RADIUS > 3.4);
}

#[test]
fn another_physics_or_dt_needs_another_model_and_says_so() {
    let mut s = scenario("fig11_obstacle_front");
    s.physics.friction = 0.8;
    let system = System::new(s.clone()).unwrap();
    assert_ne!(system.model_key(), builtin().key);
    let dir = std::env::temp_dir().join(format!("mtran-models-missing-{}", std::process::id()));
    let overrides = Overrides { model_dir: Some(dir), ..Default::default() };
    let start = system.start(Start::Scenario).unwrap();
    match system.run(start, &overrides, &mut |_| {}) {
        Err(ScenarioError::Model(ModelError::Missing(k))) => assert_eq!(k, system.model_key()),
        Err(e) => panic!("{e}"),
        Ok(_) => panic!("planned without a model"),
    }
    s.physics.friction = 1.0;
    s.planner.dt = 1.0;
    assert_ne!(System::new(s).unwrap().model_key(), builtin().key);
}

#[test]
fn a_scenario_without_a_planner_kind_gets_the_model_planner_and_rrt_stays_selectable() {
    assert_eq!(scenario("fig11_obstacle_front").planner.kind, PlannerKind::Model);
    let text = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/open_field.ron"))
        .unwrap()
        .replace("planner: (seed: 1)", "planner: (kind: Rrt, seed: 1, candidates: 6, connect: 0)");
    let s = Scenario::from_ron(&text, "rrt.ron").unwrap();
    assert_eq!(s.planner.kind, PlannerKind::Rrt);
    let system = System::new(s).unwrap();
    let run = system.run(
        system.start(Start::Scenario).unwrap(),
        &Overrides::default().with("max_iterations", 1).unwrap(),
        &mut |_| {},
    );
    let run = run.unwrap();
    assert!(run.data.counts.is_empty() && run.data.searches.is_empty(), "the RRT has no model searches");
    assert_eq!(run.solution.rollouts, 6, "one RRT iteration rolls out K = 6 candidates");
}

#[test]
fn the_seed_moves_the_model_planners_start_within_half_a_unit_and_ten_degrees() {
    let system = System::new(scenario("open_field")).unwrap();
    let mut poses = Vec::new();
    for seed in 1..=10 {
        let settings = mtran::mtran_rrt::PlannerSettings {
            termination: mtran_rrt::settings::Limits { seed, ..system.scenario.planner.termination },
            ..system.scenario.planner
        };
        let (x, y, t) = system.start_pose(&settings);
        assert!(x.hypot(y) <= 0.5 && t.abs() <= 10.0, "seed {seed}: {x} {y} {t}");
        assert_eq!(system.start_pose(&settings), (x, y, t), "seeded");
        poses.push((x, y, t));
        let rrt = mtran::mtran_rrt::PlannerSettings { kind: PlannerKind::Rrt, ..settings };
        assert_eq!(system.start_pose(&rrt), (0.0, 0.0, 0.0), "the RRT's seed already matters");
    }
    poses.dedup();
    assert_eq!(poses.len(), 10);
}

#[test]
fn the_model_planner_walks_round_the_wall_of_fig11_in_physics() {
    let system = System::new(scenario("fig11_obstacle_front")).unwrap();
    let settings = system.settings(&Overrides::default()).unwrap();
    let start = system.start(Start::Seeded(&settings)).unwrap();
    let run = system.run(start.clone(), &Overrides::default(), &mut |_| {}).unwrap();
    let steps = run.path_inputs().len();
    println!("{steps} steps, {} rollouts, {:?}", run.solution.rollouts, run.data.counts);
    assert_eq!(run.solution.status, PlannerStatus::Exact);
    assert!(run.solved(), "the replay reaches the goal touching nothing: {:?}", run.replay);
    assert!(run.solution.rollouts <= 3 * steps, "at most three rollouts per path step");
    // The replay re-simulates the path bit for bit: it ends where planning ended.
    let end = run.data.vertices[*run.solution.path.last().unwrap()].state.pose;
    assert_eq!(run.replay.final_pose, [end.x, end.y, end.theta_deg]);
    // The path goes round the wall (|y| > 5 + half the robot's width where it passes x = 9).
    let passes =
        run.replay.steps.iter().flat_map(|r| r.poses.iter()).any(|p| (p.x - 9.0).abs() < 1.0 && p.y.abs() > 5.0);
    assert!(passes, "passes the wall at its end");
}

#[test]
fn searches_that_run_out_short_of_the_goal_are_followed_by_waypoints_round_the_wall() {
    // A search budget far too small to find the way round fig11's wall from the start (weight
    // 4 finds it in about 10,000 expansions): going to the nearest state found leads
    // nowhere, so the planner heads for waypoints along the grid's way and gets there. With
    // Table I only, whose steps are short (the evolved ones get round within this budget),
    // and weight 4 (the default 8 is greedy enough to get round within it as well).
    let mut s = scenario("fig11_obstacle_front");
    s.inputs = Some(mtran::scenario::InputSource::Builtin("table1".into()));
    s.planner.model.max_expansions = 1500;
    s.planner.model.weight = 4.0;
    // Progress is what this test is about, not a busy machine's wall time.
    s.planner.model.stuck_seconds = 3600.0;
    let system = System::new(s).unwrap();
    let start = system.start(Start::Scenario).unwrap();
    let run = system.run(start, &Overrides::default(), &mut |_| {}).unwrap();
    let m = |name: &str| run.data.count(name).expect("a model planner count");
    println!("{} steps, {:?}", run.path_inputs().len(), run.data.counts);
    assert!(m("waypoints") >= 1, "{:?}", run.data.counts);
    assert!(run.solved(), "the replay reaches the goal touching nothing: {:?}", run.replay);
    assert!(m("expansions") < 1500 * m("searches") + 1500, "every search kept to its budget: {:?}", run.data.counts);
    // The searches that reached a waypoint are recorded (the first for each waypoint, and
    // the repairs on the way to it), and tree.svg draws each waypoint once.
    let mut reached: Vec<[f64; 2]> =
        run.data.searches.iter().filter(|e| e.reached).filter_map(|e| e.waypoint).collect();
    reached.dedup();
    assert_eq!(reached.len(), m("waypoints"));
    let svg = run.tree_svg(&system);
    let group = svg.split("<g id=\"waypoints\">").nth(1).expect("a waypoints group");
    let rings = group.split("</g>").next().unwrap().matches("<circle").count();
    assert_eq!(rings, m("waypoints"), "one ring per waypoint");
}
