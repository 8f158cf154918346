//! MJCF export: the robot of a [`Simulator`] as MuJoCo's XML model, with its ground and
//! obstacles, so that the same robot can be run in MuJoCo (and what reads MJCF).
//!
//! What the file holds, all taken from the physics model mtran runs:
//! - one `<body>` per rigid body ([`Robot::bodies`](mtran_core::robot::Robot::bodies), named
//!   after it), nested along the joint tree, the root with a `<freejoint name="mtran_root"/>`;
//!   the robot stands in its assembled pose just above the ground with Module 1 at the
//!   origin heading `+x` (as [`Simulator::initial_state`] places it at `(0, 0, 0)`);
//! - each body's `<inertial>`: the mass, centre of mass and principal inertia the physics
//!   uses ([`Simulator::body_mass`]);
//! - one geom per block: a mesh whose convex hull is the block's collider (the same points,
//!   [`mtran_sim::block_shape`]); a link has no collider in mtran, and here two thin side
//!   plates that only draw (`contype="0" conaffinity="0"`);
//! - a `hinge` per joint, named after its actuator, at the joint's axis, with its range;
//!   `qpos` 0 is the assembled pose and a positive coordinate turns the child right-handed
//!   about the axis, as in mtran ([`JointInfo::target`](mtran_core::robot::JointInfo::target));
//! - one `<general>` actuator per joint, in actuator (oscillator) order, that reproduces
//!   mtran's motor law `k (q* - q) + d (dq*/dt - dq/dt)` capped at the stall torque: gain
//!   `k`, affine bias `(0, -k, -d)`, force range `+-max_torque`, and the control
//!   `ctrl = q* + (d / k) dq*/dt` (the ratio is the custom numeric `mtran_ctrl_rate_gain`);
//! - the ground (a plane, `z = 0`) and the obstacles (boxes), with the robot's friction;
//!   contacts between the robot's own geoms are off (`contype`/`conaffinity`), as in mtran;
//! - the time step and gravity; every other solver setting is MuJoCo's default.
//!
//! Lengths are metres, angles radians, Z up.

use mtran_core::units::U;
use mtran_sim::{Pose2, SimConfig, Simulator};
use nalgebra::{Isometry3, UnitQuaternion, Vector3};
use quick_xml::Writer;
use quick_xml::events::{BytesText, Event};
use std::io::{self, Cursor};

/// The name of the root body's free joint (the hinges take their actuators' names).
pub const ROOT_JOINT: &str = "mtran_root";

/// Collision bits: robot geoms collide with the world's and not with each other.
const ROBOT_BITS: (&str, &str) = ("1", "2");
const WORLD_BITS: (&str, &str) = ("2", "1");

/// The robot of `sim` among its obstacles as an MJCF document (UTF-8 XML).
pub fn to_mjcf(sim: &Simulator) -> String {
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    write_model(&mut w, sim).expect("writing to memory does not fail");
    String::from_utf8(w.into_inner().into_inner()).expect("the writer writes UTF-8")
}

/// A number for the file: shortest form that round-trips, exponent for the very small.
fn num(x: f64) -> String {
    debug_assert!(x.is_finite(), "a non-finite number in the model: {x}");
    if x.abs() < 1e-12 || !x.is_finite() {
        return "0".into();
    }
    if x.abs() >= 1e-4 { format!("{}", (x * 1e12).round() / 1e12) } else { format!("{x:e}") }
}

fn nums(xs: &[f64]) -> String {
    xs.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ")
}

fn pos_of(p: &Isometry3<f64>) -> String {
    let t = p.translation.vector;
    nums(&[t.x, t.y, t.z])
}

fn quat_of(q: &UnitQuaternion<f64>) -> String {
    nums(&[q.w, q.i, q.j, q.k])
}

