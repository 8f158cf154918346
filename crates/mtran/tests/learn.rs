//! `learn`, small: a structure's stance and one behaviour, written as an input set of the
//! robot with its motion model; the same seed gives the same set whatever the threads, and a
//! second run resumes from the first one's saved steps instead of searching again.

use mtran::learn::{Behaviour, LearnSettings, learn, learn_task, learn_tasks};
use mtran::model::MotionModel;
use mtran::mtran_core::input_set::InputSet;
use mtran::mtran_core::robot::Robot;
use std::path::PathBuf;

fn small(threads: usize) -> LearnSettings {
    LearnSettings {
        stances: 1,
        stance_values: vec![0.0],
        behaviours: vec![Behaviour::Forward],
        starts: 1,
        check_starts: 1,
        generations: 2,
        popsize: 6,
        candidates: 3,
        tip_seconds: 4.0,
        threads,
        ..LearnSettings::default()
    }
}

fn dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("mtran-learn-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

#[test]
fn a_small_learn_writes_a_set_of_the_robot_with_its_model_and_resumes() {
    let robot = Robot::builtin("caterpillar3").unwrap();
    let (a, b) = (dir("a"), dir("b"));
    let first = learn(robot.clone(), &small(2), &a, &|_| {}, &|| false).unwrap();
    assert_eq!(first.stances.len(), 1);
    assert_eq!(first.stances[0].offsets, vec![0.0]);
    assert_eq!(first.inputs.len() + first.left_out.len(), 1);
    assert!(first.rollouts > first.model_rollouts && first.model_rollouts > 0);
    // The set is the robot's, and its model is keyed by robot, set, physics and dt.
    let set = InputSet::load_for(a.join("caterpillar3_learned.ron"), &robot.space(), "caterpillar3").unwrap();
    assert_eq!(set.len(), first.inputs.len());
    for (k, i) in first.inputs.iter().enumerate() {
        assert_eq!(set.get(k).unwrap(), i.params);
        assert_eq!(set.names_of(k).unwrap().last().unwrap(), &i.name);
        // What it did from a start state the search never saw is what it is kept for.
        assert!(i.per_step >= LearnSettings::default().min_motion, "{i:?}");
        assert!(i.per_step_fine >= 0.75 * i.per_step, "{i:?}");
    }
    let model = MotionModel::read(&a.join("caterpillar3_learned.mtm")).unwrap();
    assert_eq!(model.inputs, set.len());
    // The searches by name, as they are spread over other machines: found saved, and an
    // unknown one named with the known ones.
    assert_eq!(learn_tasks(&robot, &small(2), &a).unwrap(), ["flat-forward"]);
    assert!(learn_task(&robot, &small(2), &a, "flat-forward", &|| false).unwrap());
    let e = learn_task(&robot, &small(2), &a, "flat-hop", &|| false).unwrap_err().to_string();
    assert!(e.contains("no search `flat-hop`") && e.contains("flat-forward"), "{e}");
    // One thread: the same set, bit for bit.
    let second = learn(robot.clone(), &small(1), &b, &|_| {}, &|| false).unwrap();
    let text = |d: &PathBuf| std::fs::read_to_string(d.join("caterpillar3_learned.ron")).unwrap();
    assert_eq!(text(&a), text(&b));
    assert_eq!(first.inputs, second.inputs);
    // A rerun resumes: the saved stance and search are reused (same report, no new search).
    assert!(first.resumed.is_empty());
    let again = learn(robot.clone(), &small(2), &a, &|_| {}, &|| false).unwrap();
    assert_eq!(again.inputs, first.inputs);
    // The resumed inputs keep the robot's stance groups (a saved input once came back with
    // every offset group as its stance, and its model's contexts split by the yaw offset).
    for (x, y) in again.inputs.iter().zip(&first.inputs) {
        assert_eq!(x.params.stance(), y.params.stance());
    }
    let model = |d: &PathBuf| {
        let m = MotionModel::read(&d.join("caterpillar3_learned.mtm")).unwrap();
        MotionModel { build_seconds: 0.0, ..m }
    };
    assert_eq!(model(&a), model(&b), "the resumed run's model is the fresh run's but for its build time");
    assert_eq!(again.fingerprint, first.fingerprint);
    assert_eq!(again.resumed, vec!["stances".to_string(), "flat-forward".to_string()]);
    // A run that adds a behaviour reuses what it shares with the run before, bit for bit,
    // and searches only the new one.
    let more = LearnSettings { behaviours: vec![Behaviour::Forward, Behaviour::TurnLeft], ..small(2) };
    let wider = learn(robot.clone(), &more, &a, &|_| {}, &|| false).unwrap();
    assert_eq!(wider.fingerprint, first.fingerprint);
    assert_eq!(wider.resumed, vec!["stances".to_string(), "flat-forward".to_string()]);
    let forward = |r: &mtran::learn::LearnReport| r.inputs.iter().find(|i| i.name == "flat forward").cloned();
    assert_eq!(forward(&wider), forward(&first));
    assert!(wider.inputs.len() + wider.left_out.len() == 2, "{:?} {:?}", wider.inputs, wider.left_out);
    // Other settings are another fingerprint: nothing is reused.
    let other = learn(robot, &LearnSettings { seed: 2, ..small(2) }, &a, &|_| {}, &|| false).unwrap();
    assert!(other.resumed.is_empty() && other.fingerprint != first.fingerprint);
    let _ = std::fs::remove_dir_all(&a);
    let _ = std::fs::remove_dir_all(&b);
}

#[test]
fn a_stopped_learn_says_so_and_keeps_nothing_half_done() {
    let robot = Robot::builtin("caterpillar3").unwrap();
    let d = dir("stop");
    let e = learn(robot, &small(1), &d, &|_| {}, &|| true).unwrap_err();
    assert!(e.to_string().contains("stopped"), "{e}");
    assert!(!d.join("caterpillar3_learned.ron").exists());
    let bad = LearnSettings { generations: 0, ..small(1) };
    assert!(learn(Robot::builtin("caterpillar3").unwrap(), &bad, &d, &|_| {}, &|| false).is_err());
    let _ = std::fs::remove_dir_all(&d);
}

#[test]
fn the_veers_and_low_crawls_are_searched_in_the_flat_stance_only_and_bad_behaviours_or_aims_are_refused() {
    let robot = Robot::builtin("caterpillar3").unwrap();
    let d = dir("veer");
    let settings = LearnSettings {
        stances: 2,
        stance_values: vec![-30.0, 0.0],
        behaviours: vec![
            Behaviour::Forward,
            Behaviour::VeerLeft,
            Behaviour::VeerRight,
            Behaviour::LowSidewaysLeft,
            Behaviour::LowSidewaysRight,
        ],
        ..small(1)
    };
    let keys = learn_tasks(&robot, &settings, &d).unwrap();
    let flat_only: Vec<&String> = keys.iter().filter(|k| k.contains("veer") || k.contains("low")).collect();
    assert_eq!(keys.len(), 6, "forward in both stances, the veers and low crawls in the first: {keys:?}");
    assert!(
        flat_only.len() == 4
            && flat_only.iter().all(|k| k.starts_with(&format!("{}-", keys[0].split('-').next().unwrap())))
    );
    // What the planner holds step after step is kept for what it does held.
    assert!(Behaviour::ALL.iter().filter(|b| b.is_held()).all(|b| b.first_stance_only()));
    assert!(Behaviour::VeerRight.is_held() && Behaviour::LowSidewaysLeft.is_held() && !Behaviour::TurnLeft.is_held());
    let bad = LearnSettings { veer_deg: 0.0, ..settings.clone() };
    assert!(learn_tasks(&robot, &bad, &d).unwrap_err().to_string().contains("veer_deg"));
    let bad = LearnSettings { low_height: -1.0, ..settings.clone() };
    assert!(learn_tasks(&robot, &bad, &d).unwrap_err().to_string().contains("low_height"));
    let bad = LearnSettings { max_rise: -0.5, ..settings.clone() };
    assert!(learn_tasks(&robot, &bad, &d).unwrap_err().to_string().contains("max_rise"));
    let bad = LearnSettings { max_amplitude: 120.0, ..settings };
    assert!(learn_tasks(&robot, &bad, &d).unwrap_err().to_string().contains("max_amplitude"));
    let _ = std::fs::remove_dir_all(&d);
    // The command names the behaviour it does not know and exits 2.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_learn"))
        .args(["caterpillar3", "--behaviours", "forward,veer_up", "--out"])
        .arg(dir("veer-cli"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("veer_up") && err.contains("veer_left"), "{err}");
    // A search range out of bounds is refused by name before anything runs.
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_learn"))
        .args(["caterpillar3", "--max-amplitude", "95", "--out"])
        .arg(dir("amp-cli"))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("max_amplitude"), "{err}");
}
