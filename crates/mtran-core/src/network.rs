//! The phase-synchronisation network of paper eq. (2): which oscillators are coupled, and in
//! which direction each coupling's phase difference is read.

use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Index of one oscillator (one per actuator) in an [`OscillatorNetwork`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct NodeId(pub usize);

/// Index of one directed edge in an [`OscillatorNetwork`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
pub struct EdgeId(pub usize);

/// A directed coupling `from -> to`: it drives `theta_from - theta_to` toward the phase
/// difference the edge carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Edge {
    /// The leading oscillator.
    pub from: NodeId,
    /// The following oscillator.
    pub to: NodeId,
}

/// Why a set of nodes and edges is not a valid oscillator network.
///
/// Convergence of eq. (2) to the requested phase differences is guaranteed only on a tree, so
/// anything else is rejected, naming the offending edge or node.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum NetworkError {
    /// The network has no node at all.
    #[error("the oscillator network has no nodes")]
    Empty,
    /// An edge names a node that does not exist.
    #[error("edge {edge} ({from} -> {to}) names node {node}, but the network has only {nodes} nodes")]
    UnknownNode {
        /// The edge.
        edge: usize,
        /// Its start.
        from: usize,
        /// Its end.
        to: usize,
        /// The missing node.
        node: usize,
        /// How many nodes there are.
        nodes: usize,
    },
    /// An edge from a node to itself.
    #[error("edge {edge} couples node {node} to itself")]
    SelfEdge {
        /// The edge.
        edge: usize,
        /// The node.
        node: usize,
    },
    /// The same directed edge twice.
    #[error("edge {edge} ({from} -> {to}) duplicates edge {first}")]
    Duplicate {
        /// The second occurrence.
        edge: usize,
        /// The first occurrence.
        first: usize,
        /// Its start.
        from: usize,
        /// Its end.
        to: usize,
    },
    /// Both `i -> j` and `j -> i`: two phase differences for one pair.
    #[error("edge {edge} ({from} -> {to}) contradicts edge {first} ({to} -> {from})")]
    Contradictory {
        /// The second edge.
        edge: usize,
        /// The first edge, in the other direction.
        first: usize,
        /// Start of `edge`.
        from: usize,
        /// End of `edge`.
        to: usize,
    },
    /// The edges contain a loop; `edge` is on it (it closes the loop).
    #[error("edge {edge} ({from} -> {to}) closes a loop: phase differences on a loop need not converge")]
    Loop {
        /// An edge on the loop.
        edge: usize,
        /// Its start.
        from: usize,
        /// Its end.
        to: usize,
    },
    /// The network falls apart into pieces; `node` is not reachable from node 0.
    #[error("the network is not connected: node {node} cannot be reached from node 0")]
    Disconnected {
        /// A node of a piece without node 0.
        node: usize,
    },
}

/// A validated oscillator network: a tree on `n` nodes with directed edges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "RawNetwork", into = "RawNetwork")]
pub struct OscillatorNetwork {
    nodes: usize,
    edges: Vec<Edge>,
    /// For every node, the edges touching it and the sign with which the edge's phase
    /// enters that node's equation (+1 at `from`, -1 at `to`).
    incident: Vec<Vec<(EdgeId, NodeId, f64)>>,
    /// Node order of a breadth-first walk from node 0, with the edge that reached each node.
    walk: Vec<(NodeId, Option<EdgeId>)>,
}

#[derive(Serialize, Deserialize)]
struct RawNetwork {
    nodes: usize,
    edges: Vec<Edge>,
}

impl TryFrom<RawNetwork> for OscillatorNetwork {
    type Error = NetworkError;
    fn try_from(r: RawNetwork) -> Result<Self, NetworkError> {
        OscillatorNetwork::new(r.nodes, r.edges)
    }
}

impl From<OscillatorNetwork> for RawNetwork {
    fn from(n: OscillatorNetwork) -> Self {
        RawNetwork { nodes: n.nodes, edges: n.edges }
    }
}

impl OscillatorNetwork {
    /// Builds a network of `nodes` oscillators and the given directed edges, checking that it
    /// is a tree: every edge names existing, distinct nodes; no pair is coupled twice (in
    /// either direction); there is no loop; all nodes are connected.
    ///
    /// # Example
    /// ```
    /// use mtran_core::network::{Edge, NodeId, OscillatorNetwork, NetworkError};
    /// let e = |a, b| Edge { from: NodeId(a), to: NodeId(b) };
    /// assert!(OscillatorNetwork::new(3, vec![e(0, 1), e(1, 2)]).is_ok());
    /// let err = OscillatorNetwork::new(3, vec![e(0, 1), e(1, 2), e(2, 0)]).unwrap_err();
    /// assert!(matches!(err, NetworkError::Loop { edge: 2, .. }));
    /// ```
    pub fn new(nodes: usize, edges: Vec<Edge>) -> Result<Self, NetworkError> {
        if nodes == 0 {
            return Err(NetworkError::Empty);
        }
        let mut seen = std::collections::HashMap::new();
        for (k, e) in edges.iter().enumerate() {
            let (from, to) = (e.from.0, e.to.0);
            for node in [from, to] {
                if node >= nodes {
                    return Err(NetworkError::UnknownNode { edge: k, from, to, node, nodes });
                }
            }
            if from == to {
                return Err(NetworkError::SelfEdge { edge: k, node: from });
            }
            if let Some(&first) = seen.get(&(from, to)) {
                return Err(NetworkError::Duplicate { edge: k, first, from, to });
            }
            if let Some(&first) = seen.get(&(to, from)) {
                return Err(NetworkError::Contradictory { edge: k, first, from, to });
            }
            seen.insert((from, to), k);
        }
        // Union-find: the first edge whose ends are already joined closes a loop.
        let mut parent: Vec<usize> = (0..nodes).collect();
        fn find(p: &mut [usize], mut x: usize) -> usize {
            while p[x] != x {
                p[x] = p[p[x]];
                x = p[x];
            }
            x
        }
        for (k, e) in edges.iter().enumerate() {
            let (a, b) = (find(&mut parent, e.from.0), find(&mut parent, e.to.0));
            if a == b {
                return Err(NetworkError::Loop { edge: k, from: e.from.0, to: e.to.0 });
            }
            parent[a] = b;
        }
        let mut incident = vec![Vec::new(); nodes];
        for (k, e) in edges.iter().enumerate() {
            incident[e.from.0].push((EdgeId(k), e.to, 1.0));
            incident[e.to.0].push((EdgeId(k), e.from, -1.0));
        }
        let mut walk = Vec::with_capacity(nodes);
        let mut visited = vec![false; nodes];
        visited[0] = true;
        walk.push((NodeId(0), None));
        let mut head = 0;
        while head < walk.len() {
            let (n, _) = walk[head];
            head += 1;
            for &(eid, other, _) in &incident[n.0] {
                if !visited[other.0] {
                    visited[other.0] = true;
                    walk.push((other, Some(eid)));
                }
            }
        }
        if let Some(node) = visited.iter().position(|v| !v) {
            return Err(NetworkError::Disconnected { node });
        }
        Ok(Self { nodes, edges, incident, walk })
    }

