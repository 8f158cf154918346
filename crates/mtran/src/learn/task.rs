//! One search of [`learn`](super::learn) and its checks: a stance and a behaviour, the
//! CMA-ES search, then its best candidates against start states the search never saw (the
//! planner's physics step, the fine step, a long run), the first to pass kept.

use super::evolve::{self, Gene, Motion, main_metric};
use super::stances::FoundStance;
use super::{Behaviour, LearnError, LearnSettings};
use mtran_sim::Simulator;
use serde::{Deserialize, Serialize};

/// One stance and behaviour to learn.
pub(super) struct Task<'a> {
    pub(super) stance_index: usize,
    pub(super) stance: &'a FoundStance,
    pub(super) behaviour: Behaviour,
}

impl Task<'_> {
    /// The name its result is saved under in `progress/`.
    pub(super) fn key(&self) -> String {
        format!("{}-{}", self.stance.name, self.behaviour.name())
    }
}

/// What one search and its checks gave.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TaskResult {
    /// The input that passed, if one did.
    pub input: Option<mtran_core::params::CoherentParams>,
    /// Its fitness in the search.
    pub fitness: f64,
    /// Its motion per planner step from the unseen start states (mean; u or degrees), at
    /// the planner's physics step.
    pub per_step: f64,
    /// The same at the fine step.
    pub per_step_fine: f64,
    /// Candidates tried against the checks.
    pub tried: usize,
    /// Why none passed, if none did.
    pub why_not: Option<String>,
    /// Generations the search ran.
    pub generations: usize,
}

/// Why a veer's turn from unseen start states (their mean per planner step) is not what it
/// aims at: off its aim by more than half of it. `None` for a veer that turns as it should
/// and for every other behaviour.
fn veer_missed(b: Behaviour, motions: &[Motion], settings: &LearnSettings) -> Option<String> {
    let aim = b.veer(settings);
    if aim == 0.0 {
        return None;
    }
    let turn = motions.iter().map(|m| m.turn).sum::<f64>() / motions.len() as f64 / settings.steps as f64;
    ((turn - aim).abs() > aim.abs() / 2.0)
        .then(|| format!("turns {turn:.1} deg per step from unseen start states, aiming at {aim:.1}"))
}

/// Why a low crawl is not low: its highest point from an unseen start state more than
/// 0.05 u above [`LearnSettings::low_height`]. `None` for one that keeps under it and for
/// every other behaviour.
fn too_high(b: Behaviour, motions: &[Motion], settings: &LearnSettings) -> Option<String> {
    let high = motions.iter().map(|m| m.max_height).fold(f64::MIN, f64::max);
    (b.is_low() && high > settings.low_height + 0.05).then(|| {
        format!("rises to {high:.2} u from an unseen start state, above the low height {:.2} u", settings.low_height)
    })
}

