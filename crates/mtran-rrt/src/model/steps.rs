//! The lattice the model planner searches: which of the model's steps are searched from each
//! situation (its motion primitives), what each costs, where a state's mode comes from, and
//! which steps were seen to collide where (the cell key of a ban).

use super::roles::{Follows, MotionModel, Prediction, Rect};
use super::world::HEIGHT_MARGIN;
use super::{MERGE_CELL, MERGE_HEADING_DEG, MERGE_HEIGHT};
use super::{TRUSTED_SHARE, TRUSTED_SPREAD};
use crate::lattice::{LatticeSettings, Primitive, cell_key, limits_of};
use crate::settings::ModelSettings;
use rustc_hash::FxHashSet;
use std::collections::HashMap;

/// The lattice's mode of the start: no input has acted yet. After input `l` the mode is
/// `1 + l`.
pub const START_MODE: usize = 0;

/// The mode of a state reached by `input`.
pub fn mode_after(input: usize) -> usize {
    1 + input
}

/// A lattice cell (x, y, heading), a mode and an input: a step seen to collide from there.
pub(super) type BanKey = ((i64, i64, i64, usize), usize);

/// A cell of mean motions (forward, left, turn), a height band and the situation led to: of
/// the primitives in one cell only the least spread is searched.
type MotionCell = (i64, i64, i64, i64, usize);

/// Whether a prediction moves the robot enough to be worth a step of its own.
fn moves(p: &Prediction) -> bool {
    p.motion[0].hypot(p.motion[1]) >= 0.1 || p.motion[2].abs() >= 3.0
}

/// Whether a prediction is trusted: valid in every sample, and spread little for how far
/// it goes (at most [`TRUSTED_SPREAD`] plus [`TRUSTED_SHARE`] of its length).
pub(super) fn trusted(p: &Prediction) -> bool {
    p.valid_fraction >= 1.0 && p.spread <= TRUSTED_SPREAD + TRUSTED_SHARE * p.motion[0].hypot(p.motion[1])
}

/// Whether a prediction is searched once the walk has loosened the trust rule
/// ([`Steps::loosen`]): valid in every sample, however far the samples spread.
fn valid_always(p: &Prediction) -> bool {
    p.valid_fraction >= 1.0
}

/// How far a rectangle in the robot's frame reaches to the farther side, u.
pub(super) fn half_width(r: &Rect) -> f64 {
    f64::from(r[2].abs().max(r[3].abs()))
}

/// The share of the searched steps that move less than the pace [`derived_weight`] takes.
const PACE_QUANTILE: f64 = 0.75;

/// The weight of weighted A* that [`ModelSettings::weight`] 0 asks for: the fastest step's
/// length `vmax`, at whose pace the heuristic prices the way to the goal, over the pace paths
/// keep up, taken as the length that three quarters of the `primitives` (each situation's
/// first steps) do not exceed; within 1..=100. The heuristic underestimates a path's time
/// by about that ratio, so the weight keeps the search's greed the same for an input set of
/// a few fast strides among many small moves (Table I with the evolved set: 8.2) and for one
/// of similar steps (Table I alone: 2.5).
pub fn derived_weight<'a>(primitives: impl Iterator<Item = &'a Primitive>, vmax: f64) -> f64 {
    let mut lengths: Vec<f64> = primitives.map(|p| p.motion[0].hypot(p.motion[1])).collect();
    if lengths.is_empty() {
        return 1.0;
    }
    lengths.sort_by(f64::total_cmp);
    let pace = lengths[((lengths.len() - 1) as f64 * PACE_QUANTILE).round() as usize];
    if pace > 0.0 { (vmax / pace).clamp(1.0, 100.0) } else { 1.0 }
}

