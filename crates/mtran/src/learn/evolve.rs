//! Evolving one input per stance and behaviour: CMA-ES (the `cmaes` crate) over the robot's
//! oscillator parameters that are not its stance, scored by rollouts from start states of the
//! stance.

use super::stances::{FoundStance, stance_params};
use super::{Behaviour, LearnError, LearnSettings};
use mtran_core::params::{CoherentParams, ParamName};
use mtran_core::robot::Robot;
use mtran_sim::{Rollout, RolloutOptions, SimState, Simulator};
use rand::{RngExt, SeedableRng};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The score of a rollout that tipped, blew up or left the bounds.
pub const INVALID_SCORE: f64 = -1000.0;

/// What each degree a veer's turn misses its aim costs its score, u of forward motion: a
/// veer 5 degrees off loses half a unit, about what the caterpillars walk forward in a step,
/// so that hitting the turn weighs as much as moving. Fixed by that reading, not tuned.
pub const VEER_PENALTY: f64 = 0.1;

/// What each u a spin moves its reference costs its score, degrees of turn: a spin that
/// drifts 1 u loses 10 degrees, about what the slowest learned turns give in a step, so that
/// staying put weighs as much as turning (a turn loses 1 degree per u). Fixed by that
/// reading, not tuned. The default of `learn --spin-penalty`.
pub const SPIN_PENALTY: f64 = 10.0;

/// One searched parameter and its range.
#[derive(Clone, Debug, PartialEq)]
pub struct Gene {
    /// The parameter.
    pub name: ParamName,
    /// Lowest value.
    pub lo: f64,
    /// Highest value.
    pub hi: f64,
}

/// The searched parameters of `robot`: every amplitude in `[0, max_amplitude]`, every offset
/// that is not a stance group within `max_amplitude` of its hold value (and the joints'
/// +-90 deg), every phase difference in `[-180, 180]`; `omega` is fixed (the settings').
pub fn genes(robot: &Robot, settings: &LearnSettings) -> Vec<Gene> {
    let space = robot.space();
    let stance: Vec<ParamName> = space.stance_groups().collect();
    let hold = robot.hold_params();
    let a = settings.max_amplitude;
    space
        .names()
        .filter_map(|name| match name {
            ParamName::Alpha(_) => Some(Gene { name, lo: 0.0, hi: a }),
            ParamName::Beta(_) if stance.contains(&name) => None,
            ParamName::Beta(_) => {
                let h = hold.get(name).expect("the robot's own");
                Some(Gene { name, lo: (h - a).max(-90.0), hi: (h + a).min(90.0) })
            }
            ParamName::Phi(_) => Some(Gene { name, lo: -180.0, hi: 180.0 }),
            ParamName::Omega => None,
        })
        .collect()
}

/// The input of normalised genes `x` (each in `[0, 1]`, clipped) in `stance`.
pub fn params_of(robot: &Robot, genes: &[Gene], x: &[f64], stance: &FoundStance, omega: f64) -> CoherentParams {
    let mut p = stance_params(robot, &stance.offsets).with(ParamName::Omega, omega).expect("a finite omega");
    for (g, v) in genes.iter().zip(x) {
        let value = g.lo + v.clamp(0.0, 1.0) * (g.hi - g.lo);
        // Rounded to thousandths of a degree, as the set file writes it.
        p = p.with(g.name, (value * 1000.0).round() / 1000.0).expect("a gene of the robot's own space");
    }
    p
}

/// What a rollout did in its start state's frame: u, u, degrees; its highest point, u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Motion {
    /// Along the start heading, u.
    pub dx: f64,
    /// Across it (left positive), u.
    pub dy: f64,
    /// Heading change, degrees (left positive).
    pub turn: f64,
    /// Highest point of the robot, u.
    pub max_height: f64,
    /// Whether the rollout stayed valid.
    pub valid: bool,
}

impl Motion {
    /// The motion of a rollout.
    pub fn of(r: &Rollout) -> Self {
        let (dx, dy, turn) = r.displacement();
        Motion { dx, dy, turn, max_height: r.max_height, valid: r.invalid.is_none() }
    }
}

/// The behaviour's own motion, signed so that more is better: u or degrees.
pub fn main_metric(b: Behaviour, m: &Motion) -> f64 {
    match b {
        Behaviour::Forward | Behaviour::Low | Behaviour::VeerLeft | Behaviour::VeerRight => m.dx,
        Behaviour::Backward => -m.dx,
        Behaviour::TurnLeft | Behaviour::SpinLeft => m.turn,
        Behaviour::TurnRight | Behaviour::SpinRight => -m.turn,
        Behaviour::SidewaysLeft | Behaviour::LowSidewaysLeft => m.dy,
        Behaviour::SidewaysRight | Behaviour::LowSidewaysRight => -m.dy,
    }
}

