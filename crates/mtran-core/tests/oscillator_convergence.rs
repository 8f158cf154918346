//! The oscillator network converges to the requested phase pattern (paper eq. 2).

use mtran_core::network::{Edge, NetworkError, NodeId, OscillatorNetwork};
use mtran_core::oscillator::{Drive, Oscillators};
use mtran_core::params::{CoherentParams, PRESETS};
use mtran_core::robot::Robot;
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use std::sync::Arc;

fn max_edge_error(osc: &Oscillators) -> f64 {
    let th = osc.phases();
    osc.network()
        .edges()
        .iter()
        .zip(&osc.drive().phi)
        .map(|(e, phi)| (th[e.from.0] - th[e.to.0] - phi).abs())
        .fold(0.0, f64::max)
}

/// Deviation from the phase pattern, common mode removed: `theta - theta*` minus its mean.
fn deviation(osc: &Oscillators) -> Vec<f64> {
    let star = osc.network().equilibrium(&osc.drive().phi);
    let d: Vec<f64> = osc.phases().iter().zip(&star).map(|(a, b)| a - b).collect();
    let mean = d.iter().sum::<f64>() / d.len() as f64;
    d.iter().map(|x| x - mean).collect()
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

/// The nine-module network from random phases, for each preset.
///
/// Eq. (2) is linear: the deviation from the pattern decays at least like
/// `exp(-k lambda_2 t)`, `lambda_2` the network's algebraic connectivity. For the nine-module
/// tree `lambda_2 = 0.0822`, so at k = 10 the slowest mode has a time constant of 1.22 s: after
/// 3 s a deviation of a few radians is down only by a factor 12 (measured: worst edge error
/// 0.018 rad after 3 s from phases drawn in [-10, 10] rad), and 1e-3 rad takes about 10 s. The test
/// checks the contraction at 3 s against that bound, and the 1e-3 rad pattern at 12 s.
#[test]
fn nine_module_network_converges_for_every_preset() {
    let robot = Robot::nine_module();
    let l = nalgebra::DMatrix::from_row_slice(18, 18, &robot.network().laplacian());
    let mut eig: Vec<f64> = l.symmetric_eigen().eigenvalues.iter().copied().collect();
    eig.sort_by(f64::total_cmp);
    let lambda2 = eig[1];
    assert!((lambda2 - 0.0822).abs() < 1e-3, "lambda_2 = {lambda2}");
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(2004);
    for name in PRESETS {
        let params = CoherentParams::preset(name).unwrap();
        for dt in [1.0 / 240.0, 0.01f64] {
            let mut osc = robot.oscillators(&params);
            let start: Vec<f64> = (0..18).map(|_| rng.random_range(0.0..std::f64::consts::TAU)).collect();
            osc.set_phases(&start);
            let d0 = norm(&deviation(&osc));
            assert!(max_edge_error(&osc) > 0.1, "random start is far from the pattern");
            let mut t = 0.0;
            while t < 3.0 - 1e-9 {
                osc.step(dt);
                t += dt;
            }
            let d3 = norm(&deviation(&osc));
            let bound = d0 * (-10.0 * lambda2 * t).exp();
            assert!(d3 <= bound * (1.0 + 1e-9), "{name} dt {dt}: {d3} > {bound}");
            assert!(d3 < 0.2 * d0, "{name}: the network does not converge ({d0} -> {d3})");
            while t < 12.0 - 1e-9 {
                osc.step(dt);
                t += dt;
            }
            assert!(max_edge_error(&osc) < 1e-3, "{name} dt {dt}: {}", max_edge_error(&osc));
            let before = osc.phases().to_vec();
            osc.step(0.1);
            let omega = params.omega().to_radians();
            for (b, a) in before.iter().zip(osc.phases()) {
                assert!(((a - b) / 0.1 - omega).abs() < 1e-3, "{name}: rate {}", (a - b) / 0.1);
            }
            for r in osc.rates() {
                assert!((r - omega).abs() < 0.02, "{name}: {r} vs {omega}");
            }
        }
    }
}

/// A random tree on `n` nodes with random directions: node i > 0 joins a random earlier node.
fn random_tree(n: usize, seed: u64) -> Vec<Edge> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut perm: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        perm.swap(i, rng.random_range(0..=i));
    }
    (1..n)
        .map(|i| {
            let j = rng.random_range(0..i);
            let (a, b) = (perm[i], perm[j]);
            if rng.random_bool(0.5) {
                Edge { from: NodeId(a), to: NodeId(b) }
            } else {
                Edge { from: NodeId(b), to: NodeId(a) }
            }
        })
        .collect()
}

fn connected_without(edges: &[Edge], skip: usize, a: usize, b: usize, n: usize) -> bool {
    let mut reach = vec![false; n];
    reach[a] = true;
    let mut changed = true;
    while changed {
        changed = false;
        for (k, e) in edges.iter().enumerate() {
            if k == skip {
                continue;
            }
            let (x, y) = (e.from.0, e.to.0);
            if reach[x] != reach[y] {
                reach[x] = true;
                reach[y] = true;
                changed = true;
            }
        }
    }
    reach[b]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Any tree converges to any phase pattern.
    #[test]
    fn random_trees_converge(n in 2usize..30, seed in any::<u64>(), dt in 0.001f64..0.05) {
        let net = Arc::new(OscillatorNetwork::new(n, random_tree(n, seed)).unwrap());
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0xabcd);
        let phi: Vec<f64> = (0..n - 1).map(|_| rng.random_range(-3.0..3.0)).collect();
        let drive = Drive { alpha: vec![0.1; n], beta: vec![0.0; n], phi, omega: 2.0 };
        let mut osc = Oscillators::new(net, 10.0, drive);
        let start: Vec<f64> = (0..n).map(|_| rng.random_range(-6.0..6.0)).collect();
        osc.set_phases(&start);
        // The slowest mode of a path of n nodes decays like exp(-k * lambda_2 t) with
        // lambda_2 = 2 (1 - cos(pi / n)); integrate long enough for that.
        let lambda2 = 2.0 * (1.0 - (std::f64::consts::PI / n as f64).cos());
        let t = 18.0 / (10.0 * lambda2);
        let steps = (t / dt).ceil() as usize;
        for _ in 0..steps { osc.step(dt); }
        prop_assert!(max_edge_error(&osc) < 1e-3, "error {}", max_edge_error(&osc));
    }

    /// A tree plus one edge between two nodes has a loop: it is rejected, and the edge named
    /// lies on the loop (removing it leaves its ends connected).
    #[test]
    fn graphs_with_a_cycle_are_rejected_naming_an_edge_on_it(
        n in 3usize..30, seed in any::<u64>(), pick in any::<(usize, usize, usize)>()
    ) {
        let mut edges = random_tree(n, seed);
        let (a, b) = (pick.0 % n, pick.1 % n);
        prop_assume!(a != b);
        prop_assume!(!edges.iter().any(|e| (e.from.0, e.to.0) == (a, b) || (e.from.0, e.to.0) == (b, a)));
        let at = pick.2 % (edges.len() + 1);
        edges.insert(at, Edge { from: NodeId(a), to: NodeId(b) });
        match OscillatorNetwork::new(n, edges.clone()) {
            Err(NetworkError::Loop { edge, from, to }) => {
                prop_assert_eq!((edges[edge].from.0, edges[edge].to.0), (from, to));
                prop_assert!(connected_without(&edges, edge, from, to, n), "edge {} is not on the cycle", edge);
            }
            other => prop_assert!(false, "expected a loop error, got {:?}", other),
        }
    }
}
