//! The kd-tree's nearest neighbour agrees with brute-force linear search.

use mtran_rrt::*;
use rand::{RngExt, SeedableRng};

#[test]
fn nearest_matches_brute_force_including_headings_near_180() {
    let b = Se2Bounds::new([-6.0, -12.0], [24.0, 12.0], 1.0, 3.0);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
    for n in [1usize, 10, 1000, 5000] {
        let mut tree = NearestTree::new();
        let mut keys = Vec::new();
        for i in 0..n {
            // Half the headings within 5 deg of +-180.
            let t = if i % 2 == 0 { 180.0 - rng.random_range(-5.0..5.0) } else { rng.random_range(-180.0..180.0) };
            let k = b.key_of(rng.random_range(-6.0..24.0), rng.random_range(-12.0..12.0), t);
            tree.add(&k, i);
            keys.push(k);
        }
        for _ in 0..300 {
            let t = if rng.random_bool(0.5) { -179.9 } else { rng.random_range(-180.0..180.0) };
            let q = b.key_of(rng.random_range(-6.0..24.0), rng.random_range(-12.0..12.0), t);
            let got = tree.nearest(&q);
            let best = keys.iter().map(|k| dist2(k, &q)).fold(f64::INFINITY, f64::min);
            assert!((dist2(&keys[got], &q) - best).abs() < 1e-12, "n {n}");
        }
    }
    // +179 and -179 deg are near each other in the key.
    let a = b.key_of(0.0, 0.0, 179.0);
    let c = b.key_of(0.0, 0.0, -179.0);
    assert!(dist2(&a, &c).sqrt() < 0.11);
}

/// Many keys sharing coordinates (a discrete system revisiting the same heading) stay exact.
#[test]
fn nearest_is_exact_with_many_repeated_coordinates() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut tree = NearestTree::new();
    let mut keys = Vec::new();
    for i in 0..3000 {
        let k = [rng.random_range(0..4) as f64, 1.0, 0.0, rng.random_range(-3.0..3.0)];
        tree.add(&k, i);
        keys.push(k);
    }
    for _ in 0..300 {
        let q = [rng.random_range(-1.0..5.0), rng.random_range(0.0..2.0), 0.0, rng.random_range(-3.0..3.0)];
        let got = tree.nearest(&q);
        let best = keys.iter().map(|k| dist2(k, &q)).fold(f64::INFINITY, f64::min);
        assert!((dist2(&keys[got], &q) - best).abs() < 1e-12);
    }
}
