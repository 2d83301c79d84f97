//! The core's URDF kinematics against an independent implementation: the `k` crate (openrr),
//! which reads the same URDF files itself, on 10^4 configurations drawn uniformly inside the
//! limits, for every robot of `common` (the two shipped, and two that are not).
//!
//! Every joint's frame origin and the tool frame (position and orientation) agree within
//! 1e-5 m and 1e-5 rad.

mod common;

use armflow_core::rng::{Prng, SeedableRng};

/// Configurations per robot.
const DRAWS: usize = 10_000;

/// The tolerance, metres and radians.
const TOLERANCE: f64 = 1e-5;

#[test]
fn forward_kinematics_agree_with_the_k_crate() {
    for robot in common::all() {
        let imported = common::imported(&robot);
        let check = imported.spec.build_dyn().unwrap();
        let tree = k::Chain::<f64>::from_urdf_file(&robot.options.urdf).unwrap();
        let base = tree.find_link(&robot.options.base_link).unwrap();
        let tip = tree.find_link(&robot.options.tip_link).unwrap();
        let serial = k::SerialChain::from_end_to_root(tip, base);
        assert_eq!(serial.dof(), check.joints(), "{}", robot.name);
        // The child link of each revolute joint: each body's first link.
        let bodies: Vec<&k::Node<f64>> = imported
            .chain
            .bodies
            .iter()
            .map(|b| tree.find_link(b.name()).unwrap())
            .collect();
        let tool = robot.options.tool.unwrap_or([0.0; 3]);
        let mut rng = Prng::seed_from_u64(5);
        let mut q = vec![0.0f32; check.joints()];
        let (mut worst_m, mut worst_rad) = (0.0f64, 0.0f64);
        for _ in 0..DRAWS {
            check.uniform(&mut rng, &mut q);
            let q64: Vec<f64> = q.iter().map(|&v| f64::from(v)).collect();
            serial.set_joint_positions(&q64).unwrap();
            tree.update_transforms();
            let base_inv = base.world_transform().unwrap().inverse();
            // Frame origins: base, then each joint's.
            let points = check.points(&q);
            for (node, p) in bodies.iter().zip(&points) {
                let want = (base_inv * node.world_transform().unwrap())
                    .translation
                    .vector;
                let d = (0..3)
                    .map(|c| (f64::from(p[c]) - want[c]).powi(2))
                    .sum::<f64>();
                worst_m = worst_m.max(d.sqrt());
            }
            // The tool frame.
            let frame = base_inv * tip.world_transform().unwrap();
            let want = frame * k::nalgebra::Point3::new(tool[0], tool[1], tool[2]);
            let (p, r) = check.tool_pose(&q);
            let d = (0..3)
                .map(|c| (f64::from(p[c]) - want[c]).powi(2))
                .sum::<f64>();
            worst_m = worst_m.max(d.sqrt());
            let ours = k::nalgebra::UnitQuaternion::from_quaternion(k::nalgebra::Quaternion::new(
                f64::from(r[3]),
                f64::from(r[0]),
                f64::from(r[1]),
                f64::from(r[2]),
            ));
            worst_rad = worst_rad.max(ours.angle_to(&frame.rotation));
        }
        println!(
            "{}: {DRAWS} configurations, worst {worst_m:.2e} m, {worst_rad:.2e} rad",
            robot.name
        );
        assert!(worst_m <= TOLERANCE, "{}: {worst_m} m", robot.name);
        assert!(worst_rad <= TOLERANCE, "{}: {worst_rad} rad", robot.name);
    }
}