fn srgb(m: usize) -> String {
    let [r, g, b] = crate::glb::module_srgb(m);
    format!("{} {} {} 1", num(r as f64 / 255.0), num(g as f64 / 255.0), num(b as f64 / 255.0))
}

/// The placement of the robot's root body: as [`Simulator::initial_state`] puts it at the
/// origin.
fn root_placement(sim: &Simulator) -> Isometry3<f64> {
    let s = sim.initial_state(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }).expect("the origin is a valid start");
    let r = s.root_pose.map(|v| v as f64);
    Isometry3::from_parts(
        Vector3::new(r[0], r[1], r[2]).into(),
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(r[6], r[3], r[4], r[5])),
    )
}

/// `d / k`: the weight of the target's rate in an actuator's control (0 without a position
/// gain, where the servo cannot carry the rate term).
pub fn ctrl_rate_gain(cfg: &SimConfig) -> f64 {
    if cfg.motor.stiffness > 0.0 { cfg.motor.damping / cfg.motor.stiffness } else { 0.0 }
}

fn write_model(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator) -> io::Result<()> {
    let robot = sim.robot();
    let cfg: &SimConfig = sim.config();
    let ratio = num(ctrl_rate_gain(cfg));
    w.write_event(Event::Comment(BytesText::new(&format!(
        " {}: exported by mtran {} from its physics model (m, rad, Z up). The control of each actuator is \
         q* + {ratio} dq*/dt, q* and dq*/dt the joint's target and its rate (mtran.Oscillators.joint_targets). ",
        // `--` may not appear inside an XML comment.
        robot.name().replace("--", "- -"),
        env!("CARGO_PKG_VERSION"),
    ))))?;
    w.create_element("mujoco").with_attribute(("model", robot.name())).write_inner_content(|w| {
        w.create_element("compiler").with_attributes([("angle", "radian"), ("autolimits", "true")]).write_empty()?;
        let (dt, gravity) = (num(cfg.dt), format!("0 0 {}", num(mtran_sim::GRAVITY)));
        w.create_element("option")
            .with_attributes([("timestep", dt.as_str()), ("gravity", gravity.as_str())])
            .write_empty()?;
        w.create_element("custom").write_inner_content(|w| {
            w.create_element("numeric")
                .with_attributes([("name", "mtran_ctrl_rate_gain"), ("data", ratio.as_str())])
                .write_empty()?;
            Ok(())
        })?;
        write_defaults(w, cfg)?;
        write_assets(w, sim)?;
        w.create_element("worldbody").write_inner_content(|w| {
            w.create_element("light")
                .with_attributes([("name", "sun"), ("pos", "0 0 3"), ("dir", "0 0 -1"), ("directional", "true")])
                .write_empty()?;
            write_world(w, sim)?;
            write_body(w, sim, 0, root_placement(sim))
        })?;
        w.create_element("actuator").write_inner_content(|w| write_actuators(w, sim))?;
        Ok(())
    })?;
    Ok(())
}

