//! `replay.glb`: a recorded motion as a glTF 2.0 binary file, to watch in Blender or any glTF
//! viewer.
//!
//! The file holds one node per rigid body of the physics model (in
//! [`Robot::bodies`](mtran_core::robot::Robot::bodies) order, named after the body), then the
//! scene: the ground (a checkerboard of 1 u tiles, coarser on a very large field), one node per obstacle, and the markers
//! (start, goal). A body's mesh has one primitive per block it holds (the half cube and the
//! half cylinder of the block's collider), coloured by the module the block belongs to, so
//! the modules can be told apart where bonded blocks of several modules form one body. A
//! link has no collider; it is drawn as two thin side plates joining its module's two joint
//! axes, in a darker shade of the module's colour. One animation, `motion`, has a
//! translation and a rotation channel per body, sampled as recorded (linear interpolation).
//!
//! Units are metres and the frame is glTF's (Y up, X as in the physics, Z toward the viewer):
//! a physics point `(x, y, z)` is `(x, z, -y)` in the file.

use gltf_json as json;
use json::validation::{Checked, USize64};
use mtran_core::units::U;
use mtran_sim::{BodyFrame, Obstacle, Rollout, Simulator};
use nalgebra::{Isometry3, Point3, Vector3};
use std::collections::BTreeMap;

/// The rate at which `replay.glb` and `simulate --glb` sample the bodies' poses, Hz.
pub const RECORD_RATE_HZ: f64 = 30.0;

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

/// The glTF binary of the robot of `sim` moving through `frames` among `around`. Times in the
/// file start at 0 at the first frame. With no frames the bodies stand at the template pose
/// and there is no animation.
pub fn write_glb(sim: &Simulator, around: &Surroundings, frames: &[BodyFrame]) -> std::io::Result<Vec<u8>> {
    let mut b = Builder::default();
    let robot = sim.robot();
    let n_modules = robot.module_count();
    let block_mat: Vec<_> =
        (0..n_modules).map(|m| b.material(&format!("module {}", m + 1), module_colour(m, 1.0))).collect();
    let link_mat: Vec<_> =
        (0..n_modules).map(|m| b.material(&format!("module {} link", m + 1), module_colour(m, 0.55))).collect();
    let placements = sim.block_placements();
    let first = frames.first();
    for (bi, info) in robot.bodies().iter().enumerate() {
        let mut prims = Vec::new();
        for &(m, blk) in &info.blocks {
            let idx = m * 2 + usize::from(blk != mtran_core::robot::Block::A);
            let (_, local) = placements[idx];
            let end = if blk == mtran_core::robot::Block::A { -1.0 } else { 1.0 };
            prims.push(b.primitive(&block_mesh(end).placed(&local), block_mat[m]));
        }
        if let Some(m) = info.link_of {
            prims.push(b.primitive(&link_mesh(), link_mat[m]));
        }
        let mesh = b.mesh(&info.name, prims);
        let (t, r) = match first {
            Some(f) => (yup_t(&f.poses[bi]), yup_q(&f.poses[bi])),
            None => {
                let p = sim.template_pose(bi);
                let q = p.rotation.coords.cast::<f32>();
                let t = p.translation.vector.cast::<f32>();
                (yup([t.x, t.y, t.z]), [q.x, q.z, -q.y, q.w])
            }
        };
        b.node(&info.name, mesh, t, r);
    }
    b.ground(around.ground);
    for (k, o) in around.obstacles.iter().enumerate() {
        let mat = b.material(&format!("obstacle {}", k + 1), [0.45, 0.45, 0.48, 1.0]);
        let size = o.size.map(|v| v * U);
        let prim = b.primitive(&box_mesh([0.0; 3], size).in_file_frame(), mat);
        let mesh = b.mesh(&format!("obstacle {}", k + 1), vec![prim]);
        let c = o.center.map(|v| v * U);
        b.node(&format!("obstacle {}", k + 1), mesh, yup([c[0] as f32, c[1] as f32, c[2] as f32]), yaw_q(o.yaw_deg));
    }
    for m in &around.markers {
        let mat = b.material(&m.name, m.colour);
        let prim = b.primitive(&marker_mesh(m.radius * U), mat);
        let mesh = b.mesh(&m.name, vec![prim]);
        let t = yup([(m.pose[0] * U) as f32, (m.pose[1] * U) as f32, 0.0]);
        b.node(&m.name, mesh, t, yaw_q(m.pose[2]));
    }
    if frames.len() >= 2 {
        b.animation(robot.bodies().len(), frames);
    }
    b.finish()
}

