//! The goal-biased kinodynamic RRT (LaValle and Kuffner; the paper's Fig. 9 with `GEN_STATE`).

use crate::roles::{Goal, InputContext, Outcome, StatePropagator, StateValidityChecker, Stop, Termination};
use crate::space::{Key, StateSpace, dist2};
use crate::tree::NearestTree;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::{Duration, Instant};

/// Planner settings.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PlannerSettings {
    /// Duration each input is held for, s.
    pub dt: f64,
    /// Candidate inputs tried per extension (`K`); all of them when the set has `K` or fewer.
    pub candidates: usize,
    /// Probability of steering toward the goal instead of a uniform sample.
    pub goal_bias: f64,
    /// The seed every random choice derives from.
    pub seed: u64,
    /// Worker threads for the candidate rollouts (`None`: rayon's global pool). The result does
    /// not depend on it.
    pub threads: Option<usize>,
    /// How many of the `K` candidates are chosen by the learned input model instead of at
    /// random: the inputs whose average motion so far, made from the nearest vertex, is
    /// predicted to end nearest the target (see [`Rrt`]). 0 draws them all at random, as the
    /// paper does; at least one is always drawn at random.
    pub guided: usize,
    /// Add every valid candidate to the tree (`true`), not only the one ending nearest the
    /// target.
    pub keep_all: bool,
    /// Dynamic domain (Yershova et al., 2005), in key units: a vertex whose candidates were
    /// all invalid is from then on extended only toward targets within this distance of it;
    /// targets beyond it are drawn again. It stops a vertex pressed against an obstacle from
    /// winning the Voronoi region behind the obstacle over and over. 0 turns it off (the
    /// paper's planner).
    pub dynamic_domain: f64,
    /// Connect (RRT-Connect's greedy extension, kinodynamic): after an extension, extend the
    /// new vertex toward the same target again, up to this many more times, while each step
    /// ends nearer the target. 0 extends once per iteration (the paper's planner).
    pub connect: usize,
}

/// Redraws of a target per iteration before the last one is taken anyway.
const MAX_DRAWS: usize = 1000;

impl Default for PlannerSettings {
    fn default() -> Self {
        Self {
            dt: 2.0,
            candidates: 8,
            goal_bias: 0.05,
            seed: 0,
            threads: None,
            guided: 0,
            keep_all: false,
            dynamic_domain: 0.0,
            connect: 0,
        }
    }
}

/// How planning ended (OMPL's `PlannerStatus`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum PlannerStatus {
    /// A node inside the goal region was reached.
    Exact,
    /// Stopped first; the path ends at the node nearest the goal, this far from it.
    Approximate {
        /// Goal distance of the path's last node.
        distance: f64,
    },
    /// Stopped before the tree grew beyond its start.
    Timeout,
    /// The start state is not valid.
    InvalidStart,
    /// The goal lies outside the state space's bounds.
    InvalidGoal,
}

impl PlannerStatus {
    /// A short name: `exact`, `approximate`, `timeout`, `invalid_start`, `invalid_goal`.
    pub fn name(&self) -> &'static str {
        match self {
            PlannerStatus::Exact => "exact",
            PlannerStatus::Approximate { .. } => "approximate",
            PlannerStatus::Timeout => "timeout",
            PlannerStatus::InvalidStart => "invalid_start",
            PlannerStatus::InvalidGoal => "invalid_goal",
        }
    }
}

/// One vertex of the explored tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Vertex<S> {
    /// The state.
    pub state: S,
    /// Its parent (`None` for the start).
    pub parent: Option<usize>,
    /// Index of the input that led here from the parent.
    pub input: Option<usize>,
}

/// The explored tree (OMPL's `PlannerData`): vertices; each non-root vertex's edge from its
/// parent carries the input that made it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlannerData<S> {
    /// Vertices; 0 is the start.
    pub vertices: Vec<Vertex<S>>,
}

impl<S> PlannerData<S> {
    /// Edges as `(parent, child, input)`.
    pub fn edges(&self) -> impl Iterator<Item = (usize, usize, usize)> + '_ {
        self.vertices.iter().enumerate().filter_map(|(i, v)| Some((v.parent?, i, v.input?)))
    }

    /// Vertex indices from the start to `end`.
    pub fn path_to(&self, end: usize) -> Vec<usize> {
        let mut path = vec![end];
        let mut at = end;
        while let Some(p) = self.vertices[at].parent {
            path.push(p);
            at = p;
        }
        path.reverse();
        path
    }
}

