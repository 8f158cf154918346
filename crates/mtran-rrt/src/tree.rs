//! Nearest-neighbour search over the tree's keys: a kd-tree (kiddo).

use crate::space::Key;
use kiddo::{MutableKdTree, SquaredEuclidean};

/// A growing set of keys with exact nearest-neighbour queries.
///
/// A kd-tree bucket cannot be split when more keys than it holds share a coordinate (a
/// discrete system revisiting the same heading, say); such keys go to a small overflow list
/// searched linearly, so every query stays exact.
pub struct NearestTree<const D: usize> {
    tree: MutableKdTree<f64, D>,
    overflow: Vec<(Key<D>, usize)>,
    in_tree: usize,
    len: usize,
}

impl<const D: usize> Default for NearestTree<D> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const D: usize> NearestTree<D> {
    /// An empty tree.
    pub fn new() -> Self {
        Self { tree: MutableKdTree::default(), overflow: Vec::new(), in_tree: 0, len: 0 }
    }

    /// Number of keys.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there is no key.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Adds `key` for item `id`.
    ///
    /// # Panics
    /// If `id` does not fit in `u32` or the key is not finite.
    pub fn add(&mut self, key: &Key<D>, id: usize) {
        assert!(key.iter().all(|v| v.is_finite()), "keys must be finite");
        let small = u32::try_from(id).expect("at most 2^32 vertices");
        if self.tree.add(key, small).is_ok() {
            self.in_tree += 1;
        } else {
            self.overflow.push((*key, id));
        }
        self.len += 1;
    }

    /// The item whose key is nearest `key` (Euclidean).
    ///
    /// # Panics
    /// If the tree is empty.
    pub fn nearest(&self, key: &Key<D>) -> usize {
        assert!(self.len > 0, "nearest on an empty tree");
        let mut best = (f64::INFINITY, usize::MAX);
        if self.in_tree > 0 {
            let n = self.tree.query(key).nearest_one::<SquaredEuclidean<f64>>().execute();
            best = (n.distance, n.item as usize);
        }
        for (k, id) in &self.overflow {
            let d = crate::space::dist2(k, key);
            if d < best.0 || (d == best.0 && *id < best.1) {
                best = (d, *id);
            }
        }
        best.1
    }
}
