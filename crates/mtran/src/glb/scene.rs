//! What surrounds the robot in `replay.glb` (ground, obstacles, markers), the motion of
//! consecutive rollouts, and the ground's checkerboard.

use super::meshes::TriMesh;
use super::writer::Builder;
use mtran_core::units::U;
use mtran_sim::{BodyFrame, Obstacle, Rollout};
use nalgebra::Vector3;

/// A flat marker on the ground with an arrow along its heading (start, goal).
#[derive(Clone, Debug, PartialEq)]
pub struct Marker {
    /// Node name.
    pub name: String,
    /// Where: `[x, y]` (u) and heading (degrees).
    pub pose: [f64; 3],
    /// Radius of its ring, u.
    pub radius: f64,
    /// Colour, linear RGBA.
    pub colour: [f32; 4],
}

/// What surrounds the robot in the file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Surroundings {
    /// The ground's extent `[min_x, min_y, max_x, max_y]`, u.
    pub ground: [f64; 4],
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
    /// The markers.
    pub markers: Vec<Marker>,
}

impl Surroundings {
    /// Number of nodes they add after the bodies: the ground, the obstacles, the markers.
    pub fn node_count(&self) -> usize {
        1 + self.obstacles.len() + self.markers.len()
    }

    /// A ground covering the robot's path in `frames` with `margin` u around it, and no
    /// obstacles or markers (for a gait run without a scenario).
    pub fn around(frames: &[BodyFrame], margin: f64) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for p in frames.iter().flat_map(|f| f.poses.iter()) {
            for k in 0..2 {
                lo[k] = lo[k].min(p[k] as f64 / U);
                hi[k] = hi[k].max(p[k] as f64 / U);
            }
        }
        if !lo[0].is_finite() {
            (lo, hi) = ([0.0; 2], [0.0; 2]);
        }
        let g = |v: f64, m: f64| (v + m).round();
        Self {
            ground: [g(lo[0], -margin), g(lo[1], -margin), g(hi[0], margin), g(hi[1], margin)],
            ..Default::default()
        }
    }
}

/// The body frames of consecutive rollouts as one motion: every frame of the first, then each
/// later rollout's frames after its first (which repeats the previous rollout's last instant).
pub fn motion_of(steps: &[Rollout]) -> Vec<BodyFrame> {
    let mut out = Vec::new();
    for (k, r) in steps.iter().enumerate() {
        out.extend(r.bodies.iter().skip(usize::from(k > 0)).cloned());
    }
    out
}

/// Most ground tiles of `replay.glb`: on a larger field they grow beyond 1 u.
const MAX_TILES: f64 = 40_000.0;

impl Builder {
    /// The ground: 1 u tiles in two shades over `[min_x, min_y, max_x, max_y]` (u), its top at 0.
    pub(super) fn ground(&mut self, g: [f64; 4]) {
        let mats = [
            self.material("ground light", [0.80, 0.80, 0.78, 1.0]),
            self.material("ground dark", [0.62, 0.62, 0.60, 1.0]),
        ];
        let mut tiles = [TriMesh::default(), TriMesh::default()];
        let (x0, y0) = (g[0].floor() as i64, g[1].floor() as i64);
        let (x1, y1) = (g[2].ceil() as i64, g[3].ceil() as i64);
        // Tiles of 1 u, coarser on a field of more than MAX_TILES u^2 (the file stays small).
        let area = ((x1 - x0).max(1) as f64) * ((y1 - y0).max(1) as f64);
        let t = (area / MAX_TILES).sqrt().ceil().max(1.0) as i64;
        for i in (x0..x1.max(x0 + 1)).step_by(t as usize) {
            for j in (y0..y1.max(y0 + 1)).step_by(t as usize) {
                let c = |x: i64, y: i64| Vector3::new(x as f64 * U, y as f64 * U, 0.0);
                tiles[((i - x0) / t + (j - y0) / t).rem_euclid(2) as usize]
                    .polygon(&[c(i, j), c(i + t, j), c(i + t, j + t), c(i, j + t)], Vector3::z());
            }
        }
        let prims: Vec<_> = tiles
            .into_iter()
            .zip(mats)
            .filter(|(t, _)| !t.indices.is_empty())
            .map(|(t, m)| {
                let t = t.in_file_frame();
                self.primitive(&t, m)
            })
            .collect();
        let mesh = self.mesh("ground", prims);
        self.node("ground", mesh, [0.0; 3], [0.0, 0.0, 0.0, 1.0]);
    }
}