/// What a run of the planner produced besides its tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Solution {
    /// How it ended.
    pub status: PlannerStatus,
    /// Which condition stopped it (`None` for an invalid start or goal).
    pub stop: Option<Stop>,
    /// Vertex indices of the path, start first (empty for an invalid start or goal).
    pub path: Vec<usize>,
    /// Iterations run.
    pub iterations: usize,
    /// Propagations (rollouts) made.
    pub rollouts: usize,
    /// Extensions whose candidates were all invalid.
    pub trapped: usize,
    /// Wall time.
    pub elapsed: Duration,
    /// Wall time spent in propagations (summed over the parallel batches' wall time).
    pub propagation_time: Duration,
}

/// A snapshot handed to a progress callback after every iteration.
#[derive(Clone, Copy, Debug)]
pub struct Progress {
    /// Iterations so far.
    pub iterations: usize,
    /// Vertices in the tree.
    pub nodes: usize,
    /// Propagations so far.
    pub rollouts: usize,
    /// Smallest goal distance so far.
    pub best_distance: f64,
    /// Wall time so far.
    pub elapsed: Duration,
}

/// A kinodynamic RRT over a discrete input set.
///
/// Each iteration draws a target key uniformly in the bounds (the goal's with probability
/// `goal_bias`), finds the nearest vertex in a kd-tree of keys, draws `K` distinct candidate
/// inputs, propagates each from that vertex for `dt` in parallel, drops the invalid ones and
/// keeps the one ending nearest the target (or, with `keep_all`, every valid one). Every random
/// choice of iteration `i` comes from a generator seeded by `(seed, i)`, and the candidates'
/// outcomes are reduced in candidate order, so the tree is identical for any number of threads.
///
/// **Beyond the paper's planner** (all off by default): `keep_all` adds every valid candidate;
/// `dynamic_domain` (Yershova et al., 2005) gives a vertex whose candidates were all invalid a
/// finite radius, and a target farther than that from its nearest vertex is drawn again (up to
/// 1000 draws); `connect` extends the newest vertex toward the same target again, up to that
/// many more times, while each extension ends nearer the target (the kinodynamic form of
/// RRT-Connect's greedy step).
///
/// **Input model.** Every valid propagation is also a lesson: the planner keeps, per input, the
/// mean of the motions it made ([`StateSpace::motion`]: for the plane, the displacement and
/// turn in the start state's own frame). With `guided = G > 0`, `G` of the `K` candidates are
/// the inputs already tried whose mean motion, made from the nearest vertex
/// ([`StateSpace::apply`]), is predicted to end nearest the target; the other `K - G` are drawn
/// at random, so every input keeps being tried and the model keeps learning. With a
/// [`Rrt::context`], the means are kept per context label (an input's mean from the nearest
/// vertex's label is used when it has one, its mean over all labels otherwise), and so are the
/// invalid propagations: an input that was invalid from a label more often than valid is not
/// chosen from that label again (it can still come up among the random ones). An input
/// already propagated from a vertex is not chosen for it again (a propagation is
/// deterministic). The prediction only orders the candidates: every vertex still comes from a
/// real propagation. The model is updated after each batch in candidate order, so it too is
/// the same for any number of threads.
pub struct Rrt<'a, S, I, const D: usize> {
    /// The state space.
    pub space: &'a dyn StateSpace<S, D>,
    /// The input set.
    pub inputs: &'a [I],
    /// The propagator.
    pub propagator: &'a dyn StatePropagator<S, I>,
    /// The goal region.
    pub goal: &'a dyn Goal<S, D>,
    /// Checks the start state, if given.
    pub validity: Option<&'a dyn StateValidityChecker<S>>,
    /// Labels states for the input model (`None`: one label for all).
    pub context: Option<&'a dyn InputContext<S>>,
    /// Settings.
    pub settings: PlannerSettings,
}

