//! The built-in N-link planar arm: joint angles in, end-effector position out.
//!
//! Joint `i` turns link `i` relative to link `i − 1` (the first relative to the x axis);
//! angles are in radians, lengths in the user's unit. A joint can be frozen at an angle
//! from the start, or freeze at run time after a given number of plant calls (the seed's
//! 4.3 experiment: the plant changes under the learner's feet).

mod obstacles;

pub use obstacles::{clearance, segment_distance, Obstacle};

use gdmi_plant::{Plant, PlantError, PlantFactory};

mod reach;

/// What the arm reports as its outcome, component by component.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArmOutput {
    /// End-effector x.
    X,
    /// End-effector y.
    Y,
    /// Absolute orientation of the last link, radians in (−π, π].
    Orientation,
    /// Position of joint `i` (0 is the base; the last joint is the elbow before the
    /// last link).
    JointX(usize),
    JointY(usize),
    /// The least distance from any link to any obstacle's edge (negative inside one).
    Clearance,
}

impl ArmOutput {
    /// The outcome names a spec may use; `<joint>_x` and `<joint>_y` name the position of
    /// a joint by its action's name.
    pub const NAMES: [&'static str; 6] =
        ["x", "y", "orientation", "elbow_x", "elbow_y", "clearance"];

    /// The output called `name` on an arm of `links` links whose joints are turned by the
    /// actions named `joints`, in order: one of [`ArmOutput::NAMES`], or `<joint>_x`,
    /// `<joint>_y` for the position of the joint an action turns.
    pub fn from_name(name: &str, links: usize, joints: &[&str]) -> Option<Self> {
        let elbow = links.saturating_sub(1);
        let named = match name {
            "x" => Some(ArmOutput::X),
            "y" => Some(ArmOutput::Y),
            "orientation" => Some(ArmOutput::Orientation),
            "elbow_x" => Some(ArmOutput::JointX(elbow)),
            "elbow_y" => Some(ArmOutput::JointY(elbow)),
            "clearance" => Some(ArmOutput::Clearance),
            _ => None,
        };
        named.or_else(|| {
            let (joint, axis) = name.rsplit_once('_')?;
            let j = joints.iter().position(|&n| n == joint)?;
            match axis {
                "x" => Some(ArmOutput::JointX(j)),
                "y" => Some(ArmOutput::JointY(j)),
                _ => None,
            }
        })
    }
}

/// A joint that freezes during a run: after `after_calls` plant calls, joint `joint`
/// stays at the angle it had in the last of them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RuntimeFreeze {
    pub joint: usize,
    pub after_calls: usize,
}

/// The arm's geometry and limits. Checked by whoever builds it (lengths positive,
/// `lo ≤ hi`, as many limits as links).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmConfig {
    pub links: Vec<f64>,
    pub base: [f64; 2],
    /// Joint ranges (radians); commanded angles outside them are clamped by the arm.
    pub limits: Vec<(f64, f64)>,
    /// Joints frozen from the start, at the given angle.
    pub frozen: Vec<Option<f64>>,
    pub runtime_freeze: Option<RuntimeFreeze>,
    pub outputs: Vec<ArmOutput>,
    /// Discs whose distance the `clearance` output reports.
    pub obstacles: Vec<Obstacle>,
}

impl ArmConfig {
    /// An arm with the given links, joints over the whole circle, reporting x and y.
    pub fn planar(links: Vec<f64>) -> Self {
        let n = links.len();
        ArmConfig {
            links,
            base: [0.0, 0.0],
            limits: vec![(-std::f64::consts::PI, std::f64::consts::PI); n],
            frozen: vec![None; n],
            runtime_freeze: None,
            outputs: vec![ArmOutput::X, ArmOutput::Y],
            obstacles: vec![],
        }
    }

    /// The arm's total length: the outer radius of its workspace.
    pub fn reach(&self) -> f64 {
        self.links.iter().sum()
    }

    /// The inner radius of the workspace when every joint turns freely: the longest link
    /// less all the others, or zero.
    pub fn inner_radius(&self) -> f64 {
        let longest = self.links.iter().cloned().fold(0.0, f64::max);
        (2.0 * longest - self.reach()).max(0.0)
    }
}

/// The arm plant.
#[derive(Debug, Clone)]
pub struct Arm {
    config: ArmConfig,
    /// The angles of the last executed configuration (the arm's present state).
    angles: Vec<f64>,
    /// Frozen joints now, including any runtime freeze that has happened.
    frozen: Vec<Option<f64>>,
    calls: usize,
}