fn write_defaults(w: &mut Writer<Cursor<Vec<u8>>>, cfg: &SimConfig) -> io::Result<()> {
    let friction = format!("{} 0.005 0.0001", num(cfg.friction));
    w.create_element("default").write_inner_content(|w| {
        w.create_element("geom")
            .with_attributes([
                ("contype", ROBOT_BITS.0),
                ("conaffinity", ROBOT_BITS.1),
                ("friction", friction.as_str()),
            ])
            .write_empty()?;
        w.create_element("default").with_attribute(("class", "world")).write_inner_content(|w| {
            w.create_element("geom")
                .with_attributes([("contype", WORLD_BITS.0), ("conaffinity", WORLD_BITS.1)])
                .write_empty()?;
            Ok(())
        })?;
        w.create_element("default").with_attribute(("class", "drawing")).write_inner_content(|w| {
            w.create_element("geom")
                .with_attributes([("contype", "0"), ("conaffinity", "0"), ("group", "1")])
                .write_empty()?;
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

fn write_assets(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator) -> io::Result<()> {
    w.create_element("asset").write_inner_content(|w| {
        for (name, end_x) in [("block_A", -0.5), ("block_B", 0.5)] {
            let v: Vec<f64> = mtran_sim::block_shape(end_x).iter().flat_map(|p| p.map(|c| c * U)).collect();
            let v = nums(&v);
            w.create_element("mesh").with_attributes([("name", name), ("vertex", v.as_str())]).write_empty()?;
        }
        w.create_element("texture")
            .with_attributes([
                ("name", "grid"),
                ("type", "2d"),
                ("builtin", "checker"),
                ("width", "256"),
                ("height", "256"),
                ("rgb1", "0.85 0.85 0.82"),
                ("rgb2", "0.72 0.72 0.70"),
            ])
            .write_empty()?;
        // One checker square per block (u): two per texture repeat.
        let rep = num(1.0 / (2.0 * U));
        let rep = format!("{rep} {rep}");
        w.create_element("material")
            .with_attributes([
                ("name", "ground"),
                ("texture", "grid"),
                ("texrepeat", rep.as_str()),
                ("texuniform", "true"),
            ])
            .write_empty()?;
        w.create_element("material")
            .with_attributes([("name", "obstacle"), ("rgba", "0.45 0.45 0.48 1")])
            .write_empty()?;
        for m in 0..sim.robot().module_count() {
            let rgba = srgb(m);
            let name = format!("module{}", m + 1);
            w.create_element("material")
                .with_attributes([("name", name.as_str()), ("rgba", rgba.as_str())])
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The ground and the obstacles.
fn write_world(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator) -> io::Result<()> {
    w.create_element("geom")
        .with_attributes([
            ("name", "ground"),
            ("class", "world"),
            ("type", "plane"),
            ("size", "0 0 0.05"),
            ("material", "ground"),
        ])
        .write_empty()?;
    for (k, o) in sim.obstacles().iter().enumerate() {
        let name = format!("obstacle{}", k + 1);
        let pos = nums(&o.center.map(|c| c * U));
        let size = nums(&o.size.map(|s| s * U / 2.0));
        let quat = quat_of(&UnitQuaternion::from_axis_angle(&Vector3::z_axis(), o.yaw_deg.to_radians()));
        w.create_element("geom")
            .with_attributes([
                ("name", name.as_str()),
                ("class", "world"),
                ("type", "box"),
                ("pos", pos.as_str()),
                ("quat", quat.as_str()),
                ("size", size.as_str()),
                ("material", "obstacle"),
            ])
            .write_empty()?;
    }
    Ok(())
}

/// Body `bi` at `placement` in its parent's frame, its joint (if it has a parent), inertial,
/// geoms and children.
fn write_body(
    w: &mut Writer<Cursor<Vec<u8>>>,
    sim: &Simulator,
    bi: usize,
    placement: Isometry3<f64>,
) -> io::Result<()> {
    let robot = sim.robot();
    let info = &robot.bodies()[bi];
    let (pos, quat) = (pos_of(&placement), quat_of(&placement.rotation));
    w.create_element("body")
        .with_attributes([("name", info.name.as_str()), ("pos", pos.as_str()), ("quat", quat.as_str())])
        .write_inner_content(|w| {
            match robot.joints().iter().position(|j| j.child == bi) {
                None => {
                    w.create_element("freejoint").with_attribute(("name", ROOT_JOINT)).write_empty()?;
                }
                Some(ji) => write_joint(w, sim, ji)?,
            }
            write_inertial(w, sim, bi)?;
            write_geoms(w, sim, bi)?;
            let here = sim.template_pose(bi);
            for j in robot.joints().iter().filter(|j| j.parent == bi) {
                write_body(w, sim, j.child, here.inverse() * sim.template_pose(j.child))?;
            }
            Ok(())
        })?;
    Ok(())
}

fn write_joint(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator, ji: usize) -> io::Result<()> {
    let robot = sim.robot();
    let j = &robot.joints()[ji];
    let name = &robot.description().actuators[j.actuator].name;
    let frame = sim.joint_frame(ji);
    let axis = frame.rotation * Vector3::x();
    let (lo, hi) = j.coordinate_limits();
    let (pos, axis, range) = (pos_of(&frame), nums(&[axis.x, axis.y, axis.z]), nums(&[lo, hi]));
    w.create_element("joint")
        .with_attributes([
            ("name", name.as_str()),
            ("type", "hinge"),
            ("pos", pos.as_str()),
            ("axis", axis.as_str()),
            ("range", range.as_str()),
        ])
        .write_empty()?;
    Ok(())
}

fn write_inertial(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator, bi: usize) -> io::Result<()> {
    let m = sim.body_mass(bi);
    let at = Isometry3::from_parts(m.com.coords.into(), m.principal_frame);
    let (pos, quat) = (pos_of(&at), quat_of(&at.rotation));
    let (mass, inertia) = (num(m.mass), nums(m.principal_inertia.as_slice()));
    w.create_element("inertial")
        .with_attributes([
            ("pos", pos.as_str()),
            ("quat", quat.as_str()),
            ("mass", mass.as_str()),
            ("diaginertia", inertia.as_str()),
        ])
        .write_empty()?;
    Ok(())
}

/// A block's hull mesh per block of the body; a link's two drawn side plates.
fn write_geoms(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator, bi: usize) -> io::Result<()> {
    let robot = sim.robot();
    let info = &robot.bodies()[bi];
    for &(m, blk) in &info.blocks {
        let k = m * 2 + blk.index();
        let (_, local) = sim.block_placements()[k];
        let name = format!("{}.{blk:?}", robot.description().modules[m].name);
        let (pos, quat) = (pos_of(&local), quat_of(&local.rotation));
        let material = format!("module{}", m + 1);
        let mesh = if blk.index() == 0 { "block_A" } else { "block_B" };
        w.create_element("geom")
            .with_attributes([
                ("name", name.as_str()),
                ("type", "mesh"),
                ("mesh", mesh),
                ("pos", pos.as_str()),
                ("quat", quat.as_str()),
                ("material", material.as_str()),
            ])
            .write_empty()?;
    }
    if let Some(m) = info.link_of {
        let material = format!("module{}", m + 1);
        let size = nums(&[0.5 * U, 0.02 * U, 0.15 * U]);
        for s in [-1.0, 1.0] {
            let pos = num(s * 0.53 * U);
            let pos = format!("0 {pos} 0");
            w.create_element("geom")
                .with_attributes([
                    ("class", "drawing"),
                    ("type", "box"),
                    ("pos", pos.as_str()),
                    ("size", size.as_str()),
                    ("material", material.as_str()),
                ])
                .write_empty()?;
        }
    }
    Ok(())
}

/// One position-and-rate servo per joint, in actuator order.
fn write_actuators(w: &mut Writer<Cursor<Vec<u8>>>, sim: &Simulator) -> io::Result<()> {
    let robot = sim.robot();
    let motor = sim.config().motor;
    let (gain, bias) = (num(motor.stiffness), nums(&[0.0, -motor.stiffness, -motor.damping]));
    let force = nums(&[-motor.max_torque, motor.max_torque]);
    for (i, a) in robot.description().actuators.iter().enumerate() {
        if !robot.joints().iter().any(|j| j.actuator == i) {
            continue;
        }
        w.create_element("general")
            .with_attributes([
                ("name", a.name.as_str()),
                ("joint", a.name.as_str()),
                ("gainprm", gain.as_str()),
                ("biastype", "affine"),
                ("biasprm", bias.as_str()),
                ("forcerange", force.as_str()),
            ])
            .write_empty()?;
    }
    Ok(())
}
