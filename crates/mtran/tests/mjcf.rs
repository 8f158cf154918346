//! The MJCF export: the document a MuJoCo user gets from `mjcf` and `to_mjcf`, checked as XML
//! (loading it in MuJoCo itself is `tests/test_mjcf.py`).

use mtran::Scenario;
use mtran::mjcf::to_mjcf;
use mtran_core::robot::Robot;
use mtran_sim::{SimConfig, Simulator};
use std::path::PathBuf;
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|v| v.parse().unwrap()).collect()
}

fn fig12() -> Simulator {
    let s = Scenario::load(root().join("scenarios/fig12_under_obstacle.ron")).unwrap();
    Simulator::new(s.robot().unwrap(), s.physics, s.obstacles, None).unwrap()
}

#[test]
fn every_body_joint_and_actuator_is_in_the_tree_with_mtrans_masses() {
    let sim = fig12();
    let xml = to_mjcf(&sim);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let robot = sim.robot();
    let bodies: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("body")).collect();
    assert_eq!(bodies.len(), robot.bodies().len());
    for info in robot.bodies() {
        // Depth-first order is not body order in general, but every body is there once.
        assert_eq!(bodies.iter().filter(|x| x.attribute("name") == Some(&info.name)).count(), 1, "{}", info.name);
    }
    // One free root at the top, one hinge per joint inside its child body, nested as the tree.
    let top: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("worldbody"))
        .flat_map(|w| w.children())
        .filter(|n| n.has_tag_name("body"))
        .collect();
    assert_eq!(top.len(), 1);
    assert!(
        top[0].children().any(|c| c.has_tag_name("freejoint") && c.attribute("name") == Some(mtran::mjcf::ROOT_JOINT))
    );
    for j in robot.joints() {
        let child = bodies.iter().find(|b| b.attribute("name") == Some(&robot.bodies()[j.child].name)).unwrap();
        let parent = child.parent().unwrap();
        assert_eq!(parent.attribute("name"), Some(robot.bodies()[j.parent].name.as_str()));
        let hinge = child.children().find(|c| c.has_tag_name("joint")).unwrap();
        assert_eq!(hinge.attribute("type"), Some("hinge"));
        let range = numbers(hinge.attribute("range").unwrap());
        assert!(range[0] <= 0.0 && range[1] >= 0.0 && (range[1] - range[0] - std::f64::consts::PI).abs() < 1e-9);
    }
    // The masses the physics uses: 0.18 kg per block, 0.04 kg per link.
    let mut total = 0.0;
    for (bi, info) in robot.bodies().iter().enumerate() {
        let b = bodies.iter().find(|b| b.attribute("name") == Some(&info.name)).unwrap();
        let inertial = b.children().find(|c| c.has_tag_name("inertial")).unwrap();
        let mass: f64 = inertial.attribute("mass").unwrap().parse().unwrap();
        let expected = if info.blocks.is_empty() { 0.04 } else { 0.18 * info.blocks.len() as f64 };
        assert!((mass - expected).abs() < 1e-6, "{}: {mass}", info.name);
        // The centre of mass, principal moments and principal axes (w x y z) as the physics has them.
        let bm = sim.body_mass(bi);
        assert!((mass - bm.mass).abs() < 1e-9);
        let near =
            |a: Vec<f64>, b: &[f64], tol: f64| a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < tol);
        assert!(near(numbers(inertial.attribute("pos").unwrap()), bm.com.coords.as_slice(), 1e-9), "{}", info.name);
        let moments = numbers(inertial.attribute("diaginertia").unwrap());
        assert!(near(moments.clone(), bm.principal_inertia.as_slice(), 1e-12) && moments.iter().all(|&i| i > 0.0));
        let q = numbers(inertial.attribute("quat").unwrap());
        let f = bm.principal_frame;
        let expected = [f.w, f.i, f.j, f.k];
        let dot: f64 = q.iter().zip(expected).map(|(a, b)| a * b).sum();
        assert!((dot.abs() - 1.0).abs() < 1e-9, "{}: inertial quat {q:?}, principal frame {expected:?}", info.name);
        let geoms = b.children().filter(|c| c.has_tag_name("geom") && c.attribute("type") == Some("mesh")).count();
        assert_eq!(geoms, info.blocks.len());
        total += mass;
    }
    assert!((total - 3.6).abs() < 1e-5);
    // One actuator per joint in actuator order, with mtran's motor law.
    let c = sim.config().motor;
    let acts: Vec<_> = doc.descendants().filter(|n| n.has_tag_name("general")).collect();
    assert_eq!(acts.iter().map(|a| a.attribute("joint").unwrap()).collect::<Vec<_>>(), robot.actuator_names());
    for a in &acts {
        assert_eq!(numbers(a.attribute("gainprm").unwrap()), vec![c.stiffness]);
        assert_eq!(numbers(a.attribute("biasprm").unwrap()), vec![0.0, -c.stiffness, -c.damping]);
        assert_eq!(numbers(a.attribute("forcerange").unwrap()), vec![-c.max_torque, c.max_torque]);
    }
    // The step, and the bar of fig12 at its place (m, half extents).
    let option = doc.descendants().find(|n| n.has_tag_name("option")).unwrap();
    assert!((numbers(option.attribute("timestep").unwrap())[0] - sim.config().dt).abs() < 1e-9);
    let bar = doc.descendants().find(|n| n.attribute("name") == Some("obstacle1")).unwrap();
    let close = |a: Vec<f64>, b: [f64; 3]| a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-9);
    assert!(close(numbers(bar.attribute("size").unwrap()), [0.06, 0.72, 0.03]));
    assert!(close(numbers(bar.attribute("pos").unwrap()), [0.54, 0.0, 0.1344]));
}

