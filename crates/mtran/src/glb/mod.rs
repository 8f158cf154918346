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
//!
//! Where things are: this file (the entry point [`write_glb`], the module colours and the
//! turn into the file's frame), `scene.rs` ([`Surroundings`], [`Marker`], [`motion_of`] and
//! the ground), `meshes.rs` (the triangle meshes of the blocks, links, obstacles and markers),
//! `writer.rs` (the glTF document, its buffer and the GLB container), `animation.rs` (the
//! animation `motion`).

mod animation;
mod changing;
mod meshes;
mod scene;
mod writer;

pub use changing::{Stretch, write_glb_changing};
pub use scene::{Marker, Surroundings, motion_of};

use meshes::{block_mesh, box_mesh, link_mesh, marker_mesh};
use mtran_core::units::U;
use mtran_sim::{BodyFrame, Simulator};
use writer::Builder;

/// The rate at which `replay.glb` and `simulate --glb` sample the bodies' poses, Hz.
pub const RECORD_RATE_HZ: f64 = 30.0;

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
    write_surroundings(&mut b, around);
    if frames.len() >= 2 {
        b.animation(robot.bodies().len(), frames);
    }
    b.finish()
}

/// The ground, the obstacles and the markers of `around`, as nodes after the robot's.
fn write_surroundings(b: &mut Builder, around: &Surroundings) {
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