    /// Number of oscillators.
    pub fn node_count(&self) -> usize {
        self.nodes
    }

    /// Number of edges (always `node_count() - 1`: the network is a tree).
    pub fn edge_count(&self) -> usize {
        self.edges.len()
    }

    /// The directed edges, indexed by [`EdgeId`].
    pub fn edges(&self) -> &[Edge] {
        &self.edges
    }

    /// The edges touching `node`, with the neighbour and the sign (+1 if `node` is the edge's
    /// `from`, -1 if its `to`) with which the edge's phase difference enters eq. (2) at `node`.
    pub fn incident(&self, node: NodeId) -> &[(EdgeId, NodeId, f64)] {
        &self.incident[node.0]
    }

    /// The graph Laplacian `L` (row-major, `n x n`): eq. (2) reads
    /// `dtheta/dt = omega - k (L theta - B phi)`.
    pub fn laplacian(&self) -> Vec<f64> {
        let n = self.nodes;
        let mut l = vec![0.0; n * n];
        for e in &self.edges {
            let (i, j) = (e.from.0, e.to.0);
            l[i * n + i] += 1.0;
            l[j * n + j] += 1.0;
            l[i * n + j] -= 1.0;
            l[j * n + i] -= 1.0;
        }
        l
    }

    /// The phase pattern the network converges to for the per-edge phase differences `phi`
    /// (radians): `theta_from - theta_to = phi` on every edge, mean zero.
    ///
    /// # Panics
    /// If `phi.len() != edge_count()`.
    pub fn equilibrium(&self, phi: &[f64]) -> Vec<f64> {
        assert_eq!(phi.len(), self.edges.len(), "one phase difference per edge");
        let mut theta = vec![0.0; self.nodes];
        for &(n, via) in &self.walk[1..] {
            let e = via.expect("every node but the root is reached by an edge");
            let edge = self.edges[e.0];
            if edge.to == n {
                theta[n.0] = theta[edge.from.0] - phi[e.0];
            } else {
                theta[n.0] = theta[edge.to.0] + phi[e.0];
            }
        }
        let mean = theta.iter().sum::<f64>() / self.nodes as f64;
        theta.iter_mut().for_each(|t| *t -= mean);
        theta
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    fn e(a: usize, b: usize) -> Edge {
        Edge { from: NodeId(a), to: NodeId(b) }
    }

    #[test]
    fn each_bad_network_has_its_own_error() {
        use NetworkError::*;
        assert_eq!(OscillatorNetwork::new(0, vec![]), Err(Empty));
        assert!(matches!(OscillatorNetwork::new(2, vec![e(0, 2)]), Err(UnknownNode { node: 2, .. })));
        assert!(matches!(OscillatorNetwork::new(2, vec![e(1, 1)]), Err(SelfEdge { node: 1, .. })));
        assert!(matches!(OscillatorNetwork::new(2, vec![e(0, 1), e(0, 1)]), Err(Duplicate { edge: 1, first: 0, .. })));
        assert!(matches!(
            OscillatorNetwork::new(2, vec![e(0, 1), e(1, 0)]),
            Err(Contradictory { edge: 1, first: 0, .. })
        ));
        assert!(matches!(OscillatorNetwork::new(4, vec![e(0, 1), e(2, 3)]), Err(Disconnected { node: 2 })));
        assert!(matches!(
            OscillatorNetwork::new(4, vec![e(0, 1), e(1, 2), e(2, 3), e(3, 1)]),
            Err(Loop { edge: 3, .. })
        ));
    }

    #[test]
    fn equilibrium_has_the_requested_differences() {
        let net = OscillatorNetwork::new(4, vec![e(0, 1), e(2, 1), e(1, 3)]).unwrap();
        let phi = [0.3, -0.2, 0.7];
        let th = net.equilibrium(&phi);
        for (k, edge) in net.edges().iter().enumerate() {
            assert!((th[edge.from.0] - th[edge.to.0] - phi[k]).abs() < 1e-12);
        }
        assert!(th.iter().sum::<f64>().abs() < 1e-12);
    }
}