/// A module's colour in sRGB: a palette of nine (Tableau 10 without its grey), then the
/// same nine lighter for the tenth module on. `tree.svg` and `snapshots.svg` use the same colours.
pub fn module_srgb(m: usize) -> [u8; 3] {
    const PALETTE: [[u8; 3]; 9] = [
        [31, 119, 180],
        [255, 127, 14],
        [44, 160, 44],
        [214, 39, 40],
        [148, 103, 189],
        [140, 86, 75],
        [227, 119, 194],
        [188, 189, 34],
        [23, 190, 207],
    ];
    let c = PALETTE[m % PALETTE.len()];
    if m >= PALETTE.len() { c.map(|v| v / 2 + 128) } else { c }
}

/// A module's colour as glTF wants it (linear RGBA), `shade` times its full value.
fn module_colour(m: usize, shade: f32) -> [f32; 4] {
    let lin = |v: u8| {
        let s = v as f32 / 255.0;
        let l = if s <= 0.04045 { s / 12.92 } else { ((s + 0.055) / 1.055).powf(2.4) };
        l * shade
    };
    let [r, g, b] = module_srgb(m);
    [lin(r), lin(g), lin(b), 1.0]
}

/// A physics vector (Z up) in the file's frame (Y up).
fn yup(p: [f32; 3]) -> [f32; 3] {
    [p[0], p[2], -p[1]]
}

/// A packed body pose's translation in the file's frame.
fn yup_t(p: &[f32; 7]) -> [f32; 3] {
    yup([p[0], p[1], p[2]])
}

/// A packed body pose's rotation `(x, y, z, w)` in the file's frame: the same turn about the
/// axis mapped by [`yup`].
fn yup_q(p: &[f32; 7]) -> [f32; 4] {
    [p[3], p[5], -p[4], p[6]]
}

/// A turn by `deg` about the physics' vertical, in the file's frame (about +Y).
fn yaw_q(deg: f64) -> [f32; 4] {
    let h = (deg.to_radians() / 2.0) as f32;
    [0.0, h.sin(), 0.0, h.cos()]
}

/// A triangle mesh with flat or smooth normals (physics frame, m).
#[derive(Default)]
struct TriMesh {
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    indices: Vec<u32>,
}