/// The score of one rollout: the behaviour's motion less half the drift across it and
/// 0.02 u per degree of turn (straight and sideways), or the degrees turned less one per u
/// moved (turns), or less `spin_penalty` degrees per u (spins, [`SPIN_PENALTY`] by default); a low crawl (forward or sideways) loses 20 u per u its highest point rises
/// above `low_height`;
/// a veer is its forward motion less [`VEER_PENALTY`] per degree its turn misses
/// `veer_deg`, its drift across free. The nine-module robot's evolved set was scored the same way (`python -m mtran.evolve`).
/// Every behaviour also loses `rise_penalty` per u its highest point rises more than
/// `max_rise` above the stance's at rest (`rest_height`): a gait that rears up far from its
/// stance moves very differently from one state to the next, which the motion model cannot
/// predict.
pub fn score(b: Behaviour, m: &Motion, settings: &LearnSettings, rest_height: f64) -> f64 {
    if !m.valid {
        return INVALID_SCORE;
    }
    let rise = settings.rise_penalty * (m.max_height - rest_height - settings.max_rise).max(0.0);
    let low = if b.is_low() { 20.0 * (m.max_height - settings.low_height).max(0.0) } else { 0.0 };
    let main = main_metric(b, m) - rise - low;
    match b {
        Behaviour::TurnLeft | Behaviour::TurnRight => main - m.dx.hypot(m.dy),
        Behaviour::SpinLeft | Behaviour::SpinRight => main - settings.spin_penalty * m.dx.hypot(m.dy),
        Behaviour::SidewaysLeft
        | Behaviour::SidewaysRight
        | Behaviour::LowSidewaysLeft
        | Behaviour::LowSidewaysRight => main - 0.5 * m.dx.abs() - 0.02 * m.turn.abs(),
        // An arc moves across as it turns: only the turn is held to its aim.
        Behaviour::VeerLeft | Behaviour::VeerRight => main - VEER_PENALTY * (m.turn - b.veer(settings)).abs(),
        _ => main - 0.5 * m.dy.abs() - 0.02 * m.turn.abs(),
    }
}

/// The fitness of an input from its start states' scores: their mean and their worst,
/// averaged, so that one lucky start cannot carry it.
pub fn fitness(scores: &[f64]) -> f64 {
    let mean = scores.iter().sum::<f64>() / scores.len() as f64;
    0.5 * (mean + scores.iter().copied().fold(f64::INFINITY, f64::min))
}

/// Start states of a stance: the robot settled into it, then walked for one planner step by
/// a random input of the stance (amplitudes up to half the searched range, seeded by `seed`
/// and `stream`; an input that tips is drawn again, at most 20 times). States of other
/// streams are start states the optimiser never saw.
pub fn start_states(
    sim: &Simulator,
    genes: &[Gene],
    stance: &FoundStance,
    settings: &LearnSettings,
    stream: u64,
    count: usize,
) -> Result<(Vec<SimState>, usize), LearnError> {
    let (settled, _) = super::stances::settle_into(sim, &stance.offsets)?
        .ok_or_else(|| LearnError::StanceLost(stance.name.clone()))?;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(settings.seed);
    rng.set_stream(stream);
    let mut out = Vec::new();
    let mut rollouts = 2;
    let mut tries = 0;
    while out.len() < count {
        tries += 1;
        if tries > 20 * count {
            return Err(LearnError::StanceLost(stance.name.clone()));
        }
        let x: Vec<f64> = genes
            .iter()
            .map(|g| match g.name {
                // Half the amplitude range: a gentle walk, not the search's extremes.
                ParamName::Alpha(_) => rng.random::<f64>() * 0.5,
                _ => rng.random::<f64>(),
            })
            .collect();
        let p = params_of(sim.robot(), genes, &x, stance, settings.omega);
        rollouts += 1;
        let r = sim.rollout(&settled, &p, settings.step_seconds, &RolloutOptions::default())?;
        if r.invalid.is_none() {
            let mut s = r.end;
            s.time = 0.0;
            out.push(s);
        }
    }
    Ok((out, rollouts))
}