/// The search and checks of one stance and behaviour.
#[allow(clippy::too_many_arguments)]
pub(super) fn learn_one(
    sim: &Simulator,
    fine: &Simulator,
    pool: &rayon::ThreadPool,
    genes: &[Gene],
    task: &Task<'_>,
    settings: &LearnSettings,
    tick: &(dyn Fn() + Sync),
    stop: &(dyn Fn() -> bool + Sync),
) -> Result<(TaskResult, usize), LearnError> {
    let stream = task.stance_index as u64;
    let (starts, mut rollouts) = evolve::start_states(sim, genes, task.stance, settings, 2 * stream, settings.starts)?;
    let seed = evolve::derive_seed(settings.seed, task.stance_index, task.behaviour);
    let search = evolve::search(sim, pool, genes, task.stance, task.behaviour, &starts, settings, seed, tick)?;
    rollouts += search.rollouts;
    if stop() {
        return Err(LearnError::Cancelled);
    }
    // Start states the search never saw, at both physics steps.
    let (unseen, r1) = evolve::start_states(sim, genes, task.stance, settings, 2 * stream + 1, settings.check_starts)?;
    let (unseen_fine, r2) =
        evolve::start_states(fine, genes, task.stance, settings, 2 * stream + 1, settings.check_starts)?;
    rollouts += r1 + r2;
    let mut result = TaskResult {
        input: None,
        fitness: 0.0,
        per_step: 0.0,
        per_step_fine: 0.0,
        tried: 0,
        why_not: None,
        generations: search.generations,
    };
    let seconds = settings.step_seconds * settings.steps as f64;
    let per_step = |m: &[Motion]| {
        m.iter().map(|m| main_metric(task.behaviour, m)).sum::<f64>() / m.len() as f64 / settings.steps as f64
    };
    let need = if task.behaviour.is_straight() { settings.min_motion } else { 10.0 * settings.min_motion };
    for c in search.candidates.iter().take(settings.candidates) {
        result.tried += 1;
        let p = evolve::params_of(sim.robot(), genes, &c.x, task.stance, settings.omega);
        // Cheapest first: the planner's step from the unseen start states, then the fine
        // step, then the long run.
        let (coarse, n) = evolve::motions(sim, pool, &p, &unseen, seconds, task.behaviour.is_held())?;
        rollouts += n;
        let a = per_step(&coarse);
        let unit = task.behaviour.unit();
        let mut why = if coarse.iter().any(|m| !m.valid) {
            Some("invalid from an unseen start state".to_string())
        } else if a < need {
            Some(format!("{a:.2} {unit} per step from unseen start states, under {need}"))
        } else {
            veer_missed(task.behaviour, &coarse, settings).or_else(|| too_high(task.behaviour, &coarse, settings))
        };
        let mut b = 0.0;
        if why.is_none() {
            let (fine_m, n) = evolve::motions(fine, pool, &p, &unseen_fine, seconds, task.behaviour.is_held())?;
            rollouts += n;
            b = per_step(&fine_m);
            if fine_m.iter().any(|m| !m.valid) {
                why = Some("invalid at the fine step".into());
            } else if b < settings.fine_share * a {
                why = Some(format!("{b:.2} {unit} per step at the fine step against {a:.2}"));
            }
        }
        if why.is_none() && task.behaviour.is_straight() {
            let (long, n) = evolve::motions(sim, pool, &p, &unseen, settings.tip_seconds, false)?;
            rollouts += n;
            if long.iter().any(|m| !m.valid) {
                why = Some(format!("tipped within {} s", settings.tip_seconds));
            }
        }
        match why {
            None => {
                result.input = Some(p);
                result.fitness = c.fitness;
                result.per_step = a;
                result.per_step_fine = b;
                result.why_not = None;
                break;
            }
            Some(w) => result.why_not = Some(w),
        }
    }
    Ok((result, rollouts))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn turned(turn: f64) -> Motion {
        Motion { dx: 1.0, dy: 0.0, turn, max_height: 1.0, valid: true }
    }

    #[test]
    fn a_veer_is_kept_only_where_it_turns_within_half_its_aim_and_the_way_it_should() {
        let s = LearnSettings::default();
        assert!(veer_missed(Behaviour::VeerLeft, &[turned(8.0), turned(12.0)], &s).is_none());
        assert!(veer_missed(Behaviour::VeerLeft, &[turned(2.0), turned(4.0)], &s).is_some());
        assert!(veer_missed(Behaviour::VeerRight, &[turned(10.0)], &s).is_some());
        assert!(veer_missed(Behaviour::VeerRight, &[turned(-14.0)], &s).is_none());
        assert!(veer_missed(Behaviour::Forward, &[turned(40.0)], &s).is_none(), "not a veer");
    }

    #[test]
    fn a_low_crawl_that_rises_above_the_low_height_is_refused_and_nothing_else_is() {
        let s = LearnSettings { low_height: 1.1, ..LearnSettings::default() };
        let at = |h: f64| Motion { dx: 0.0, dy: 1.0, turn: 0.0, max_height: h, valid: true };
        assert!(too_high(Behaviour::LowSidewaysLeft, &[at(1.1), at(1.14)], &s).is_none());
        let why = too_high(Behaviour::LowSidewaysRight, &[at(1.1), at(1.2)], &s).unwrap();
        assert!(why.contains("rises to 1.20 u") && why.contains("low height 1.10 u"), "{why}");
        assert!(too_high(Behaviour::Low, &[at(1.3)], &s).is_some());
        assert!(too_high(Behaviour::SidewaysLeft, &[at(2.3)], &s).is_none(), "not a low crawl");
    }
}