impl TriMesh {
    /// Adds a planar convex polygon (counter-clockwise seen from outside) with normal `n`.
    fn polygon(&mut self, pts: &[Vector3<f64>], n: Vector3<f64>) {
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
    fn in_file_frame(self) -> Self {
        self.placed(&Isometry3::identity())
    }

    /// The mesh moved by `iso` (physics frame), then turned into the file's frame.
    fn placed(mut self, iso: &Isometry3<f64>) -> Self {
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

/// Most ground tiles of `replay.glb`: on a larger field they grow beyond 1 u.
const MAX_TILES: f64 = 40_000.0;

/// Segments of a block's half cylinder.
const ARC_SEGMENTS: usize = 16;

/// One block in its own frame (m): the half cube on the side `end` (`-1` for A, `+1` for B)
/// and the half cylinder of radius 1/2 u about `y` on the other side, as the collider.
fn block_mesh(end: f64) -> TriMesh {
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
fn box_mesh(c: [f64; 3], size: [f64; 3]) -> TriMesh {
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
fn link_mesh() -> TriMesh {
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
fn marker_mesh(r: f64) -> TriMesh {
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

/// Collects the document and its binary buffer.
#[derive(Default)]
struct Builder {
    root: json::Root,
    bin: Vec<u8>,
}

impl Builder {
    /// Appends `bytes` as a buffer view (4-byte aligned).
    fn view(&mut self, bytes: &[u8], target: Option<json::buffer::Target>) -> json::Index<json::buffer::View> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: target.map(Checked::Valid),
            extensions: None,
            extras: Default::default(),
        })
    }

    /// An accessor of `count` elements of `kind` over a fresh view of `bytes`.
    #[allow(clippy::too_many_arguments)]
    fn accessor(
        &mut self,
        bytes: &[u8],
        target: Option<json::buffer::Target>,
        count: usize,
        component: json::accessor::ComponentType,
        kind: json::accessor::Type,
        min: Option<json::Value>,
        max: Option<json::Value>,
    ) -> json::Index<json::Accessor> {
        let view = self.view(bytes, target);
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: None,
            count: USize64::from(count),
            component_type: Checked::Valid(json::accessor::GenericComponentType(component)),
            extensions: None,
            extras: Default::default(),
            type_: Checked::Valid(kind),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }

    /// A vec3 float accessor, with its bounds if `bounds`.
    fn vec3(
        &mut self,
        v: &[[f32; 3]],
        target: Option<json::buffer::Target>,
        bounds: bool,
    ) -> json::Index<json::Accessor> {
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        if bounds {
            for p in v {
                for k in 0..3 {
                    lo[k] = lo[k].min(p[k]);
                    hi[k] = hi[k].max(p[k]);
                }
            }
        }
        let (min, max) = if bounds { (Some(serde_json::json!(lo)), Some(serde_json::json!(hi))) } else { (None, None) };
        let bytes: Vec<u8> = v.iter().flatten().flat_map(|x| x.to_le_bytes()).collect();
        self.accessor(&bytes, target, v.len(), json::accessor::ComponentType::F32, json::accessor::Type::Vec3, min, max)
    }

    fn material(&mut self, name: &str, colour: [f32; 4]) -> json::Index<json::Material> {
        self.root.push(json::Material {
            name: Some(name.to_string()),
            pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                base_color_factor: json::material::PbrBaseColorFactor(colour),
                metallic_factor: json::material::StrengthFactor(0.0),
                roughness_factor: json::material::StrengthFactor(0.6),
                ..Default::default()
            },
            double_sided: true,
            ..Default::default()
        })
    }

    fn primitive(&mut self, m: &TriMesh, material: json::Index<json::Material>) -> json::mesh::Primitive {
        use json::buffer::Target::{ArrayBuffer, ElementArrayBuffer};
        let pos = self.vec3(&m.positions, Some(ArrayBuffer), true);
        let nor = self.vec3(&m.normals, Some(ArrayBuffer), false);
        let idx_bytes: Vec<u8> = m.indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let idx = self.accessor(
            &idx_bytes,
            Some(ElementArrayBuffer),
            m.indices.len(),
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            None,
            None,
        );
        let mut attributes = BTreeMap::new();
        attributes.insert(Checked::Valid(json::mesh::Semantic::Positions), pos);
        attributes.insert(Checked::Valid(json::mesh::Semantic::Normals), nor);
        json::mesh::Primitive {
            attributes,
            extensions: None,
            extras: Default::default(),
            indices: Some(idx),
            material: Some(material),
            mode: Checked::Valid(json::mesh::Mode::Triangles),
            targets: None,
        }
    }

    fn mesh(&mut self, name: &str, primitives: Vec<json::mesh::Primitive>) -> json::Index<json::Mesh> {
        self.root.push(json::Mesh {
            extensions: None,
            extras: Default::default(),
            name: Some(name.to_string()),
            primitives,
            weights: None,
        })
    }

    fn node(&mut self, name: &str, mesh: json::Index<json::Mesh>, t: [f32; 3], r: [f32; 4]) {
        self.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name.to_string()),
            translation: Some(t),
            rotation: Some(json::scene::UnitQuaternion(r)),
            ..Default::default()
        });
    }