/// The model and the lattice made of it. Modes are the start ([`START_MODE`]) and "after
/// input `l`" ([`mode_after`]): from there an input `i != l` is predicted from the situation
/// `l` leads to, and `l` itself (held again) by its repeat prediction. States merge per
/// situation.
pub(super) struct Steps<M> {
    pub(super) model: M,
    /// Per situation, the primitives searched.
    pub(super) primitives: Vec<Vec<Primitive>>,
    /// Per `(situation, input)`, situation-major, the current prediction.
    preds: Vec<Option<Prediction>>,
    /// Per input, the current prediction of it held again.
    repeat_preds: Vec<Option<Prediction>>,
    /// Per input, the situation it leads to.
    next: Vec<usize>,
    /// Steps seen to collide.
    banned: FxHashSet<BanKey>,
    /// [`crate::Lattice::limits`] of every primitive.
    pub(super) limits: (f64, f64, f64),
    /// The lattice's cells (and weight, budget) and the switching cost.
    lattice: LatticeSettings,
    switch_cost: f64,
    /// Whether the weight is derived from the steps ([`ModelSettings::weight`] 0).
    derived: bool,
    /// Whether the world has overhead obstacles (steps are told apart by height too).
    overhead: bool,
    /// Whether the trust rule is loosened ([`Steps::loosen`]).
    loose: bool,
}

/// The directions of [`Steps::support`]: every 5 degrees.
pub(super) const SUPPORT_DIRECTIONS: usize = 72;

impl<M: MotionModel> Steps<M> {
    /// The lattice of `model` with the model planner's `settings` (cells, switching cost);
    /// `overhead`: whether the world has overhead obstacles (steps are then told apart by
    /// height too).
    pub(super) fn new(model: M, overhead: bool, settings: &ModelSettings) -> Self {
        let n = model.inputs();
        let next: Vec<usize> = (0..n).map(|i| model.situation_after(i)).collect();
        let preds = (0..model.situations() * n).map(|e| model.predict(e / n, e % n, Follows::Other)).collect();
        let repeat_preds = (0..n).map(|i| model.predict(next[i], i, Follows::Itself)).collect();
        let mut s = Steps {
            model,
            primitives: Vec::new(),
            preds,
            repeat_preds,
            next,
            banned: FxHashSet::default(),
            limits: (1.0, 1.0, 1.0),
            lattice: LatticeSettings {
                weight: settings.weight,
                cell: settings.cell,
                heading_cell_deg: settings.heading_cell_deg,
                max_expansions: settings.max_expansions,
            },
            switch_cost: settings.switch_cost,
            derived: settings.weight == 0.0,
            overhead,
            loose: false,
        };
        s.primitives = s.select_primitives(overhead);
        s.refresh_limits();
        if settings.weight == 0.0 {
            s.derive_weight();
        }
        s
    }

    /// The weight [`derived_weight`] gives the steps searched: the input set's own steps, not
    /// told apart by height, so that the weight follows the set, not the obstacles of one
    /// world.
    fn derive_weight(&mut self) {
        let flat = self.overhead.then(|| self.select_primitives(false));
        let steps = flat.as_ref().unwrap_or(&self.primitives);
        self.lattice.weight = derived_weight(steps.iter().flatten(), self.limits.0);
    }

    /// The lattice settings the searches run with (the weight resolved: see
    /// [`derived_weight`]).
    pub(super) fn lattice(&self) -> &LatticeSettings {
        &self.lattice
    }

    /// Whether a prediction is searched: [`trusted`], or once the walk has loosened the rule,
    /// valid in every sample.
    pub(super) fn admits(&self, p: &Prediction) -> bool {
        if self.loose { valid_always(p) } else { trusted(p) }
    }

    /// The share of the inputs with a held step (the input repeated from where it ends)
    /// whose held step is [`trusted`]; 1 where no input has one.
    pub(super) fn trusted_hold_share(&self) -> f64 {
        let held = self.repeat_preds.iter().flatten();
        let (n, kept) = held.fold((0, 0), |(n, k), p| (n + 1, k + usize::from(trusted(p))));
        if n == 0 { 1.0 } else { kept as f64 / n as f64 }
    }

    /// How many primitives the lattice holds in all its modes.
    pub(super) fn primitive_count(&self) -> usize {
        self.primitives.iter().map(Vec::len).sum()
    }

