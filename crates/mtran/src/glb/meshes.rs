//! The triangle meshes of `replay.glb`: a block (half cube and half cylinder), a box, a
//! module's link and a marker, and their turn into the file's frame.

use super::yup;
use mtran_core::units::U;
use nalgebra::{Isometry3, Point3, Vector3};

/// A triangle mesh with flat or smooth normals (physics frame, m).
#[derive(Default)]
pub(super) struct TriMesh {
    pub(super) positions: Vec<[f32; 3]>,
    pub(super) normals: Vec<[f32; 3]>,
    pub(super) indices: Vec<u32>,
}

impl TriMesh {
    /// Adds a planar convex polygon (counter-clockwise seen from outside) with normal `n`.
    pub(super) fn polygon(&mut self, pts: &[Vector3<f64>], n: Vector3<f64>) {
        let base = self.positions.len() as u32;
        for p in pts {
            self.positions.push([p.x as f32, p.y as f32, p.z as f32]);
            self.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
        for k in 1..pts.len() as u32 - 1 {
            self.indices.extend([base, base + k, base + k + 1]);
        }
    }

    /// The mesh (physics frame) turned into the file's frame.
    pub(super) fn in_file_frame(self) -> Self {
        self.placed(&Isometry3::identity())
    }

    /// The mesh moved by `iso` (physics frame), then turned into the file's frame.
    pub(super) fn placed(mut self, iso: &Isometry3<f64>) -> Self {
        for p in &mut self.positions {
            let q = iso * Point3::new(p[0] as f64, p[1] as f64, p[2] as f64);
            *p = yup([q.x as f32, q.y as f32, q.z as f32]);
        }
        for n in &mut self.normals {
            let v = iso.rotation * Vector3::new(n[0] as f64, n[1] as f64, n[2] as f64);
            *n = yup([v.x as f32, v.y as f32, v.z as f32]);
        }
        self
    }
}

/// Segments of a block's half cylinder.
const ARC_SEGMENTS: usize = 16;

/// One block in its own frame (m): the half cube on the side `end` (`-1` for A, `+1` for B)
/// and the half cylinder of radius 1/2 u about `y` on the other side, as the collider.
pub(super) fn block_mesh(end: f64) -> TriMesh {
    let h = 0.5 * U;
    let mut m = TriMesh::default();
    let v = Vector3::new;
    // Half cube: x from 0 to end * h.
    let e = end * h;
    let quad = |m: &mut TriMesh, a: Vector3<f64>, b: Vector3<f64>, c: Vector3<f64>, d: Vector3<f64>| {
        let n = (b - a).cross(&(c - a)).normalize();
        m.polygon(&[a, b, c, d], n);
    };
    let ccw = |pts: [Vector3<f64>; 4], out: Vector3<f64>| {
        let n = (pts[1] - pts[0]).cross(&(pts[2] - pts[0]));
        if n.dot(&out) < 0.0 { [pts[3], pts[2], pts[1], pts[0]] } else { pts }
    };
    let faces = [
        (ccw([v(e, -h, -h), v(e, h, -h), v(e, h, h), v(e, -h, h)], v(end, 0.0, 0.0))),
        (ccw([v(0.0, -h, h), v(e, -h, h), v(e, h, h), v(0.0, h, h)], v(0.0, 0.0, 1.0))),
        (ccw([v(0.0, -h, -h), v(e, -h, -h), v(e, h, -h), v(0.0, h, -h)], v(0.0, 0.0, -1.0))),
        (ccw([v(0.0, h, -h), v(e, h, -h), v(e, h, h), v(0.0, h, h)], v(0.0, 1.0, 0.0))),
        (ccw([v(0.0, -h, -h), v(e, -h, -h), v(e, -h, h), v(0.0, -h, h)], v(0.0, -1.0, 0.0))),
    ];
    for f in faces {
        quad(&mut m, f[0], f[1], f[2], f[3]);
    }
    // Half cylinder on the link side: points at angle a in [-90, 90] deg from -end * x.
    let arc: Vec<Vector3<f64>> = (0..=ARC_SEGMENTS)
        .map(|k| {
            let a = std::f64::consts::PI * (k as f64 / ARC_SEGMENTS as f64 - 0.5);
            v(-end * h * a.cos(), 0.0, h * a.sin())
        })
        .collect();
    let base = m.positions.len() as u32;
    for p in &arc {
        let n = v(p.x, 0.0, p.z).normalize();
        for y in [-h, h] {
            m.positions.push([p.x as f32, y as f32, p.z as f32]);
            m.normals.push([n.x as f32, n.y as f32, n.z as f32]);
        }
    }
    for k in 0..ARC_SEGMENTS as u32 {
        let (a0, a1, b0, b1) = (base + 2 * k, base + 2 * k + 1, base + 2 * k + 2, base + 2 * k + 3);
        // Outward winding: check with the middle of the segment.
        let p = |i: u32| {
            let q = m.positions[i as usize];
            v(q[0] as f64, q[1] as f64, q[2] as f64)
        };
        let n = (p(a1) - p(a0)).cross(&(p(b0) - p(a0)));
        let mid = (p(a0) + p(b0)) / 2.0;
        if n.dot(&v(mid.x, 0.0, mid.z)) >= 0.0 {
            m.indices.extend([a0, a1, b0, b0, a1, b1]);
        } else {
            m.indices.extend([a0, b0, a1, b0, b1, a1]);
        }
    }
    // Caps: half discs at y = -h and y = +h.
    for (y, n) in [(-h, v(0.0, -1.0, 0.0)), (h, v(0.0, 1.0, 0.0))] {
        let mut pts: Vec<Vector3<f64>> = arc.iter().map(|p| v(p.x, y, p.z)).collect();
        let t = (pts[1] - pts[0]).cross(&(pts[2] - pts[0]));
        if t.dot(&n) < 0.0 {
            pts.reverse();
        }
        m.polygon(&pts, n);
    }
    m
}

/// An axis-aligned box centred at `c` with full extents `size` (m, physics frame).
pub(super) fn box_mesh(c: [f64; 3], size: [f64; 3]) -> TriMesh {
    let mut m = TriMesh::default();
    let h = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
    for axis in 0..3 {
        for s in [-1.0, 1.0] {
            let (u, w) = ((axis + 1) % 3, (axis + 2) % 3);
            let mut n = Vector3::zeros();
            n[axis] = s;
            let corner = |a: f64, b: f64| {
                let mut p = Vector3::new(c[0], c[1], c[2]);
                p[axis] += s * h[axis];
                p[u] += a * h[u];
                p[w] += b * h[w];
                p
            };
            let pts = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
            // (u, w, axis) is right-handed, so this order faces +axis.
            if s > 0.0 {
                m.polygon(&pts, n);
            } else {
                m.polygon(&[pts[3], pts[2], pts[1], pts[0]], n);
            }
        }
    }
    m
}

/// A module's link in its frame (m): two thin plates just outside the blocks' sides, from one
/// joint axis to the other.
pub(super) fn link_mesh() -> TriMesh {
    let mut m = TriMesh::default();
    for s in [-1.0, 1.0] {
        let plate = box_mesh([0.0, s * 0.53 * U, 0.0], [1.0 * U, 0.04 * U, 0.3 * U]);
        let base = m.positions.len() as u32;
        m.positions.extend(plate.positions);
        m.normals.extend(plate.normals);
        m.indices.extend(plate.indices.iter().map(|i| i + base));
    }
    m.in_file_frame()
}

/// A marker in its frame (m): a flat ring of radius `r` and an arrow along `+x`, just above
/// the ground.
pub(super) fn marker_mesh(r: f64) -> TriMesh {
    let mut m = TriMesh::default();
    let z = 0.002;
    let up = Vector3::z();
    let w = (0.08 * r).max(0.15 * U);
    let n = 48;
    for k in 0..n {
        let (a0, a1) = (std::f64::consts::TAU * k as f64 / n as f64, std::f64::consts::TAU * (k + 1) as f64 / n as f64);
        let p = |a: f64, rr: f64| Vector3::new(rr * a.cos(), rr * a.sin(), z);
        m.polygon(&[p(a0, r - w), p(a0, r), p(a1, r), p(a1, r - w)], up);
    }
    let len = r.max(2.0 * U);
    m.polygon(
        &[
            Vector3::new(0.0, -w / 2.0, z),
            Vector3::new(0.7 * len, -w / 2.0, z),
            Vector3::new(0.7 * len, w / 2.0, z),
            Vector3::new(0.0, w / 2.0, z),
        ],
        up,
    );
    m.polygon(
        &[Vector3::new(0.7 * len, -2.0 * w, z), Vector3::new(len, 0.0, z), Vector3::new(0.7 * len, 2.0 * w, z)],
        up,
    );
    m.in_file_frame()
}
