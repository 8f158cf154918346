//! Choosing the candidate inputs of one extension (OMPL's `DirectedControlSampler::sampleTo`):
//! `K` distinct inputs, `G` of them ranked by the learned [`InputModel`] toward the target and
//! the rest at random, and learning from what their propagations did.

use crate::input_model::InputModel;
use crate::roles::{InputContext, Outcome};
use crate::space::{Key, StateSpace, dist2};
use rand::Rng;

/// The candidates chosen for one extension, and the context label they were chosen in.
pub(crate) struct Candidates {
    /// Input indices, in the order their outcomes are reduced.
    pub(crate) inputs: Vec<usize>,
    /// The label of the state they are propagated from (0 when the model is off).
    context: u64,
}

/// Chooses the candidate inputs of each extension and keeps the input model that ranks them.
pub(crate) struct DirectedInputSampler<'a, S, const D: usize> {
    space: &'a dyn StateSpace<S, D>,
    context: Option<&'a dyn InputContext<S>>,
    n_inputs: usize,
    /// `K`, at least 1.
    k: usize,
    /// How many of the `K` the model chooses (at most `K - 1`).
    guided: usize,
    model: InputModel<D>,
    /// Inputs already propagated from each vertex (kept when the model is on).
    tried: Vec<Vec<u32>>,
}

impl<'a, S, const D: usize> DirectedInputSampler<'a, S, D> {
    /// A sampler of `candidates` inputs out of `n_inputs`, `guided` of them by the model, for
    /// a tree that holds only its start vertex.
    pub(crate) fn new(
        space: &'a dyn StateSpace<S, D>,
        context: Option<&'a dyn InputContext<S>>,
        n_inputs: usize,
        candidates: usize,
        guided: usize,
    ) -> Self {
        let k = candidates.max(1);
        let guided = guided.min(k - 1);
        Self { space, context, n_inputs, k, guided, model: InputModel::new(n_inputs), tried: vec![Vec::new()] }
    }

    /// Makes room for a vertex added to the tree.
    pub(crate) fn add_vertex(&mut self) {
        self.tried.push(Vec::new());
    }

    /// The candidates for extending vertex `from_id` (state `from`) toward `target`: every
    /// input when there are `K` or fewer; otherwise `K` distinct ones drawn from `rng`, of
    /// which the model replaces up to `G` by the inputs it predicts to end nearest `target`
    /// (never one already propagated from this vertex: a propagation is deterministic).
    pub(crate) fn sample_to(&mut self, from: &S, from_id: usize, target: &Key<D>, rng: &mut dyn Rng) -> Candidates {
        // The context only serves the input model.
        let context = if self.guided > 0 { self.context.map_or(0, |c| c.context(from)) } else { 0 };
        let inputs: Vec<usize> = if self.n_inputs <= self.k {
            (0..self.n_inputs).collect()
        } else {
            let random = rand::seq::index::sample(rng, self.n_inputs, self.k).into_vec();
            if self.guided == 0 {
                random
            } else {
                let done = &self.tried[from_id];
                let predict = |m: &Key<D>| dist2(&self.space.apply(from, m), target);
                let mut chosen = self.model.best(self.guided, context, done, predict);
                let fill: Vec<usize> =
                    random.into_iter().filter(|i| !chosen.contains(i)).take(self.k - chosen.len()).collect();
                chosen.extend(fill);
                chosen
            }
        };
        if self.guided > 0 {
            self.tried[from_id].extend(inputs.iter().map(|&i| i as u32));
        }
        Candidates { inputs, context }
    }

    /// Learns from the outcomes of `candidates` propagated from `from`, in candidate order (so
    /// that the model is the same for any number of threads): the motion of each valid one,
    /// the failure of each invalid one.
    pub(crate) fn learn(&mut self, from: &S, candidates: &Candidates, outcomes: &[Outcome<S>]) {
        if self.guided == 0 {
            return;
        }
        for (&input, o) in candidates.inputs.iter().zip(outcomes) {
            if o.valid {
                self.model.observe(candidates.context, input, &self.space.motion(from, &o.state));
            } else {
                self.model.observe_invalid(candidates.context, input);
            }
        }
    }
}