    /// Loosens the trust rule for the rest of the walk: every step valid in all its samples
    /// is searched, however far they spread (the clearance check still charges the spread);
    /// a derived weight is derived again from them.
    /// `false` where it was loose already or no step is added by it.
    pub(super) fn loosen(&mut self) -> bool {
        if self.loose {
            return false;
        }
        let before = self.primitive_count();
        self.set_loose(true);
        if self.derived {
            self.derive_weight();
        }
        self.primitives.iter().map(Vec::len).sum::<usize>() > before
            || (0..self.model.inputs()).any(|l| self.repeat_preds[l].is_some_and(|p| !trusted(&p) && valid_always(&p)))
    }

    /// Prepares the steps for another walk of the same run: the trust rule as at the start
    /// (not loosened) and the searches weighted `weight`; gives back the weight and whether
    /// it was derived, for [`Steps::restore_weight`]. What the model learnt and the steps
    /// banned stay.
    pub(super) fn reweight(&mut self, weight: f64) -> (f64, bool) {
        if self.loose {
            self.set_loose(false);
        }
        let saved = (self.lattice.weight, self.derived);
        (self.lattice.weight, self.derived) = (weight, false);
        saved
    }

    /// Sets the trust rule (`loose`: every step valid in all its samples is searched) and
    /// selects the primitives and limits again by it.
    fn set_loose(&mut self, loose: bool) {
        self.loose = loose;
        self.primitives = self.select_primitives(self.overhead);
        self.refresh_limits();
    }

    /// Puts back the weight [`Steps::reweight`] gave back.
    pub(super) fn restore_weight(&mut self, (weight, derived): (f64, bool)) {
        (self.lattice.weight, self.derived) = (weight, derived);
    }

    /// Whether the trust rule has been loosened.
    pub(super) fn is_loose(&self) -> bool {
        self.loose
    }

    /// The fastest step searched ([`Steps::admits`]) whose highest point passes under
    /// `underside`.
    pub(super) fn low_speed(&self, underside: f64) -> f64 {
        self.low_speed_by(underside, &|p| self.admits(p))
    }

    /// The fastest step that `rule` admits whose highest point passes under `underside`.
    fn low_speed_by(&self, underside: f64, rule: &dyn Fn(&Prediction) -> bool) -> f64 {
        self.preds
            .iter()
            .chain(self.repeat_preds.iter())
            .flatten()
            .filter(|p| rule(p) && p.max_height + HEIGHT_MARGIN < underside)
            .map(|p| p.motion[0].hypot(p.motion[1]))
            .fold(0.0, f64::max)
    }

    /// How far the steps the search may take (every situation's, and each input held) move
    /// the robot along each direction of its own frame, per step: at [`SUPPORT_DIRECTIONS`]
    /// directions evenly round from straight ahead (counterclockwise), the most any one step
    /// moves along it, never less than 0; only the steps whose highest point passes under
    /// `underside` (infinite: in the open). A robot cannot move along a direction faster than
    /// this without turning, whatever steps it combines (the bound of a convex hull).
    pub(super) fn support(&self, underside: f64) -> Vec<f64> {
        let steps: Vec<[f64; 2]> = self
            .preds
            .iter()
            .chain(self.repeat_preds.iter())
            .flatten()
            .filter(|p| self.admits(p) && p.max_height + HEIGHT_MARGIN < underside)
            .map(|p| [p.motion[0], p.motion[1]])
            .collect();
        (0..SUPPORT_DIRECTIONS)
            .map(|k| {
                let (s, c) = (k as f64 * std::f64::consts::TAU / SUPPORT_DIRECTIONS as f64).sin_cos();
                steps.iter().map(|m| m[0] * c + m[1] * s).fold(0.0, f64::max)
            })
            .collect()
    }