/// The motion of `p` from `start`, `seconds` long: one rollout, or with `held` (a low crawl
/// or a veer, [`Behaviour::is_held`]) the second of two in a row, since the planner holds
/// those (under a tunnel, lining up) and the first step, from a state another input left,
/// only leads into it (it is valid only if both are). Also the rollouts it took.
pub fn motion_of(
    sim: &Simulator,
    start: &SimState,
    p: &CoherentParams,
    seconds: f64,
    held: bool,
) -> Result<(Motion, usize), LearnError> {
    let r = sim.rollout(start, p, seconds, &RolloutOptions::default())?;
    if !held || r.invalid.is_some() {
        return Ok((Motion::of(&r), 1));
    }
    let held = sim.rollout(&r.end, p, seconds, &RolloutOptions::default())?;
    Ok((Motion::of(&held), 2))
}

/// The motion of `p` from each of `starts` ([`motion_of`]), in parallel on `pool`, and the
/// rollouts they took.
pub fn motions(
    sim: &Simulator,
    pool: &rayon::ThreadPool,
    p: &CoherentParams,
    starts: &[SimState],
    seconds: f64,
    held: bool,
) -> Result<(Vec<Motion>, usize), LearnError> {
    use rayon::prelude::*;
    let each = pool.install(|| {
        starts.par_iter().map(|s| motion_of(sim, s, p, seconds, held)).collect::<Result<Vec<_>, LearnError>>()
    })?;
    let rollouts = each.iter().map(|(_, n)| n).sum();
    Ok((each.into_iter().map(|(m, _)| m).collect(), rollouts))
}

/// An evaluated candidate of a search.
#[derive(Clone, Debug)]
pub struct Candidate {
    /// Its normalised genes.
    pub x: Vec<f64>,
    /// Its fitness.
    pub fitness: f64,
}

/// The result of one search.
pub struct Search {
    /// Every distinct candidate evaluated, best first (ties in gene order, so the order does
    /// not depend on the threads).
    pub candidates: Vec<Candidate>,
    /// Physics rollouts made.
    pub rollouts: usize,
    /// Generations run.
    pub generations: usize,
}

/// CMA-ES for one stance and behaviour: normalised genes from 0.5 with step
/// `settings.sigma`, `settings.generations` generations of `settings.popsize` (0: CMA-ES's
/// default), each candidate rolled out for `settings.steps` planner steps from every start
/// state, candidates of one generation in parallel. `tick` is called once per generation.
#[allow(clippy::too_many_arguments)]
pub fn search(
    sim: &Simulator,
    pool: &rayon::ThreadPool,
    genes: &[Gene],
    stance: &FoundStance,
    behaviour: Behaviour,
    starts: &[SimState],
    settings: &LearnSettings,
    seed: u64,
    tick: &(dyn Fn() + Sync),
) -> Result<Search, LearnError> {
    use cmaes::{CMAESOptions, DVector, Mode};
    let seen: Mutex<Vec<Candidate>> = Mutex::new(Vec::new());
    let failure: Mutex<Option<LearnError>> = Mutex::new(None);
    let rollouts = AtomicUsize::new(0);
    let seconds = settings.step_seconds * settings.steps as f64;
    let objective = |x: &DVector<f64>| -> f64 {
        let x: Vec<f64> = x.iter().copied().collect();
        let p = params_of(sim.robot(), genes, &x, stance, settings.omega);
        // One candidate's start states run one after the other: the generation's candidates
        // already fill the pool.
        let scores: Result<Vec<f64>, LearnError> = starts
            .iter()
            .map(|s| {
                let (m, n) = motion_of(sim, s, &p, seconds, behaviour.is_held())?;
                rollouts.fetch_add(n, Ordering::Relaxed);
                Ok(score(behaviour, &m, settings, stance.max_height))
            })
            .collect();
        let f = match scores {
            Ok(s) => fitness(&s),
            Err(e) => {
                failure.lock().expect("not poisoned").get_or_insert(e);
                INVALID_SCORE
            }
        };
        seen.lock().expect("not poisoned").push(Candidate { x, fitness: f });
        f
    };
    let mut options = CMAESOptions::new(vec![0.5; genes.len()], settings.sigma)
        .mode(Mode::Maximize)
        .seed(seed)
        .max_generations(settings.generations);
    if settings.popsize > 0 {
        options = options.population_size(settings.popsize);
    }
    let mut cmaes = options.build(objective).map_err(|e| LearnError::Optimiser(format!("{e:?}")))?;
    let mut generations = 0;
    pool.install(|| -> Result<(), LearnError> {
        loop {
            let done = cmaes.next_parallel();
            generations += 1;
            tick();
            if let Some(e) = failure.lock().expect("not poisoned").take() {
                return Err(e);
            }
            if done.is_some() {
                return Ok(());
            }
        }
    })?;
    drop(cmaes);
    let mut candidates = seen.into_inner().expect("not poisoned");
    candidates.sort_by(|a, b| {
        b.fitness.total_cmp(&a.fitness).then_with(|| {
            a.x.iter().zip(&b.x).map(|(p, q)| p.total_cmp(q)).find(|o| o.is_ne()).unwrap_or(std::cmp::Ordering::Equal)
        })
    });
    candidates.dedup_by(|a, b| a.x == b.x);
    Ok(Search { candidates, rollouts: rollouts.into_inner(), generations })
}

