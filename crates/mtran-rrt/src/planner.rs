//! The goal-biased kinodynamic RRT (LaValle and Kuffner; the paper's Fig. 9 with `GEN_STATE`).

use crate::data::{PlannerData, PlannerStatus, Progress, Solution, Vertex};
use crate::roles::{Goal, InputContext, Outcome, StatePropagator, StateValidityChecker, Stop, Termination};
use crate::sampler::{Candidates, DirectedInputSampler};
use crate::settings::PlannerSettings;
use crate::space::{Key, StateSpace, dist2};
use crate::tree::NearestTree;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use std::time::{Duration, Instant};

/// Redraws of a target per iteration before the last one is taken anyway.
const MAX_DRAWS: usize = 1000;

/// A kinodynamic RRT over a discrete input set.
///
/// Each iteration draws a target key uniformly in the bounds (the goal's with probability
/// `goal_bias`), finds the nearest vertex in a kd-tree of keys, draws `K` distinct candidate
/// inputs, propagates each from that vertex for `dt` in parallel, drops the invalid ones and
/// keeps the one ending nearest the target (or, with `keep_all`, every valid one). Every random
/// choice of iteration `i` comes from a generator seeded by `(seed, i)`, and the candidates'
/// outcomes are reduced in candidate order, so the tree is identical for any number of threads.
///
/// **Beyond the paper's planner** (all on in [`PlannerSettings::default`], off in
/// [`PlannerSettings::paper`]): `keep_all` adds every valid candidate;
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
///
/// Build one with [`Rrt::new`] and the optional [`Rrt::settings`], [`Rrt::validity`] and
/// [`Rrt::context`]. Each iteration of [`Rrt::solve`] reads: sample a target, find the nearest
/// vertex, choose the candidate inputs (the directed sampler), propagate them, add the result.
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

impl<'a, S, I, const D: usize> Rrt<'a, S, I, D> {
    /// A planner over `space` with `inputs`, `propagator` and `goal`, the default
    /// [`PlannerSettings`], no start check and one input-model context for all states.
    pub fn new(
        space: &'a dyn StateSpace<S, D>,
        inputs: &'a [I],
        propagator: &'a dyn StatePropagator<S, I>,
        goal: &'a dyn Goal<S, D>,
    ) -> Self {
        Self { space, inputs, propagator, goal, validity: None, context: None, settings: PlannerSettings::default() }
    }

    /// With `settings`.
    pub fn settings(mut self, settings: PlannerSettings) -> Self {
        self.settings = settings;
        self
    }

    /// With a check of the start state.
    pub fn validity(mut self, validity: &'a dyn StateValidityChecker<S>) -> Self {
        self.validity = Some(validity);
        self
    }

    /// With context labels for the input model.
    pub fn context(mut self, context: &'a dyn InputContext<S>) -> Self {
        self.context = Some(context);
        self
    }
}

impl<S: Clone + Send + Sync, I: Sync, const D: usize> crate::base::Planner<S> for Rrt<'_, S, I, D> {
    fn name(&self) -> &'static str {
        "RRT"
    }

    fn solve(
        &mut self,
        start: S,
        termination: &Termination,
        events: &mut crate::base::Events<'_>,
    ) -> crate::Planned<S> {
        let (solution, data) = self.solve_with_progress(start, termination, events.progress);
        crate::Planned { solution, data }
    }
}

impl<S: Clone + Send + Sync, I: Sync, const D: usize> Rrt<'_, S, I, D> {
    /// Plans from `start` until the goal or `termination`.
    pub fn solve(&self, start: S, termination: &Termination) -> (Solution, PlannerData<S>) {
        self.solve_with_progress(start, termination, &mut |_| {})
    }

    /// [`Rrt::solve`], calling `progress` after every iteration. The candidate propagations
    /// run in a thread pool of the planner's own ([`PlannerSettings::worker_threads`]), never
    /// rayon's global one, so that the planner also works in a child after `fork`.
    pub fn solve_with_progress(
        &self,
        start: S,
        termination: &Termination,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<S>) {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.settings.worker_threads())
            .build()
            .expect("a thread pool can be built");
        pool.install(|| self.run(start, termination, progress))
    }

    fn run(
        &self,
        start: S,
        termination: &Termination,
        progress: &mut (dyn FnMut(&Progress) + Send),
    ) -> (Solution, PlannerData<S>) {
        let t0 = Instant::now();
        let mut search = match Search::begin(self, start, termination, t0) {
            Ok(search) => search,
            Err(done) => {
                let (mut sol, data) = *done;
                sol.elapsed = t0.elapsed();
                return (sol, data);
            }
        };
        loop {
            if let Some(stop) = termination.check(search.sol.iterations, t0) {
                search.sol.stop = Some(stop);
                break;
            }
            if search.data.vertices.len() >= self.settings.termination.max_nodes {
                search.sol.stop = Some(Stop::Nodes);
                break;
            }
            if search.sol.rollouts >= self.settings.termination.max_rollouts {
                search.sol.stop = Some(Stop::Rollouts);
                break;
            }
            let mut rng = ChaCha8Rng::seed_from_u64(self.settings.termination.seed);
            rng.set_stream(search.sol.iterations as u64);
            search.sol.iterations += 1;
            let (target, mut near) = search.sample_target(&mut rng);
            // Extend toward the target; with connect, keep extending the newest vertex while
            // each step ends nearer the target.
            let mut near_d = dist2(&self.space.key(&search.data.vertices[near].state), &target);
            for step in 1.. {
                let best_child = search.extend(near, &target, &mut rng);
                match best_child {
                    Some((id, d))
                        if !search.reached
                            && search.interrupted.is_none()
                            && step <= self.settings.rrt.connect
                            && d < near_d
                            && termination.check(search.sol.iterations, t0).is_none()
                            && search.sol.rollouts < self.settings.termination.max_rollouts =>
                    {
                        (near, near_d) = (id, d);
                    }
                    _ => break,
                }
            }
            progress(&search.progress(t0));
            if let Some(stop) = search.interrupted {
                search.sol.stop = Some(stop);
                break;
            }
            if search.reached {
                search.sol.status = PlannerStatus::Exact;
                search.sol.stop = Some(Stop::Solved);
                break;
            }
        }
        search.finish(t0)
    }
}