impl Arm {
    pub fn new(config: ArmConfig) -> Self {
        let angles = config
            .frozen
            .iter()
            .map(|f| f.unwrap_or(0.0))
            .collect::<Vec<_>>();
        Arm {
            frozen: config.frozen.clone(),
            angles,
            config,
            calls: 0,
        }
    }

    pub fn config(&self) -> &ArmConfig {
        &self.config
    }

    /// The angles the arm actually takes for a commanded action: frozen joints keep their
    /// angle, the others are clamped to their limits.
    fn effective_angle(&self, i: usize, commanded: f64) -> f64 {
        match self.frozen[i] {
            Some(angle) => angle,
            None => {
                let (lo, hi) = self.config.limits[i];
                commanded.clamp(lo, hi)
            }
        }
    }

    /// The base, every joint and the end effector, for drawing the arm.
    pub fn joint_positions(&self, action: &[f64]) -> Vec<[f64; 2]> {
        let mut points = vec![self.config.base];
        let (mut x, mut y, mut phi) = (self.config.base[0], self.config.base[1], 0.0);
        for (i, &l) in self.config.links.iter().enumerate() {
            phi += self.effective_angle(i, action[i]);
            x += l * phi.cos();
            y += l * phi.sin();
            points.push([x, y]);
        }
        points
    }
}

impl Plant for Arm {
    fn action_dim(&self) -> usize {
        self.config.links.len()
    }

    fn outcome_dim(&self) -> usize {
        self.config.outputs.len()
    }

    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        if action.len() != self.config.links.len() || outcome.len() != self.config.outputs.len() {
            return Err(PlantError::Failed(format!(
                "the arm takes {} joint angles and gives {} outcomes, got {} and {}",
                self.config.links.len(),
                self.config.outputs.len(),
                action.len(),
                outcome.len()
            )));
        }
        let (mut x, mut y, mut phi) = (self.config.base[0], self.config.base[1], 0.0);
        let mut points = Vec::with_capacity(self.config.links.len() + 1);
        points.push([x, y]);
        for (i, &l) in self.config.links.iter().enumerate() {
            let theta = self.effective_angle(i, action[i]);
            self.angles[i] = theta;
            phi += theta;
            let (s, c) = phi.sin_cos();
            x += l * c;
            y += l * s;
            points.push([x, y]);
        }
        for (o, kind) in outcome.iter_mut().zip(&self.config.outputs) {
            *o = match *kind {
                ArmOutput::X => x,
                ArmOutput::Y => y,
                ArmOutput::Orientation => wrap_angle(phi),
                ArmOutput::JointX(j) => points[j.min(points.len() - 1)][0],
                ArmOutput::JointY(j) => points[j.min(points.len() - 1)][1],
                ArmOutput::Clearance => clearance(&points, &self.config.obstacles),
            };
        }
        self.calls += 1;
        if let Some(f) = self.config.runtime_freeze {
            if self.calls == f.after_calls {
                self.frozen[f.joint] = Some(self.angles[f.joint]);
            }
        }
        Ok(())
    }

    fn state_dim(&self) -> usize {
        self.config.links.len()
    }

    /// The present joint angles, divided by π.
    fn state(&self, state: &mut [f64]) {
        for (s, a) in state.iter_mut().zip(&self.angles) {
            *s = a / std::f64::consts::PI;
        }
    }

    fn reset(&mut self) {
        *self = Arm::new(self.config.clone());
    }
}

/// Wraps an angle into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

/// Builds arms from one configuration.
#[derive(Debug, Clone)]
pub struct ArmFactory {
    pub config: ArmConfig,
}

impl PlantFactory for ArmFactory {
    fn describe(&self) -> String {
        format!("planar arm with {} links", self.config.links.len())
    }

    fn fingerprint(&self) -> String {
        let c = &self.config;
        format!(
            "arm links {:?} base {:?} limits {:?} frozen {:?} freeze {:?} outputs {:?}{}",
            c.links,
            c.base,
            c.limits,
            c.frozen,
            c.runtime_freeze,
            c.outputs,
            // Arms without obstacles keep the fingerprint they had before obstacles.
            if c.obstacles.is_empty() {
                String::new()
            } else {
                format!(" obstacles {:?}", c.obstacles)
            }
        )
    }

    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Arm::new(self.config.clone())))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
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
}
