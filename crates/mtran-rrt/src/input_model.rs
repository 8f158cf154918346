//! The learned input model: the mean motion of each input, over all contexts and per
//! context, and the inputs it predicts to end nearest a target.

use crate::space::Key;

/// The mean motion of each input over its valid propagations so far, over all contexts and
/// per context label ([`crate::InputContext`]), and per label the count of its invalid ones.
/// Motions are those of [`crate::StateSpace::motion`].
pub(crate) struct InputModel<const D: usize> {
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
    /// An empty model of `n` inputs.
    pub(crate) fn new(n: usize) -> Self {
        Self { all: vec![Mean::EMPTY; n], by_context: Default::default(), tried: Vec::new() }
    }

    /// Adds a valid propagation of `input` from a state labelled `context` that made `motion`.
    pub(crate) fn observe(&mut self, context: u64, input: usize, motion: &Key<D>) {
        if self.all[input].n == 0 {
            self.tried.push(input);
        }
        self.all[input].add(motion);
        self.by_context.entry((context, input)).or_insert(Mean::EMPTY).add(motion);
    }

    /// Counts an invalid propagation of `input` from a state labelled `context`.
    pub(crate) fn observe_invalid(&mut self, context: u64, input: usize) {
        self.by_context.entry((context, input)).or_insert(Mean::EMPTY).fails += 1;
    }

    /// Up to `n` tried inputs not in `exclude` with the smallest `score` of their mean motion
    /// in `context` (or over all contexts where they have none there), best first (ties to the
    /// lower index). An input that was invalid from `context` more often than valid is left out.
    pub(crate) fn best(&self, n: usize, context: u64, exclude: &[u32], score: impl Fn(&Key<D>) -> f64) -> Vec<usize> {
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
