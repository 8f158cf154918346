//! The statics of a reconfiguration motion held still at one of its configurations: the
//! gravity torque its joints bear ([`gravity_torque`]) and whether the robot stands
//! ([`stands`]).

use mtran_core::robot::Block;
use mtran_sim::{SimConfig, Simulator};
use nalgebra::{Isometry3, Vector3};

/// The largest gravity torque (N m) either joint of module `m` bears holding the moving blocks
/// `moving` ([`moved_blocks`]) still, its block `held` at `held_pose`: about the held block's
/// axis the link and every moving block, about the free block's axis what it carries.
pub(super) fn gravity_torque(
    sim: &Simulator,
    held_pose: &Isometry3<f64>,
    moving: &[(usize, Block, Isometry3<f64>)],
) -> f64 {
    let config = sim.config();
    let (g, u) = (9.81, mtran_core::units::U);
    let free_pose = moving[0].2;
    let about = |axis_pose: &Isometry3<f64>, masses: &mut dyn Iterator<Item = (Vector3<f64>, f64)>| {
        let (p, a) = (axis_pose.translation.vector, axis_pose.rotation * Vector3::y());
        let moment: Vector3<f64> = masses.map(|(r, mass)| (r - p).cross(&Vector3::new(0.0, 0.0, -mass * g))).sum();
        (a.dot(&moment) * u).abs()
    };
    let blocks = || moving.iter().map(|(_, _, pose)| (pose.translation.vector, config.block_mass));
    let link = (held_pose.translation.vector + free_pose.translation.vector) / 2.0;
    let held_axis = about(held_pose, &mut blocks().chain([(link, config.link_mass)]));
    let free_axis = about(&free_pose, &mut blocks());
    held_axis.max(free_axis)
}

/// How far inside the support polygon the centre of mass must stay, u.
const STANCE_MARGIN_U: f64 = 0.1;

/// Whether the robot, every block at `blocks` but the moving ones at their frames in `moving`,
/// stands: its centre of mass (the simulator's block and link masses) over the convex hull
/// of the corners of its blocks' boxes that touch the ground (within 0.05 u), at least
/// [`STANCE_MARGIN_U`] inside. Statics only: what tips held still tips moving.
pub(super) fn stands(
    config: &SimConfig,
    blocks: &[[Isometry3<f64>; 2]],
    moving: &[(usize, Block, Isometry3<f64>)],
) -> bool {
    let mut frames = blocks.to_vec();
    for (k, b, pose) in moving {
        frames[*k][b.index()] = *pose;
    }
    // Each link at its blocks' midpoint.
    let (block, link) = (config.block_mass, config.link_mass);
    let (mut sum, mut mass) = (Vector3::zeros(), 0.0);
    let mut feet = Vec::new();
    for pair in &frames {
        let (a, b) = (pair[0].translation.vector, pair[1].translation.vector);
        sum += (a + b) * block + (a + b) / 2.0 * link;
        mass += 2.0 * block + link;
        for pose in pair {
            for corner in
                [-0.5, 0.5].iter().flat_map(|x| [-0.5, 0.5].iter().flat_map(move |y| [-0.5, 0.5].map(|z| [*x, *y, z])))
            {
                let w = pose * nalgebra::Point3::new(corner[0], corner[1], corner[2]);
                if w.z <= 0.05 {
                    feet.push([w.x, w.y]);
                }
            }
        }
    }
    let centre = sum / mass;
    inside_hull(&feet, [centre.x, centre.y], STANCE_MARGIN_U)
}

/// Whether `point` lies inside the convex hull of `points` by at least `margin` (a hull of
/// fewer than three corners holds nothing).
fn inside_hull(points: &[[f64; 2]], point: [f64; 2], margin: f64) -> bool {
    let mut p: Vec<[f64; 2]> = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup_by(|a, b| (a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
    if p.len() < 3 {
        return false;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
    // Andrew's monotone chain, counter-clockwise.
    let mut hull: Vec<[f64; 2]> = Vec::new();
    for pass in [false, true] {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &[f64; 2]>> =
            if pass { Box::new(p.iter().rev()) } else { Box::new(p.iter()) };
        for &q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    if hull.len() < 3 {
        return false;
    }
    (0..hull.len()).all(|i| {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let edge = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        cross(a, b, point) / edge >= margin
    })
}

#[cfg(test)]
mod tests {
    use super::super::pivot::{carried_modules, moved_blocks};
    use super::*;
    use mtran_core::robot::Robot;
    use mtran_sim::Pose2;

    #[test]
    fn the_centre_of_mass_must_stand_over_the_feet() {
        let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0], [0.5, 0.5]];
        assert!(inside_hull(&square, [0.5, 0.5], 0.1));
        assert!(!inside_hull(&square, [0.95, 0.5], 0.1), "0.05 u from an edge");
        assert!(!inside_hull(&square, [1.5, 0.5], 0.0));
        assert!(!inside_hull(&[[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]], [1.0, 0.0], 0.0), "a line holds nothing");
        // caterpillar9 flat stands; with C7 lifting C8 and C9 a quarter turn it still does (six
        // and a half modules on the ground); caterpillar3 with C3 held out 4 u beyond its
        // place, a unit up, does not (the centre of mass beyond C2's end).
        let flat = |name: &str| {
            let robot = Robot::builtin(name).unwrap();
            let sim = Simulator::new(robot.clone(), SimConfig::default(), vec![], None).unwrap();
            let state = sim.settle(Pose2 { x: 0.0, y: 0.0, theta_deg: 0.0 }, 1.0, None).unwrap();
            (robot, sim.block_frames_of(&state).unwrap())
        };
        let (robot, blocks) = flat("caterpillar9");
        assert!(stands(&SimConfig::default(), &blocks, &[]));
        let m = robot.module_index("C7").unwrap();
        let carried = carried_modules(&robot, m, Block::B);
        let up = [90.0, -90.0].map(|q| moved_blocks(&blocks, m, Block::A, &carried, &[q, 0.0]));
        let lifted = up.iter().find(|mv| mv.iter().all(|(_, _, p)| p.translation.z > 0.4)).expect("one way is up");
        assert!(stands(&SimConfig::default(), &blocks, lifted));
        let (robot, blocks) = flat("caterpillar3");
        assert!(stands(&SimConfig::default(), &blocks, &[]));
        let c3 = robot.module_index("C3").unwrap();
        let away = Isometry3::translation(4.0, 0.0, 1.0);
        let held_out = [Block::A, Block::B].map(|b| (c3, b, away * blocks[c3][b.index()]));
        assert!(!stands(&SimConfig::default(), &blocks, &held_out));
    }
}