#[test]
fn the_robot_does_not_collide_with_itself_and_does_with_the_world() {
    let xml = to_mjcf(&Simulator::new(Robot::nine_module(), SimConfig::default(), vec![], None).unwrap());
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let default_geom = doc
        .descendants()
        .find(|n| n.has_tag_name("default"))
        .unwrap()
        .children()
        .find(|c| c.has_tag_name("geom"))
        .unwrap();
    let (ct, ca) = (default_geom.attribute("contype").unwrap(), default_geom.attribute("conaffinity").unwrap());
    let world = doc.descendants().find(|n| n.attribute("class") == Some("world")).unwrap();
    let wg = world.children().find(|c| c.has_tag_name("geom")).unwrap();
    let (wt, wa) = (wg.attribute("contype").unwrap(), wg.attribute("conaffinity").unwrap());
    let bits = |s: &str| s.parse::<u32>().unwrap();
    assert_eq!(bits(ct) & bits(ca), 0, "robot geoms would collide with each other");
    assert_ne!(bits(ct) & bits(wa), 0, "robot and world geoms would not collide");
    assert_ne!(bits(wt) & bits(ca), 0);
}

#[test]
fn the_command_writes_a_file_and_refuses_bad_input() {
    let out_dir = std::env::temp_dir().join(format!("mtran-mjcf-{}", std::process::id()));
    std::fs::create_dir_all(&out_dir).unwrap();
    let out = out_dir.join("fig12.xml");
    let run = |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_mjcf")).args(args).current_dir(root()).output().unwrap();
    let r = run(&["--scenario", "scenarios/fig12_under_obstacle.ron", "-o", out.to_str().unwrap()]);
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    let xml = std::fs::read_to_string(&out).unwrap();
    assert_eq!(xml, to_mjcf(&fig12()));
    // The robot file alone, to standard output.
    let r = run(&["--robot", "scenarios/robots/nine_module.ron"]);
    assert!(r.status.success());
    assert!(String::from_utf8(r.stdout).unwrap().contains("<mujoco model=\"nine_module\">"));
    // A missing robot file and a broken scenario: exit 2, the file named, nothing written.
    let r = run(&["--robot", "no/such/robot.ron", "-o", out_dir.join("x.xml").to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&r.stderr).contains("no/such/robot.ron"));
    assert!(!out_dir.join("x.xml").exists());
    let bad = out_dir.join("bad.ron");
    std::fs::write(&bad, "(name: \"x\", robot: Builtin(\"nine_module\"), bounds: 3)").unwrap();
    let r = run(&["--scenario", bad.to_str().unwrap()]);
    assert_eq!(r.status.code(), Some(2));
    let err = String::from_utf8_lossy(&r.stderr).to_string();
    assert!(err.contains("bad.ron:1:"), "{err}");
    std::fs::remove_dir_all(&out_dir).unwrap();
}
