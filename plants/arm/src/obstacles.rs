//! Circular obstacles in the arm's plane, and the arm's clearance from them.

/// A disc the arm should keep clear of.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Obstacle {
    pub center: [f64; 2],
    pub radius: f64,
}

/// The distance from `p` to the segment `a`–`b`.
pub fn segment_distance(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (cx, cy) = (a[0] + t * dx, a[1] + t * dy);
    (p[0] - cx).hypot(p[1] - cy)
}

/// The least distance from any link (the segments between consecutive `points`) to any
/// obstacle's edge: negative when a link passes inside an obstacle, `+∞` without any.
pub fn clearance(points: &[[f64; 2]], obstacles: &[Obstacle]) -> f64 {
    let mut least = f64::INFINITY;
    for o in obstacles {
        for link in points.windows(2) {
            least = least.min(segment_distance(o.center, link[0], link[1]) - o.radius);
        }
    }
    least
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distances_to_a_segment() {
        let (a, b) = ([0.0, 0.0], [2.0, 0.0]);
        assert!((segment_distance([1.0, 1.0], a, b) - 1.0).abs() < 1e-12);
        assert!((segment_distance([3.0, 0.0], a, b) - 1.0).abs() < 1e-12);
        assert!((segment_distance([-3.0, 4.0], a, b) - 5.0).abs() < 1e-12);
        assert!((segment_distance([1.0, 1.0], a, a) - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn clearance_is_negative_inside_an_obstacle() {
        let arm = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]];
        let near = Obstacle {
            center: [2.0, 0.5],
            radius: 0.25,
        };
        assert!((clearance(&arm, &[near]) - 0.75).abs() < 1e-12);
        let hit = Obstacle {
            center: [0.5, 0.1],
            radius: 0.3,
        };
        assert!((clearance(&arm, &[near, hit]) + 0.2).abs() < 1e-12);
        assert_eq!(clearance(&arm, &[]), f64::INFINITY);
    }
}