impl<S: Clone + Send + Sync, I: Sync, const D: usize> Rrt<'_, S, I, D> {
    /// Plans from `start` until the goal or `termination`.
    pub fn solve(&self, start: S, termination: &Termination) -> (Solution, PlannerData<S>) {
        self.solve_with_progress(start, termination, &mut |_| {})
    }

    /// [`Rrt::solve`], calling `progress` after every iteration.
    pub fn solve_with_progress(
        &self,
        start: S,
        termination: &Termination,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<S>) {
        let pool = self.settings.threads.map(|n| {
            rayon::ThreadPoolBuilder::new().num_threads(n.max(1)).build().expect("a thread pool can be built")
        });
        match &pool {
            Some(p) => p.install(|| self.run(start, termination, progress)),
            None => self.run(start, termination, progress),
        }
    }

    fn run(
        &self,
        start: S,
        termination: &Termination,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<S>) {
        let t0 = Instant::now();
        let mut sol = Solution {
            status: PlannerStatus::Timeout,
            stop: None,
            path: vec![],
            iterations: 0,
            rollouts: 0,
            trapped: 0,
            elapsed: Duration::ZERO,
            propagation_time: Duration::ZERO,
        };
        let goal_key = self.goal.target();
        if !self.space.contains(&goal_key) {
            sol.status = PlannerStatus::InvalidGoal;
            return (sol, PlannerData { vertices: vec![Vertex { state: start, parent: None, input: None }] });
        }
        if self.validity.is_some_and(|v| !v.is_valid(&start)) || self.inputs.is_empty() {
            sol.status = PlannerStatus::InvalidStart;
            return (sol, PlannerData { vertices: vec![Vertex { state: start, parent: None, input: None }] });
        }
        let start_key = self.space.key(&start);
        let mut best = (self.goal.distance(&start, &start_key), 0usize);
        let solved_at_start = self.goal.is_satisfied(&start, &start_key);
        let mut data = PlannerData { vertices: vec![Vertex { state: start, parent: None, input: None }] };
        let mut tree = NearestTree::new();
        tree.add(&start_key, 0);
        if solved_at_start {
            sol.status = PlannerStatus::Exact;
            sol.stop = Some(Stop::Solved);
            sol.path = vec![0];
            sol.elapsed = t0.elapsed();
            return (sol, data);
        }
        let n_inputs = self.inputs.len();
        let k = self.settings.candidates.max(1);
        let guided = self.settings.guided.min(k - 1);
        let mut model = InputModel::<D>::new(n_inputs);
        // Dynamic-domain radius of each vertex (infinite until it is trapped).
        let mut radius = vec![f64::INFINITY];
        // Inputs already propagated from each vertex (kept when `guided > 0`).
        let mut tried: Vec<Vec<u32>> = vec![Vec::new()];
        loop {
            if let Some(stop) = termination.check(sol.iterations, t0) {
                sol.stop = Some(stop);
                break;
            }
            let mut rng = ChaCha8Rng::seed_from_u64(self.settings.seed);
            rng.set_stream(sol.iterations as u64);
            sol.iterations += 1;
            // Dynamic domain: a target whose nearest vertex has a finite radius (it was trapped
            // before) and lies beyond it is redrawn, up to a bound.
            let (mut target, mut near) = (goal_key, 0);
            for _ in 0..MAX_DRAWS {
                target = if rng.random_bool(self.settings.goal_bias.clamp(0.0, 1.0)) {
                    goal_key
                } else {
                    self.space.sample(&mut rng)
                };
                near = tree.nearest(&target);
                let r = radius[near];
                if r.is_infinite() || dist2(&self.space.key(&data.vertices[near].state), &target) <= r * r {
                    break;
                }
            }
            let mut reached = false;
            let mut steps = 0;
            let mut near_d = dist2(&self.space.key(&data.vertices[near].state), &target);
            loop {
                let from = &data.vertices[near].state;
                // The context only serves the input model.
                let ctx = if guided > 0 { self.context.map_or(0, |c| c.context(from)) } else { 0 };
                let candidates: Vec<usize> = if n_inputs <= k {
                    (0..n_inputs).collect()
                } else {
                    let random = rand::seq::index::sample(&mut rng, n_inputs, k).into_vec();
                    if guided == 0 {
                        random
                    } else {
                        let done = &tried[near];
                        let mut chosen = model.best(guided, ctx, done, |m| dist2(&self.space.apply(from, m), &target));
                        let fill: Vec<usize> =
                            random.into_iter().filter(|i| !chosen.contains(i)).take(k - chosen.len()).collect();
                        chosen.extend(fill);
                        chosen
                    }
                };
                if guided > 0 {
                    tried[near].extend(candidates.iter().map(|&i| i as u32));
                }
                let tp = Instant::now();
                let outcomes: Vec<Outcome<S>> = candidates
                    .par_iter()
                    .map(|&i| self.propagator.propagate(from, &self.inputs[i], self.settings.dt))
                    .collect();
                sol.propagation_time += tp.elapsed();
                sol.rollouts += outcomes.len();
                let mut chosen: Option<(f64, usize)> = None;
                let mut keys = Vec::with_capacity(outcomes.len());
                for (c, o) in outcomes.iter().enumerate() {
                    let key = self.space.key(&o.state);
                    keys.push(key);
                    if !o.valid {
                        if guided > 0 {
                            model.observe_invalid(ctx, candidates[c]);
                        }
                        continue;
                    }
                    if guided > 0 {
                        model.observe(ctx, candidates[c], &self.space.motion(from, &o.state));
                    }
                    let d = dist2(&key, &target);
                    if chosen.is_none_or(|(bd, _)| d < bd) {
                        chosen = Some((d, c));
                    }
                }
                let mut best_child = None;
                if let Some((d_best, c_best)) = chosen {
                    for (c, o) in outcomes.into_iter().enumerate() {
                        if !o.valid || !(self.settings.keep_all || c == c_best) {
                            continue;
                        }
                        let key = keys[c];
                        let id = data.vertices.len();
                        let here = self.goal.is_satisfied(&o.state, &key);
                        let gd = self.goal.distance(&o.state, &key);
                        if !reached && (gd < best.0 || here) {
                            best = (if here { 0.0 } else { gd }, id);
                        }
                        reached |= here;
                        if c == c_best {
                            best_child = Some((id, d_best));
                        }
                        data.vertices.push(Vertex { state: o.state, parent: Some(near), input: Some(candidates[c]) });
                        tree.add(&key, id);
                        radius.push(f64::INFINITY);
                        tried.push(Vec::new());
                    }
                } else {
                    sol.trapped += 1;
                    if self.settings.dynamic_domain > 0.0 {
                        radius[near] = self.settings.dynamic_domain;
                    }
                }
                // Connect: keep extending toward the same target while each step gets nearer.
                steps += 1;
                match best_child {
                    Some((id, d))
                        if !reached
                            && steps <= self.settings.connect
                            && d < near_d
                            && termination.check(sol.iterations, t0).is_none() =>
                    {
                        (near, near_d) = (id, d);
                    }
                    _ => break,
                }
            }
            progress(&Progress {
                iterations: sol.iterations,
                nodes: data.vertices.len(),
                rollouts: sol.rollouts,
                best_distance: best.0,
                elapsed: t0.elapsed(),
            });
            if reached {
                sol.status = PlannerStatus::Exact;
                sol.stop = Some(Stop::Solved);
                break;
            }
        }
        if sol.status != PlannerStatus::Exact {
            sol.status =
                if best.1 == 0 { PlannerStatus::Timeout } else { PlannerStatus::Approximate { distance: best.0 } };
        }
        sol.path = data.path_to(best.1);
        sol.elapsed = t0.elapsed();
        (sol, data)
    }
}

