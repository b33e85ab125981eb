//! Tests of the arm's kinematics, limits, freezes and outputs.

use super::*;
use crate::{Obstacle, RuntimeFreeze};
use std::f64::consts::{FRAC_PI_2, PI};

fn run(arm: &mut Arm, action: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; arm.outcome_dim()];
    arm.execute(action, &mut out).unwrap();
    out
}

#[test]
fn forward_kinematics_of_known_configurations() {
    let mut arm = Arm::new(ArmConfig::planar(vec![1.0, 0.8, 0.6]));
    let out = run(&mut arm, &[0.0, 0.0, 0.0]);
    assert!((out[0] - 2.4).abs() < 1e-12 && out[1].abs() < 1e-12);
    // Up, then a right angle to the left, then folded back.
    let out = run(&mut arm, &[FRAC_PI_2, FRAC_PI_2, PI]);
    assert!((out[0] - (-0.8 + 0.6)).abs() < 1e-12, "{out:?}");
    assert!((out[1] - 1.0).abs() < 1e-12, "{out:?}");
}

#[test]
fn the_base_shifts_everything() {
    let mut config = ArmConfig::planar(vec![1.0]);
    config.base = [2.0, -1.0];
    let mut arm = Arm::new(config);
    let out = run(&mut arm, &[FRAC_PI_2]);
    assert!((out[0] - 2.0).abs() < 1e-12 && (out[1] - 0.0).abs() < 1e-12);
}

#[test]
fn limits_clamp_and_frozen_joints_ignore_commands() {
    let mut config = ArmConfig::planar(vec![1.0, 1.0]);
    config.limits[0] = (0.0, 0.5);
    config.frozen[1] = Some(FRAC_PI_2);
    let mut arm = Arm::new(config);
    let clamped = run(&mut arm, &[2.0, -1.0]);
    let direct = run(&mut arm, &[0.5, FRAC_PI_2]);
    assert!((clamped[0] - direct[0]).abs() < 1e-12 && (clamped[1] - direct[1]).abs() < 1e-12);
}

#[test]
fn a_runtime_freeze_holds_the_joint_from_that_call_on() {
    let mut config = ArmConfig::planar(vec![1.0, 1.0]);
    config.runtime_freeze = Some(RuntimeFreeze {
        joint: 1,
        after_calls: 2,
    });
    let mut arm = Arm::new(config);
    let first = run(&mut arm, &[0.0, 0.3]);
    let second = run(&mut arm, &[0.0, 0.7]);
    assert_ne!(first, second, "joint 1 still moves before the freeze");
    let third = run(&mut arm, &[0.0, -1.0]);
    assert!((third[0] - second[0]).abs() < 1e-12 && (third[1] - second[1]).abs() < 1e-12);
    arm.reset();
    let after_reset = run(&mut arm, &[0.0, 0.3]);
    assert_eq!(after_reset, first, "reset undoes a runtime freeze");
}

#[test]
fn orientation_is_the_sum_of_angles_wrapped() {
    let mut config = ArmConfig::planar(vec![1.0, 1.0]);
    config.outputs = vec![ArmOutput::Orientation];
    let mut arm = Arm::new(config);
    let out = run(&mut arm, &[3.0, 1.0]);
    assert!((out[0] - (4.0 - 2.0 * PI)).abs() < 1e-12);
}

#[test]
fn joint_outputs_are_named_by_their_actions() {
    let joints = ["q1", "q2", "q3"];
    assert_eq!(
        ArmOutput::from_name("q1_y", 3, &joints),
        Some(ArmOutput::JointY(0))
    );
    assert_eq!(
        ArmOutput::from_name("q3_x", 3, &joints),
        Some(ArmOutput::JointX(2))
    );
    assert_eq!(
        ArmOutput::from_name("elbow_x", 3, &joints),
        Some(ArmOutput::JointX(2))
    );
    assert_eq!(ArmOutput::from_name("q7_x", 3, &joints), None);
    assert_eq!(ArmOutput::from_name("q1_z", 3, &joints), None);
}

#[test]
fn elbow_and_clearance_outputs() {
    let mut config = ArmConfig::planar(vec![1.0, 1.0]);
    config.outputs = vec![
        ArmOutput::from_name("elbow_x", 2, &[]).unwrap(),
        ArmOutput::from_name("elbow_y", 2, &[]).unwrap(),
        ArmOutput::Clearance,
        ArmOutput::JointX(0),
    ];
    config.obstacles = vec![Obstacle {
        center: [2.0, 1.0],
        radius: 0.5,
    }];
    let mut arm = Arm::new(config);
    // Straight up the y axis: the elbow at (0, 1); the nearest point of the links to
    // the centre (2, 1) is the elbow, 2 away, so the clearance is 2 − 0.5.
    let o = run(&mut arm, &[FRAC_PI_2, 0.0]);
    assert!(o[0].abs() < 1e-12 && (o[1] - 1.0).abs() < 1e-12, "{o:?}");
    assert!((o[2] - 1.5).abs() < 1e-12, "{o:?}");
    assert_eq!(o[3], 0.0);
    // Along x, then up: the second link runs from (1, 0) to (1, 1), 1 from the centre.
    let o = run(&mut arm, &[0.0, FRAC_PI_2]);
    assert!((o[2] - 0.5).abs() < 1e-12, "{o:?}");
    // Bent through the obstacle: negative clearance.
    let o = run(&mut arm, &[0.0, PI / 4.0]);
    assert!(o[2] < 0.0, "{o:?}");
}

#[test]
fn workspace_radii() {
    let c = ArmConfig::planar(vec![1.0, 0.8, 0.6]);
    assert!((c.reach() - 2.4).abs() < 1e-12);
    assert_eq!(c.inner_radius(), 0.0);
    assert!((ArmConfig::planar(vec![3.0, 1.0]).inner_radius() - 2.0).abs() < 1e-12);
}

#[test]
fn the_state_is_the_last_configuration() {
    let mut arm = Arm::new(ArmConfig::planar(vec![1.0, 1.0]));
    run(&mut arm, &[PI / 2.0, -PI / 4.0]);
    let mut s = [0.0; 2];
    arm.state(&mut s);
    assert!((s[0] - 0.5).abs() < 1e-12 && (s[1] + 0.25).abs() < 1e-12);
}

#[test]
fn wrong_dimensions_are_an_error_not_a_panic() {
    let mut arm = Arm::new(ArmConfig::planar(vec![1.0, 1.0]));
    let mut out = [0.0; 2];
    assert!(arm.execute(&[0.0], &mut out).is_err());
}