/// The state of one run of [`Rrt::solve`]: the tree, its kd-tree of keys, the dynamic-domain
/// radii, the directed input sampler and the best vertex so far.
struct Search<'r, 'a, S, I, const D: usize> {
    rrt: &'r Rrt<'a, S, I, D>,
    sol: Solution,
    data: PlannerData<S>,
    tree: NearestTree<D>,
    /// Dynamic-domain radius of each vertex (infinite until it is trapped).
    radius: Vec<f64>,
    sampler: DirectedInputSampler<'a, S, D>,
    goal_key: Key<D>,
    /// Goal distance of the best vertex so far (0 once reached), and the vertex.
    best: (f64, usize),
    reached: bool,
    termination: &'r Termination,
    t0: Instant,
    /// Set when the time limit or the cancel flag came during an extension (its batch was
    /// discarded) or the tree reached its node limit: the run ends.
    interrupted: Option<Stop>,
}

impl<'r, 'a, S: Clone + Send + Sync, I: Sync, const D: usize> Search<'r, 'a, S, I, D> {
    /// A tree holding only `start`, or the finished answer when the goal lies outside the
    /// space, the start is invalid, there is no input, or the start is already in the goal.
    fn begin(
        rrt: &'r Rrt<'a, S, I, D>,
        start: S,
        termination: &'r Termination,
        t0: Instant,
    ) -> Result<Self, Box<(Solution, PlannerData<S>)>> {
        let mut sol = Solution {
            status: PlannerStatus::Timeout,
            stop: None,
            path: vec![],
            iterations: 0,
            rollouts: 0,
            trapped: 0,
            elapsed: Duration::ZERO,
            propagation_time: Duration::ZERO,
            reason: None,
        };
        let goal_key = rrt.goal.target();
        let start_key = rrt.space.key(&start);
        let start_in_goal = rrt.goal.is_satisfied(&start, &start_key);
        let best = (rrt.goal.distance(&start, &start_key), 0usize);
        let data = PlannerData::rooted(start);
        if !rrt.space.contains(&goal_key) {
            sol.status = PlannerStatus::InvalidGoal;
            return Err(Box::new((sol, data)));
        }
        if rrt.validity.is_some_and(|v| !v.is_valid(&data.vertices[0].state)) || rrt.inputs.is_empty() {
            sol.status = PlannerStatus::InvalidStart;
            return Err(Box::new((sol, data)));
        }
        if start_in_goal {
            sol.status = PlannerStatus::Exact;
            sol.stop = Some(Stop::Solved);
            sol.path = vec![0];
            return Err(Box::new((sol, data)));
        }
        let mut tree = NearestTree::new();
        tree.add(&start_key, 0);
        let s = &rrt.settings;
        let sampler =
            DirectedInputSampler::new(rrt.space, rrt.context, rrt.inputs.len(), s.rrt.candidates, s.rrt.guided);
        let radius = vec![f64::INFINITY];
        Ok(Self {
            rrt,
            sol,
            data,
            tree,
            radius,
            sampler,
            goal_key,
            best,
            reached: false,
            termination,
            t0,
            interrupted: None,
        })
    }