/// The mean motion of each input over its valid propagations so far, over all contexts and
/// per context.
struct InputModel<const D: usize> {
    all: Vec<Mean<D>>,
    by_context: std::collections::HashMap<(u64, usize), Mean<D>>,
    tried: Vec<usize>,
}

#[derive(Clone, Copy)]
struct Mean<const D: usize> {
    sum: Key<D>,
    /// Valid rollouts summed.
    n: u32,
    /// Invalid rollouts (kept per context only).
    fails: u32,
}

impl<const D: usize> Mean<D> {
    const EMPTY: Self = Self { sum: [0.0; D], n: 0, fails: 0 };

    fn add(&mut self, m: &Key<D>) {
        self.n += 1;
        for (s, x) in self.sum.iter_mut().zip(m) {
            *s += x;
        }
    }

    fn mean(&self) -> Key<D> {
        let n = f64::from(self.n);
        std::array::from_fn(|j| self.sum[j] / n)
    }
}

impl<const D: usize> InputModel<D> {
    fn new(n: usize) -> Self {
        Self { all: vec![Mean::EMPTY; n], by_context: Default::default(), tried: Vec::new() }
    }

    fn observe(&mut self, context: u64, input: usize, motion: &Key<D>) {
        if self.all[input].n == 0 {
            self.tried.push(input);
        }
        self.all[input].add(motion);
        self.by_context.entry((context, input)).or_insert(Mean::EMPTY).add(motion);
    }

    fn observe_invalid(&mut self, context: u64, input: usize) {
        self.by_context.entry((context, input)).or_insert(Mean::EMPTY).fails += 1;
    }

    /// Up to `n` tried inputs not in `exclude` with the smallest `score` of their mean motion
    /// in `context` (or over all contexts where they have none there), best first (ties to the
    /// lower index). An input that was invalid from `context` more often than valid is left out.
    fn best(&self, n: usize, context: u64, exclude: &[u32], score: impl Fn(&Key<D>) -> f64) -> Vec<usize> {
        let mut scored: Vec<(f64, usize)> = self
            .tried
            .iter()
            .filter(|&&i| !exclude.contains(&(i as u32)))
            .filter_map(|&i| match self.by_context.get(&(context, i)) {
                Some(m) if m.fails > m.n => None,
                Some(m) if m.n > 0 => Some((score(&m.mean()), i)),
                _ => Some((score(&self.all[i].mean()), i)),
            })
            .filter(|(s, _)| s.is_finite())
            .collect();
        let by = |a: &(f64, usize), b: &(f64, usize)| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1));
        if scored.len() > n {
            scored.select_nth_unstable_by(n, by);
            scored.truncate(n);
        }
        scored.sort_by(by);
        scored.into_iter().map(|(_, i)| i).collect()
    }
}