    /// The fastest step valid in all its samples (however far they spread) whose highest
    /// point passes under `underside`: [`Steps::low_speed`] as a loosened walk would see it.
    pub(super) fn low_speed_valid(&self, underside: f64) -> f64 {
        self.low_speed_by(underside, &valid_always)
    }

    /// The primitives of each situation: the predictions searched ([`Steps::admits`]) that move the
    /// robot or change its situation; of those whose mean motions fall in the same small cell
    /// ([`MERGE_CELL`], [`MERGE_HEADING_DEG`]; with overhead obstacles about, the same band of
    /// [`MERGE_HEIGHT`]) the one with the smallest spread.
    fn select_primitives(&self, overhead: bool) -> Vec<Vec<Primitive>> {
        let n = self.model.inputs();
        let dt = self.model.step_duration();
        (0..self.model.situations())
            .map(|c| {
                let mut best: HashMap<MotionCell, (f64, usize)> = HashMap::new();
                for i in 0..n {
                    let Some(p) = self.preds[c * n + i].filter(|p| self.admits(p)) else { continue };
                    if !moves(&p) && self.next[i] == c {
                        continue;
                    }
                    let [f, l, t] = p.motion;
                    let band = if overhead { (p.max_height / MERGE_HEIGHT).floor() as i64 } else { 0 };
                    let key = (
                        (f / MERGE_CELL).round() as i64,
                        (l / MERGE_CELL).round() as i64,
                        (t / MERGE_HEADING_DEG).round() as i64,
                        band,
                        self.next[i],
                    );
                    let e = best.entry(key).or_insert((p.spread, i));
                    if p.spread < e.0 {
                        *e = (p.spread, i);
                    }
                }
                let mut chosen: Vec<usize> = best.values().map(|&(_, i)| i).collect();
                chosen.sort_unstable();
                chosen
                    .into_iter()
                    .map(|i| Primitive {
                        input: i,
                        next: mode_after(i),
                        motion: self.preds[c * n + i].expect("selected").motion,
                        cost: dt * (1.0 + self.switch_cost),
                    })
                    .collect()
            })
            .collect()
    }

    /// The rectangle of the bodies every searched step covers at its start (the
    /// intersection of their first snapshots), in the robot's frame; `None` where there is
    /// no such step or the rectangles do not meet.
    pub(super) fn body(&self) -> Option<Rect> {
        let n = self.model.inputs();
        let mut body: Option<Rect> = None;
        for s in 0..self.model.situations() {
            for i in 0..n {
                if !self.preds[s * n + i].is_some_and(|p| self.admits(&p)) {
                    continue;
                }
                let Some(r) = self.model.swept(s, i, Follows::Other).first() else { continue };
                body = Some(body.map_or(*r, |b| [b[0].max(r[0]), b[1].min(r[1]), b[2].max(r[2]), b[3].min(r[3])]));
            }
        }
        body.filter(|b| b[0] <= b[1] && b[2] <= b[3])
    }

    /// The robot's footprint in each situation that has an admitted step: the rectangle of
    /// the admitted steps' start snapshots (their union).
    pub(super) fn bodies(&self) -> Vec<Rect> {
        let n = self.model.inputs();
        (0..self.model.situations())
            .filter_map(|s| {
                (0..n)
                    .filter(|&i| self.preds[s * n + i].is_some_and(|p| self.admits(&p)))
                    .filter_map(|i| self.model.swept(s, i, Follows::Other).first().copied())
                    .reduce(|a, b| [a[0].min(b[0]), a[1].max(b[1]), a[2].min(b[2]), a[3].max(b[3])])
            })
            .collect()
    }

    /// The robot's footprint in its narrowest stance: of [`Steps::bodies`], the one least
    /// wide from the robot's centre to its farther side.
    pub(super) fn narrowest_body(&self) -> Option<Rect> {
        self.bodies().into_iter().min_by(|a, b| half_width(a).total_cmp(&half_width(b)))
    }