/// A random draw, for seeds of the searches.
pub fn derive_seed(seed: u64, stance: usize, behaviour: Behaviour) -> u64 {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(1_000 + 16 * stance as u64 + behaviour as u64);
    rng.random()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn moved(dx: f64, dy: f64, turn: f64) -> Motion {
        Motion { dx, dy, turn, max_height: 1.0, valid: true }
    }

    #[test]
    fn a_veer_scores_its_forward_motion_less_what_its_turn_misses_and_not_its_drift() {
        let s = LearnSettings::default();
        let left = |m: &Motion| score(Behaviour::VeerLeft, m, &s, 1.0);
        assert!((left(&moved(1.0, 0.0, 10.0)) - 1.0).abs() < 1e-12);
        assert!((left(&moved(1.0, 0.3, 10.0)) - 1.0).abs() < 1e-12, "drift across is free");
        assert!((left(&moved(1.0, 0.0, 5.0)) - 0.5).abs() < 1e-12);
        assert!(left(&moved(1.0, 0.0, -10.0)) < left(&moved(0.2, 0.0, 10.0)), "the wrong way loses");
        let right = score(Behaviour::VeerRight, &moved(1.0, 0.0, -10.0), &s, 1.0);
        assert!((right - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_spin_scores_its_turn_less_ten_degrees_per_unit_it_moves() {
        let s = LearnSettings::default();
        // 20 deg with the reference carried 1.5 u: a turn keeps 18.5, a spin 5.
        let m = moved(1.2, 0.9, 20.0);
        assert!((score(Behaviour::TurnLeft, &m, &s, 1.0) - 18.5).abs() < 1e-9);
        assert!((score(Behaviour::SpinLeft, &m, &s, 1.0) - 5.0).abs() < 1e-9);
        // `spin_penalty` sets the price: at 30 deg per u the same spin scores 20 - 45.
        let strict = LearnSettings { spin_penalty: 30.0, ..s.clone() };
        assert!((score(Behaviour::SpinLeft, &m, &strict, 1.0) + 25.0).abs() < 1e-9);
        assert!((score(Behaviour::TurnLeft, &m, &strict, 1.0) - 18.5).abs() < 1e-9, "a turn does not pay it");
        assert!(LearnSettings { spin_penalty: -1.0, ..s.clone() }.validate().is_err());
        // A turn on the spot is what a spin wants; the other way is what the right one wants.
        assert!((score(Behaviour::SpinLeft, &moved(0.0, 0.0, 20.0), &s, 1.0) - 20.0).abs() < 1e-9);
        assert!((score(Behaviour::SpinRight, &moved(0.0, 0.0, -12.0), &s, 1.0) - 12.0).abs() < 1e-9);
        assert!(!Behaviour::SpinLeft.is_straight() && Behaviour::SpinLeft.first_stance_only());
        assert_eq!(Behaviour::SpinRight.unit(), "deg");
    }

    #[test]
    fn a_low_sideways_crawl_scores_its_motion_across_less_20_u_per_u_above_the_low_height() {
        let s = LearnSettings { low_height: 1.1, ..LearnSettings::default() };
        let at = |dy: f64, h: f64| Motion { dx: 0.0, dy, turn: 0.0, max_height: h, valid: true };
        assert!((score(Behaviour::LowSidewaysLeft, &at(0.8, 1.05), &s, 1.0) - 0.8).abs() < 1e-12);
        assert!((score(Behaviour::LowSidewaysLeft, &at(0.8, 1.2), &s, 1.0) - (0.8 - 2.0)).abs() < 1e-9);
        assert!((score(Behaviour::LowSidewaysRight, &at(-0.8, 1.05), &s, 1.0) - 0.8).abs() < 1e-12);
        assert_eq!(
            score(Behaviour::SidewaysLeft, &at(0.8, 1.2), &s, 1.0),
            0.8,
            "the plain sideways crawl pays for no height under max_rise"
        );
    }
}
