//! Measures every shipped learned input set apart from `learn`: each input of each other
//! built-in robot rolled out from start states neither the search nor `learn`'s checks saw
//! (walked into the input's stance by other random inputs, seed 99), for one planner step and
//! for 20 s, at the planner's physics step. Prints, per input, its motion per step (u, or
//! degrees for a turn) and whether the 20 s stayed valid, and per robot its best straight and
//! turning input: the figures "More coherent structures" in BENCHMARKS.md asks for.
//!
//! ```text
//! cargo run --release -p mtran --example learned_check [-- --starts 3 --seed 99]
//! ```

use mtran::learn::evolve::{Motion, genes, main_metric, start_states};
use mtran::learn::stances::FoundStance;
use mtran::learn::{Behaviour, LearnSettings};
use mtran::mtran_core::input_set::InputSet;
use mtran::mtran_core::robot::Robot;
use mtran::mtran_sim::{RolloutOptions, SimConfig, Simulator};

fn arg(name: &str, default: u64) -> u64 {
    let args: Vec<String> = std::env::args().collect();
    args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn main() {
    let starts = arg("--starts", 3) as usize;
    let settings = LearnSettings { seed: arg("--seed", 99), ..LearnSettings::default() };
    println!("| robot | input | per step | 20 s valid from {starts} unseen starts |");
    println!("|---|---|---|---|");
    let mut best = Vec::new();
    for name in Robot::builtin_names().filter(|n| *n != "nine_module") {
        let robot = Robot::builtin(name).expect("built in");
        let set = InputSet::builtin(&format!("{name}_learned")).expect("a learned set ships with it");
        let sim = Simulator::new(robot.clone(), SimConfig::default(), vec![], None).expect("a simulator");
        let g = genes(&robot, &settings);
        let (mut straight, mut turn) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
        for k in 0..set.len() {
            let p = set.get(k).expect("in range");
            let label = set.names_of(k).expect("in range").last().cloned().unwrap_or_default();
            let behaviour = Behaviour::ALL
                .into_iter()
                .find(|b| label.ends_with(b.name()))
                .expect("a learned input is named after its behaviour");
            let stance = FoundStance {
                name: label.clone(),
                offsets: p.stance().offsets().to_vec(),
                reference_height: 0.0,
                max_height: 0.0,
                contacts: Vec::new(),
            };
            let (states, _) = start_states(&sim, &g, &stance, &settings, 77, starts).expect("start states");
            let mut per_step = 0.0;
            let mut valid = 0;
            for s in &states {
                let step = sim.rollout(s, &p, settings.step_seconds, &RolloutOptions::default()).expect("a rollout");
                per_step += main_metric(behaviour, &Motion::of(&step)) / states.len() as f64;
                let long = sim.rollout(s, &p, 20.0, &RolloutOptions::default()).expect("a rollout");
                valid += usize::from(long.invalid.is_none());
            }
            if behaviour.is_straight() {
                straight = straight.max(per_step);
            } else {
                turn = turn.max(per_step);
            }
            println!("| {name} | {k} {label} | {per_step:.2} {} | {valid}/{} |", behaviour.unit(), states.len());
        }
        best.push((name, straight, turn));
    }
    println!();
    println!("| robot | best straight (u per 2 s step) | best turn (deg per step) |");
    println!("|---|---|---|");
    for (name, s, t) in best {
        println!("| {name} | {s:.2} | {t:.1} |");
    }
}