    /// Samples a target (the goal's key with probability `goal_bias`, else uniform) and finds
    /// its nearest vertex. Dynamic domain: a target beyond the radius of its nearest vertex
    /// (one that was trapped before) is drawn again, up to a bound.
    fn sample_target(&self, rng: &mut ChaCha8Rng) -> (Key<D>, usize) {
        let (mut target, mut near) = (self.goal_key, 0);
        for _ in 0..MAX_DRAWS {
            target = if rng.random_bool(self.rrt.settings.rrt.goal_bias.clamp(0.0, 1.0)) {
                self.goal_key
            } else {
                self.rrt.space.sample(rng)
            };
            near = self.tree.nearest(&target);
            let r = self.radius[near];
            if r.is_infinite() || dist2(&self.rrt.space.key(&self.data.vertices[near].state), &target) <= r * r {
                break;
            }
        }
        (target, near)
    }

    /// One extension of vertex `near` toward `target`: choose the candidate inputs, propagate
    /// them in parallel, and add the valid one ending nearest the target (every valid one with
    /// `keep_all`). Returns the vertex of that nearest one and its squared distance to the
    /// target; `None` when every candidate was invalid (the vertex is trapped) or the batch
    /// was cut by the time limit or the cancel flag.
    fn extend(&mut self, near: usize, target: &Key<D>, rng: &mut ChaCha8Rng) -> Option<(usize, f64)> {
        let rrt = self.rrt;
        // Borrowed, not cloned: the fields below are disjoint from the tree's vertices.
        let from = &self.data.vertices[near].state;
        let candidates = self.sampler.sample_to(from, near, target, rng);
        let tp = Instant::now();
        let outcomes: Vec<Outcome<S>> = candidates
            .inputs
            .par_iter()
            .map(|&i| rrt.propagator.propagate(from, &rrt.inputs[i], rrt.settings.dt))
            .collect();
        self.sol.propagation_time += tp.elapsed();
        self.sol.rollouts += outcomes.len();
        // A limit or a cancel that came during the batch may have cut some propagations short
        // (a propagator may stop early then): the batch is discarded whole, so that what the
        // tree holds does not depend on where the cut fell.
        if let Some(stop) = self.termination.interrupted(self.t0) {
            self.interrupted = Some(stop);
            return None;
        }
        self.sampler.learn(from, &candidates, &outcomes);
        self.add(near, target, &candidates, outcomes)
    }

    /// Adds the outcomes of one extension to the tree (see [`Search::extend`]).
    fn add(
        &mut self,
        near: usize,
        target: &Key<D>,
        candidates: &Candidates,
        outcomes: Vec<Outcome<S>>,
    ) -> Option<(usize, f64)> {
        let rrt = self.rrt;
        let keys: Vec<Key<D>> = outcomes.iter().map(|o| rrt.space.key(&o.state)).collect();
        let mut chosen: Option<(f64, usize)> = None;
        for (c, o) in outcomes.iter().enumerate() {
            let d = dist2(&keys[c], target);
            if o.valid && chosen.is_none_or(|(bd, _)| d < bd) {
                chosen = Some((d, c));
            }
        }
        let Some((d_best, c_best)) = chosen else {
            self.sol.trapped += 1;
            if rrt.settings.rrt.dynamic_domain > 0.0 {
                self.radius[near] = rrt.settings.rrt.dynamic_domain;
            }
            return None;
        };
        let mut best_child = None;
        for (c, o) in outcomes.into_iter().enumerate() {
            if !o.valid || !(rrt.settings.rrt.keep_all || c == c_best) {
                continue;
            }
            let key = keys[c];
            let id = self.data.vertices.len();
            let here = rrt.goal.is_satisfied(&o.state, &key);
            let gd = rrt.goal.distance(&o.state, &key);
            if !self.reached && (gd < self.best.0 || here) {
                self.best = (if here { 0.0 } else { gd }, id);
            }
            self.reached |= here;
            if c == c_best {
                best_child = Some((id, d_best));
            }
            self.data.vertices.push(Vertex { state: o.state, parent: Some(near), input: Some(candidates.inputs[c]) });
            self.tree.add(&key, id);
            self.radius.push(f64::INFINITY);
            self.sampler.add_vertex();
            if self.data.vertices.len() >= rrt.settings.termination.max_nodes {
                // The node limit: the rest of the batch is dropped and the run ends.
                self.interrupted = Some(Stop::Nodes);
                break;
            }
        }
        best_child
    }

    fn progress(&self, t0: Instant) -> Progress {
        Progress {
            iterations: self.sol.iterations,
            nodes: self.data.vertices.len(),
            rollouts: self.sol.rollouts,
            best_distance: self.best.0,
            elapsed: t0.elapsed(),
        }
    }

    /// The answer: exact if the goal was reached, else the path to the vertex nearest the goal.
    fn finish(mut self, t0: Instant) -> (Solution, PlannerData<S>) {
        if self.sol.status != PlannerStatus::Exact {
            self.sol.status = if self.best.1 == 0 {
                PlannerStatus::Timeout
            } else {
                PlannerStatus::Approximate { distance: self.best.0 }
            };
        }
        self.sol.path = self.data.path_to(self.best.1);
        self.sol.elapsed = t0.elapsed();
        (self.sol, self.data)
    }
}
