//! The evolved input set: a scenario names it (built in, or as a file relative to the
//! scenario), its shipped motion model is found without a model folder and re-simulates bit
//! for bit, and its inputs do what their names say, measured against Table I's best of the
//! same stance (recomputed from the shipped Table I model) from start states the optimiser
//! never saw.

use mtran::model::{MotionModel, entry_of, model_simulator, prep_states, repeat_of};
use mtran::mtran_core::input_set::InputSet;
use mtran::{InputSource, Overrides, Scenario, ScenarioError, System};
use std::path::{Path, PathBuf};

fn scenarios() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

fn with_inputs(inputs: &str) -> String {
    let fig11 = std::fs::read_to_string(scenarios().join("fig11_obstacle_front.ron")).unwrap();
    let shipped = r#"inputs: Builtin("table1_evolved"),"#;
    assert!(fig11.contains(shipped), "fig11 names its input set");
    fig11.replace(shipped, &format!("inputs: {inputs},"))
}

#[test]
fn a_scenario_names_its_input_set_built_in_by_file_or_inline() {
    let dir = std::env::temp_dir().join(format!("mtran-inputs-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sets")).unwrap();
    std::fs::copy(scenarios().join("inputs/evolved.ron"), dir.join("sets/mine.ron")).unwrap();
    // A file is read relative to the scenario file, wherever the program runs.
    std::fs::write(dir.join("s.ron"), with_inputs(r#"File("sets/mine.ron")"#)).unwrap();
    let s = Scenario::load(dir.join("s.ron")).unwrap();
    let nine = s.robot().unwrap();
    let mine = InputSet::load(dir.join("sets/mine.ron")).unwrap().for_space(&nine.space(), "nine_module").unwrap();
    assert_eq!(s.input_set(&nine).unwrap(), mine);
    // Built in by name.
    let s = Scenario::from_ron(&with_inputs(r#"Builtin("evolved")"#), "b.ron").unwrap();
    assert_eq!(s.input_set(&nine).unwrap(), InputSet::evolved());
    assert_eq!(InputSource::from_arg("table1"), InputSource::Builtin("table1".into()));
    assert_eq!(InputSource::from_arg("my.ron"), InputSource::File("my.ron".into()));
    // Written out, as before: an input set file's text after `inputs:`.
    let table = std::fs::read_to_string(scenarios().join("inputs/table1.ron")).unwrap();
    let body = table.lines().filter(|l| !l.trim_start().starts_with("//")).collect::<Vec<_>>().join("\n");
    let s = Scenario::from_ron(&with_inputs(&body), "inline.ron").unwrap();
    assert_eq!(s.input_set(&nine).unwrap(), InputSet::table1());
    // Errors say what and where.
    let s = Scenario::from_ron(&with_inputs(r#"Builtin("tabel1")"#), "u.ron").unwrap();
    let e = s.input_set(&nine).unwrap_err().to_string();
    assert!(
        matches!(s.input_set(&nine), Err(ScenarioError::UnknownInputSet(_))) && e.contains("table1, evolved"),
        "{e}"
    );
    std::fs::write(dir.join("m.ron"), with_inputs(r#"File("sets/missing.ron")"#)).unwrap();
    let e = System::new(Scenario::load(dir.join("m.ron")).unwrap()).err().unwrap().to_string();
    assert!(e.contains("missing.ron"), "{e}");
    let e = Scenario::from_ron(&with_inputs(r#"Files("x.ron")"#), "v.ron").unwrap_err().to_string();
    assert!(e.contains("v.ron:") && e.contains("Files"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn evolved_system() -> System {
    let mut s = Scenario::builtin_default();
    s.inputs = Some(InputSource::Builtin("evolved".into()));
    System::new(s).unwrap()
}

#[test]
fn the_evolved_sets_shipped_model_is_found_and_resimulates_bit_for_bit() {
    let system = evolved_system();
    let m = MotionModel::builtin_evolved().unwrap().expect("the library ships the evolved set's model");
    assert_eq!(m.key, system.model_key());
    assert_eq!(m.inputs, system.inputs.len());
    // Found with no model folder at all.
    let nowhere = std::env::temp_dir().join(format!("mtran-no-models-{}", std::process::id()));
    let found =
        system.motion_model(&Overrides { model_dir: Some(nowhere), ..Default::default() }, None, &|_| {}).unwrap();
    assert_eq!(found, m);
    // One entry per context and one repeat entry, re-simulated.
    let sim = model_simulator(system.sim.robot(), *system.sim.config()).unwrap();
    let preps = prep_states(&sim, &system.inputs, &m.situations, m.dt).unwrap();
    for (c, prep) in preps.iter().enumerate() {
        let i = (3 * c + 1) % m.inputs;
        let fresh = entry_of(&sim, prep, &system.inputs[i], m.dt).unwrap();
        assert_eq!(&fresh, m.entry(c, i), "context {} input {i}", m.situations[c].name);
    }
    let i = m.inputs / 2;
    let c = m.situation_after(&system.inputs[i]).unwrap();
    assert_eq!(repeat_of(&sim, &preps[c], &system.inputs[i], m.dt).unwrap(), m.repeats[i]);
}

#[test]
fn simulate_runs_input_n_of_a_set_by_name_or_file() {
    let run = |args: &[&str]| {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_simulate")).args(args).output().unwrap();
        (
            out.status.code(),
            String::from_utf8_lossy(&out.stdout).into_owned(),
            String::from_utf8_lossy(&out.stderr).into_owned(),
        )
    };
    let set = InputSet::evolved();
    let last = set.len() - 1;
    let (code, out, err) = run(&["--inputs", "evolved", "--input", &last.to_string(), "--seconds", "0.5", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["input_name"].as_str(), set.names_of(last).unwrap().last().map(|s| s.as_str()));
    let p: mtran::mtran_core::params::CoherentParams = serde_json::from_value(v["params"].clone()).unwrap();
    assert_eq!(p, set.get(last).unwrap());
    // A file, and Table I by default.
    let file = scenarios().join("inputs/table1.ron");
    let (code, out, err) = run(&["--inputs", file.to_str().unwrap(), "--input", "1505", "--seconds", "0.5", "--json"]);
    assert_eq!(code, Some(0), "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    let p: mtran::mtran_core::params::CoherentParams = serde_json::from_value(v["params"].clone()).unwrap();
    assert_eq!(p, InputSet::table1().get(1505).unwrap());
    // Past the end, or a missing file: exit 2 and a message that says which.
    let (code, _, err) = run(&["--input", "2160", "--seconds", "0.5"]);
    assert!(code == Some(2) && err.contains("2160 inputs (0 to 2159)"), "{err}");
    let (code, _, err) = run(&["--inputs", "no/such/set.ron", "--input", "0"]);
    assert!(code == Some(2) && err.contains("no/such/set.ron"), "{err}");
}

// ---------------------------------------------------------------------------------------------
// The evolved inputs against Table I, measured in physics

use mtran::mtran_core::params::CoherentParams;
use mtran::mtran_core::robot::Robot;
use mtran::mtran_sim::{Pose2, RolloutOptions, SimConfig, SimState, Simulator};

/// Table I's three stances (beta1-4) by the names the evolved set uses.
fn stance_beta(stance: &str) -> [f64; 4] {
    match stance {
        "flat" => [0.0, 0.0, 0.0, 0.0],
        "low_arch" => [0.0, -5.0, -5.0, -5.0],
        "legged" => [0.0, 10.0, 20.0, 40.0],
        s => panic!("unknown stance {s}"),
    }
}

/// The Table I inputs that make a stance's start states by walking the settled robot for 4 s:
/// the first `count` of the stance in the seeded order `sample(2160, seed)`.
fn walkers(stance: &str, seed: u64, count: usize) -> Vec<usize> {
    let table = InputSet::table1();
    let b = stance_beta(stance);
    table
        .sample(table.len(), seed)
        .into_iter()
        .filter(|&i| table.get(i).unwrap().beta()[..4] == b)
        .take(count)
        .collect()
}

/// Start states of a stance that the optimiser never saw: `python -m mtran.evolve --seed 1`
/// walks the settled robot by the first three inputs of [`walkers`] with seed 1; these are
/// walked by the first three of seed 7's order that are none of those, from the robot settled
/// at another place and heading.
fn unseen_starts(sim: &Simulator, stance: &str) -> Vec<SimState> {
    let table = InputSet::table1();
    let trained = walkers(stance, 1, 3);
    let settled = sim.settle(Pose2 { x: 1.5, y: -2.0, theta_deg: 35.0 }, 1.0, None).unwrap();
    walkers(stance, 7, 6)
        .into_iter()
        .filter(|i| !trained.contains(i))
        .take(3)
        .map(|h| sim.rollout(&settled, &table.get(h).unwrap(), 4.0, &RolloutOptions::default()).unwrap().end)
        .collect()
}

/// Mean (forward, sideways, turn) per 2 s step over the start states, 4 s from each, and
/// whether every rollout stayed valid.
fn per_step(sim: &Simulator, starts: &[SimState], p: &CoherentParams) -> ([f64; 3], f64, bool) {
    let mut sum = [0.0; 3];
    let (mut high, mut valid) = (0.0f64, true);
    for s in starts {
        let r = sim.rollout(s, p, 4.0, &RolloutOptions::default()).unwrap();
        let (dx, dy, _) = r.displacement();
        // The turn unwrapped sample to sample (a fast turn passes 180 degrees in 4 s).
        let turn: f64 = r.poses.windows(2).map(|w| mtran::mtran_rrt::turn_deg(w[0].theta_deg, w[1].theta_deg)).sum();
        for (a, v) in sum.iter_mut().zip([dx, dy, turn]) {
            *a += v / 2.0 / starts.len() as f64;
        }
        high = high.max(r.max_height);
        valid &= r.invalid.is_none();
    }
    (sum, high, valid)
}

/// The behaviour's own motion per step: u forward, back or sideways, degrees of turn.
fn main_motion(behaviour: &str, m: [f64; 3]) -> f64 {
    match behaviour {
        "forward" | "low" => m[0],
        "backward" => -m[0],
        "sideways_left" => m[1],
        "sideways_right" => -m[1],
        "turn_left" => m[2],
        "turn_right" => -m[2],
        b => panic!("unknown behaviour {b}"),
    }
}

/// The simulator of a shipped scenario (its robot, obstacles, bounds and physics).
fn scenario_sim(name: &str) -> Simulator {
    let s = Scenario::load(scenarios().join(format!("{name}.ron"))).unwrap();
    Simulator::new(s.robot().unwrap(), s.physics, s.obstacles, None).unwrap()
}

#[test]
fn the_low_crawl_passes_under_fig12s_bar_twice_as_fast_as_table1s_alpha_5_snakes() {
    let sim = scenario_sim("fig12_under_obstacle");
    let evolved = InputSet::evolved();
    let low = evolved.get(evolved.find("flat low").expect("the set has a low crawl")).unwrap();
    let table = InputSet::table1();
    // From the flat robot settled 6 u before the bar's near edge (x = 8), 20 s each.
    let start = sim.settle(Pose2 { x: 2.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
    let crawl = |p: &CoherentParams| {
        let r = sim.rollout(&start, p, 20.0, &RolloutOptions::default()).unwrap();
        (r.displacement().0, r.invalid, r.max_height)
    };
    let (ev, invalid, high) = crawl(&low);
    println!("evolved low: {ev:+.2} u in 20 s, highest point {high:.2} u, {invalid:?}");
    assert_eq!(invalid, None, "the low crawl touches the bar");
    // It passes under: Module 1 ends past the bar's far edge (x = 10).
    assert!(2.0 + ev > 10.0, "ended at x = {:.2}", 2.0 + ev);
    // Table I's fastest flat alpha = 5 snakes (BENCHMARKS.md: inputs 5 and 65 from the settled
    // flat robot; input 2 from the evolved set's start states).
    for i in [2, 5, 65] {
        let p = table.get(i).unwrap();
        assert_eq!((p.alpha()[0], &p.beta()[..4]), (5.0, &[0.0; 4][..]), "input {i}");
        let (t, invalid, _) = crawl(&p);
        println!("Table I input {i}: {t:+.2} u in 20 s, {invalid:?}");
        assert!(ev >= 2.0 * t, "the low crawl {ev:.2} u against Table I input {i}'s {t:.2} u");
    }
}

/// The behaviours of each stance and the factor the evolved input must beat Table I's best of
/// the stance by (the targets: 1.5x for the straight and turning behaviours; sideways has
/// none, so at least as fast).
const BEHAVIOURS: [(&str, f64); 6] = [
    ("forward", 1.5),
    ("backward", 1.5),
    ("turn_left", 1.5),
    ("turn_right", 1.5),
    ("sideways_left", 1.0),
    ("sideways_right", 1.0),
];

/// Table I's best input of `stance` for `behaviour`, recomputed here: of the 720 Table I
/// inputs of the stance, the one whose step from the stance moves the robot furthest in the
/// behaviour's direction, every sample valid, by the shipped Table I model's entries (three
/// physics rollouts of a 2 s step each, from start states of the model's own making).
fn table1_best(model: &MotionModel, stance: &str, behaviour: &str) -> usize {
    let b = stance_beta(stance);
    let name = format!("stance {}", b.iter().map(|x| x.to_string()).collect::<Vec<_>>().join("/"));
    let c = model.situations.iter().position(|s| s.name == name).unwrap_or_else(|| panic!("no situation {name}"));
    let table = InputSet::table1();
    (0..table.len())
        .filter(|&i| table.get(i).unwrap().beta()[..4] == b)
        .filter_map(|i| {
            let e = model.entry(c, i);
            let p = e.prediction().filter(|_| e.samples.iter().all(|s| s.valid))?;
            Some((main_motion(behaviour, p.motion), i))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .expect("the stance has valid steps")
        .1
}

fn check_stance(stance: &str) {
    let sim = Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).unwrap();
    let starts = unseen_starts(&sim, stance);
    assert_eq!(starts.len(), 3);
    let model = MotionModel::builtin().unwrap().expect("the shipped Table I model");
    let (evolved, table) = (InputSet::evolved(), InputSet::table1());
    for &(behaviour, factor) in &BEHAVIOURS {
        let name = format!("{stance} {behaviour}");
        let best = table1_best(&model, stance, behaviour);
        let p = evolved.get(evolved.find(&name).unwrap_or_else(|| panic!("no input `{name}`"))).unwrap();
        assert_eq!(p.beta()[..4], stance_beta(stance), "{name}: its stance");
        let (e, _, e_valid) = per_step(&sim, &starts, &p);
        let (t, _, _) = per_step(&sim, &starts, &table.get(best).unwrap());
        let (e, t) = (main_motion(behaviour, e), main_motion(behaviour, t));
        println!("{name}: {e:+.2} per 2 s step against Table I input {best}'s {t:+.2} ({:.2}x)", e / t);
        assert!(e_valid, "{name}: a rollout was invalid");
        assert!(t > 0.0 && e >= factor * t, "{name}: {e:.2} per step against Table I input {best}'s {t:.2}");
        if behaviour == "forward" || behaviour == "backward" {
            // 20 s without tipping over, from a start state of the stance.
            let r = sim.rollout(&starts[0], &p, 20.0, &RolloutOptions::default()).unwrap();
            assert_eq!(r.invalid, None, "{name}: 20 s");
        }
    }
}

#[test]
fn flat_inputs_beat_table1s_best_of_their_stance() {
    check_stance("flat");
}

#[test]
fn low_arch_inputs_beat_table1s_best_of_their_stance() {
    check_stance("low_arch");
}

#[test]
fn legged_inputs_beat_table1s_best_of_their_stance() {
    check_stance("legged");
}

#[test]
fn plan_and_model_take_the_input_set_from_the_command_line() {
    let out_dir = std::env::temp_dir().join(format!("mtran-plan-inputs-{}", std::process::id()));
    let scenario = scenarios().join("open_field.ron");
    let plan = |inputs: &str| {
        std::process::Command::new(env!("CARGO_BIN_EXE_plan"))
            .args([scenario.to_str().unwrap(), "--inputs", inputs, "--max-iterations", "1", "--out"])
            .arg(&out_dir)
            .output()
            .unwrap()
    };
    // The evolved set plans with its built-in model (no model folder, no build).
    let o = plan("evolved");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains(&format!("{} inputs, model planner", InputSet::evolved().len())), "{err}");
    assert!(o.status.code() == Some(0) || o.status.code() == Some(1), "{err}");
    let o = plan("no/such/set.ron");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.code() == Some(2) && err.contains("no/such/set.ron"), "{err}");
    let _ = std::fs::remove_dir_all(&out_dir);
}