    /// Recomputes the limits the heuristic divides by (after learning).
    pub(super) fn refresh_limits(&mut self) {
        let repeats: Vec<Primitive> = (0..self.model.inputs()).filter_map(|i| self.repeat_primitive(i)).collect();
        self.limits = limits_of(self.primitives.iter().flatten().chain(repeats.iter()));
    }

    /// The situation of a lattice mode.
    pub(super) fn situation(&self, mode: usize) -> usize {
        if mode == START_MODE { 0 } else { self.next[mode - 1] }
    }

    /// The edge holding input `l` again, if its repeat prediction is searched
    /// ([`Steps::admits`]) and moves.
    pub(super) fn repeat_primitive(&self, l: usize) -> Option<Primitive> {
        let p = self.repeat_preds[l].filter(|p| self.admits(p) && moves(p))?;
        Some(Primitive { input: l, next: mode_after(l), motion: p.motion, cost: self.model.step_duration() })
    }

    /// Whether a step of `input` from `mode` holds the previous input.
    pub(super) fn follows(mode: usize, input: usize) -> Follows {
        if mode == mode_after(input) { Follows::Itself } else { Follows::Other }
    }

    /// The prediction a step is checked with and its swept footprint: the repeat prediction
    /// when it holds the previous input, else the prediction from the previous input's
    /// situation.
    pub(super) fn prediction_of(&self, mode: usize, input: usize) -> (Option<Prediction>, &[Rect]) {
        let s = self.situation(mode);
        let follows = Self::follows(mode, input);
        let pred = match follows {
            Follows::Itself => self.repeat_preds[input],
            Follows::Other => self.preds[s * self.model.inputs() + input],
        };
        (pred, self.model.swept(s, input, follows))
    }

    /// Appends the edges out of `mode` to `out`: the primitives of its situation but the
    /// input it arrived by, and that input held again.
    pub(super) fn edges(&self, mode: usize, out: &mut Vec<Primitive>) {
        let l = mode.checked_sub(1);
        out.extend(self.primitives[self.situation(mode)].iter().filter(|p| Some(p.input) != l));
        if let Some(r) = l.and_then(|l| self.repeat_primitive(l)) {
            out.push(r);
        }
    }

    /// The key of a step of `input` from `pose` in `mode`, for bans: the pose's lattice
    /// cell (the same cell key the search merges states by), the mode and the input.
    pub(super) fn ban_key(&self, pose: [f64; 3], mode: usize, input: usize) -> BanKey {
        (cell_key(pose, mode, &self.lattice), input)
    }

    /// Whether that step was seen to collide.
    pub(super) fn is_banned(&self, pose: [f64; 3], mode: usize, input: usize) -> bool {
        !self.banned.is_empty() && self.banned.contains(&self.ban_key(pose, mode, input))
    }

    /// Bans a step seen to collide.
    pub(super) fn ban(&mut self, key: BanKey) {
        self.banned.insert(key);
    }

    /// Teaches the model a step seen executed and refreshes what depends on it: the step's
    /// primitive takes the new mean motion, or leaves the lattice once a sample of it was
    /// invalid (a step that tipped from a place is not tried from there again and again; a
    /// step that only spread further stays, as it was chosen).
    pub(super) fn learn(&mut self, mode: usize, input: usize, observation: &M::Observation) {
        let follows = Self::follows(mode, input);
        let s = self.situation(mode);
        self.model.learn(s, input, follows, observation);
        // Both predictions of the input are refreshed: a model may learn them from the same
        // samples (M-TRAN's keeps them apart, so there one of the two stays as it was).
        self.repeat_preds[input] = self.model.predict(self.next[input], input, Follows::Itself);
        let e = s * self.model.inputs() + input;
        self.preds[e] = self.model.predict(s, input, Follows::Other);
        match self.preds[e].filter(valid_always) {
            Some(p) => {
                for prim in self.primitives[s].iter_mut().filter(|q| q.input == input) {
                    prim.motion = p.motion;
                }
            }
            // Chosen again: another input of the same motion cell may take its place.
            None => self.primitives[s] = self.select_primitives(self.overhead).swap_remove(s),
        }
    }
}