    /// The ground: 1 u tiles in two shades over `[min_x, min_y, max_x, max_y]` (u), its top at 0.
    fn ground(&mut self, g: [f64; 4]) {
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

    /// The animation `motion`: per body (nodes `0..bodies`) a translation and a rotation channel.
    fn animation(&mut self, bodies: usize, frames: &[BodyFrame]) {
        let t0 = frames[0].time;
        let times: Vec<f32> = frames.iter().map(|f| (f.time - t0) as f32).collect();
        let t_bytes: Vec<u8> = times.iter().flat_map(|t| t.to_le_bytes()).collect();
        let input = self.accessor(
            &t_bytes,
            None,
            times.len(),
            json::accessor::ComponentType::F32,
            json::accessor::Type::Scalar,
            Some(serde_json::json!([times[0]])),
            Some(serde_json::json!([times[times.len() - 1]])),
        );
        let mut channels = Vec::new();
        let mut samplers = Vec::new();
        for bi in 0..bodies {
            let ts: Vec<[f32; 3]> = frames.iter().map(|f| yup_t(&f.poses[bi])).collect();
            let rs: Vec<u8> = frames.iter().flat_map(|f| yup_q(&f.poses[bi])).flat_map(|x| x.to_le_bytes()).collect();
            let t_acc = self.vec3(&ts, None, false);
            let r_acc = self.accessor(
                &rs,
                None,
                frames.len(),
                json::accessor::ComponentType::F32,
                json::accessor::Type::Vec4,
                None,
                None,
            );
            for (acc, path) in
                [(t_acc, json::animation::Property::Translation), (r_acc, json::animation::Property::Rotation)]
            {
                let sampler = json::Index::new(samplers.len() as u32);
                samplers.push(json::animation::Sampler {
                    extensions: None,
                    extras: Default::default(),
                    input,
                    interpolation: Checked::Valid(json::animation::Interpolation::Linear),
                    output: acc,
                });
                channels.push(json::animation::Channel {
                    sampler,
                    target: json::animation::Target {
                        extensions: None,
                        extras: Default::default(),
                        node: json::Index::new(bi as u32),
                        path: Checked::Valid(path),
                    },
                    extensions: None,
                    extras: Default::default(),
                });
            }
        }
        self.root.push(json::Animation {
            extensions: None,
            extras: Default::default(),
            channels,
            name: Some("motion".into()),
            samplers,
        });
    }

    /// The scene of every node, the buffer, and the GLB container.
    fn finish(mut self) -> std::io::Result<Vec<u8>> {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let nodes = (0..self.root.nodes.len() as u32).map(json::Index::new).collect();
        let scene = self.root.push(json::Scene {
            extensions: None,
            extras: Default::default(),
            name: Some("mtran".into()),
            nodes,
        });
        self.root.scene = Some(scene);
        self.root.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            name: None,
            uri: None,
            extensions: None,
            extras: Default::default(),
        });
        self.root.asset = json::Asset {
            generator: Some(format!("mtran {}", env!("CARGO_PKG_VERSION"))),
            version: "2.0".into(),
            ..Default::default()
        };
        let text = json::serialize::to_vec(&self.root).map_err(std::io::Error::other)?;
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header { magic: *b"glTF", version: 2, length: 0 },
            json: std::borrow::Cow::Owned(text),
            bin: Some(std::borrow::Cow::Owned(self.bin)),
        };
        glb.to_vec().map_err(std::io::Error::other)
    }
}
