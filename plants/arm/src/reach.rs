//! Which points an arm reaches with one joint jammed: for the frozen-joint experiment,
//! which must know whether a jam left the goal reachable.

use crate::ArmConfig;

impl ArmConfig {
    /// Whether the end effector can come within `tolerance` of `point` with joint `joint`
    /// held at `angle` and every other joint free. `None` when that cannot be decided
    /// here: some joint has a range short of the full circle, or another joint is frozen.
    ///
    /// With joint k > 0 held, links k − 1 and k form one rigid link (the law of cosines
    /// gives its length) and the arm is an arm of one link fewer with free joints; with
    /// the base joint held, the first link is fixed and the rest turn about its tip. An
    /// arm of free joints reaches the annulus between `max(0, 2·longest − total)` and
    /// `total` about its base.
    pub fn reaches_with_jammed(
        &self,
        joint: usize,
        angle: f64,
        point: [f64; 2],
        tolerance: f64,
    ) -> Option<bool> {
        if !self.judges_jams_of(joint) {
            return None;
        }
        let l = &self.links;
        let (centre, rest): ([f64; 2], Vec<f64>) = if joint == 0 {
            (
                [
                    self.base[0] + l[0] * angle.cos(),
                    self.base[1] + l[0] * angle.sin(),
                ],
                l[1..].to_vec(),
            )
        } else {
            let (a, b) = (l[joint - 1], l[joint]);
            let merged = (a * a + b * b + 2.0 * a * b * angle.cos()).max(0.0).sqrt();
            let mut rest = l[..joint - 1].to_vec();
            rest.push(merged);
            rest.extend_from_slice(&l[joint + 1..]);
            (self.base, rest)
        };
        let r = ((point[0] - centre[0]).powi(2) + (point[1] - centre[1]).powi(2)).sqrt();
        let total: f64 = rest.iter().sum();
        let longest = rest.iter().cloned().fold(0.0, f64::max);
        let inner = (2.0 * longest - total).max(0.0);
        Some(r >= inner - tolerance && r <= total + tolerance)
    }

    /// Whether [`ArmConfig::reaches_with_jammed`] can tell which points a jam of `joint`
    /// leaves in reach: the arm has that joint, every joint turns the full circle, and no
    /// other joint is frozen.
    pub fn judges_jams_of(&self, joint: usize) -> bool {
        let full = |&(lo, hi): &(f64, f64)| hi - lo >= std::f64::consts::TAU - 1e-9;
        let others_free = self
            .frozen
            .iter()
            .enumerate()
            .all(|(i, f)| i == joint || f.is_none());
        joint < self.links.len() && self.limits.iter().all(full) && others_free
    }
}

#[cfg(test)]
mod tests {
    use crate::{Arm, ArmConfig};
    use gdmi_plant::Plant;
    use rand::{Rng, SeedableRng};

    #[test]
    fn a_jammed_elbow_leaves_an_annulus() {
        let c = ArmConfig::planar(vec![1.0, 0.8, 0.6]);
        // q2 straight: links 1 and 2 are one link of 1.8, with 0.6 beyond it.
        assert_eq!(c.reaches_with_jammed(1, 0.0, [2.4, 0.0], 1e-9), Some(true));
        assert_eq!(c.reaches_with_jammed(1, 0.0, [1.0, 0.0], 0.01), Some(false));
        assert_eq!(c.reaches_with_jammed(1, 0.0, [0.0, 1.3], 0.01), Some(true));
        // The base joint jammed pointing up: the rest turns about (0, 1).
        assert_eq!(
            c.reaches_with_jammed(0, std::f64::consts::FRAC_PI_2, [0.0, -0.5], 0.01),
            Some(false)
        );
        assert_eq!(
            c.reaches_with_jammed(0, std::f64::consts::FRAC_PI_2, [0.0, 2.4], 0.01),
            Some(true)
        );
        let mut limited = c.clone();
        limited.limits[2] = (-1.0, 1.0);
        assert_eq!(limited.reaches_with_jammed(1, 0.0, [2.4, 0.0], 0.01), None);
        assert_eq!(c.reaches_with_jammed(3, 0.0, [2.4, 0.0], 0.01), None);
    }

    #[test]
    fn every_configuration_with_the_joint_at_its_angle_is_judged_reachable() {
        let c = ArmConfig::planar(vec![1.0, 0.8, 0.6]);
        let mut arm = Arm::new(c.clone());
        let mut rng = rand::rngs::StdRng::seed_from_u64(3);
        let mut out = [0.0; 2];
        for _ in 0..2000 {
            let q: Vec<f64> = (0..3)
                .map(|_| rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI))
                .collect();
            arm.execute(&q, &mut out).unwrap();
            for k in 0..3 {
                assert_eq!(
                    c.reaches_with_jammed(k, q[k], out, 1e-9),
                    Some(true),
                    "{q:?} {k}"
                );
            }
        }
    }
}
