//! What the arm is: its links, base, joint limits and freezes, and the outputs it
//! reports — the configuration an [`Arm`](crate::Arm) is built from.

use crate::Obstacle;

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
