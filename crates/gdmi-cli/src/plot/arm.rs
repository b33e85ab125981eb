//! The arm's learning sequence (the seed's figure 6), one panel per goal.

use super::svg_start;
use anyhow::bail;
use gdmi_core::{CallKind, Trace};
use gdmi_spec::Arm;
use gdmi_spec::{PlantBinding, Spec};
use std::fmt::Write;

/// The arm's learning sequence, one panel per goal (the seed's figure 6): the workspace,
/// the goal with its tolerance, every configuration tried (faint), the start (blue), the
/// farthest overshoot past the goal (orange), the last (green), and the end-effector path.
pub fn arm_sequence(spec: &Spec, traces: &[Trace]) -> anyhow::Result<String> {
    let PlantBinding::Arm(config) = &spec.plant else {
        bail!("--plot draws the arm's learning sequence; this spec's plant is not an arm");
    };
    let goal_names = spec.goal_names();
    let (Some(ix), Some(iy)) = (
        goal_names.iter().position(|n| *n == "x"),
        goal_names.iter().position(|n| *n == "y"),
    ) else {
        bail!("the arm plot needs goal components x and y");
    };
    let arm = Arm::new(config.clone());
    let reach = config.reach();
    let size = 360.0;
    let scale = size / (2.2 * reach);
    let panels = traces.len().max(1);
    let (w, h) = (size * panels as f64, size + 30.0);
    let mut svg = svg_start(w, h);
    for (p, trace) in traces.iter().enumerate() {
        let ox = p as f64 * size + size / 2.0 - config.base[0] * scale;
        let oy = size / 2.0 + 20.0 + config.base[1] * scale;
        let tx = |x: f64| ox + x * scale;
        let ty = |y: f64| oy - y * scale;
        let _ = writeln!(
            svg,
            r##"<circle cx="{}" cy="{}" r="{}" fill="none" stroke="#ccc" stroke-dasharray="4 3"/>"##,
            tx(config.base[0]),
            ty(config.base[1]),
            reach * scale
        );
        for o in &config.obstacles {
            let _ = writeln!(
                svg,
                r##"<circle cx="{}" cy="{}" r="{}" fill="#444" fill-opacity="0.25" stroke="#444"/>"##,
                tx(o.center[0]),
                ty(o.center[1]),
                o.radius * scale
            );
        }
        let Some(first) = trace.rows.first() else {
            continue;
        };
        let goal = [first.goal[ix], first.goal[iy]];
        let tol = spec.problem.goal[ix]
            .tolerance
            .max(spec.problem.goal[iy].tolerance);
        // A point the plant could not give (a failed call's NaN) is left out of its line.
        let point = |x: f64, y: f64| -> Option<String> {
            let (x, y) = (tx(x), ty(y));
            (x.is_finite() && y.is_finite()).then(|| format!("{x:.2},{y:.2}"))
        };
        let polyline = |action: &[f64], style: &str| -> String {
            let pts: Vec<String> = arm
                .joint_positions(action)
                .iter()
                .filter_map(|q| point(q[0], q[1]))
                .collect();
            format!(
                r#"<polyline points="{}" fill="none" {style}/>"#,
                pts.join(" ")
            )
        };
        for row in &trace.rows {
            let _ = writeln!(
                svg,
                "{}",
                polyline(&row.action, r##"stroke="#888" stroke-opacity="0.15""##)
            );
        }
        let path: Vec<String> = trace
            .rows
            .iter()
            .filter_map(|r| r.outcome.as_ref())
            .filter_map(|o| point(o[ix], o[iy]))
            .collect();
        let _ = writeln!(
            svg,
            r##"<polyline points="{}" fill="none" stroke="#555" stroke-width="0.8"/>"##,
            path.join(" ")
        );
        // The overshoot: the proposal that went farthest beyond the goal along the line
        // from the start's end effector through the goal.
        let start_tip = first
            .outcome
            .as_ref()
            .map(|o| [o[ix], o[iy]])
            .unwrap_or(goal);
        let dir = [goal[0] - start_tip[0], goal[1] - start_tip[1]];
        let len2 = dir[0] * dir[0] + dir[1] * dir[1];
        let overshoot = trace
            .rows
            .iter()
            .filter(|r| r.kind == CallKind::Proposed)
            .filter_map(|r| {
                r.outcome
                    .as_ref()
                    .map(|o| (r, [o[ix] - goal[0], o[iy] - goal[1]]))
            })
            .map(|(r, d)| (r, (d[0] * dir[0] + d[1] * dir[1]) / len2.max(1e-12)))
            .filter(|(_, past)| *past > 0.0)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let last = trace.rows.last().unwrap_or(first);
        let _ = writeln!(
            svg,
            "{}",
            polyline(&first.action, r##"stroke="#1f6fd1" stroke-width="2.5""##)
        );
        if let Some((r, _)) = overshoot {
            let _ = writeln!(
                svg,
                "{}",
                polyline(&r.action, r##"stroke="#e07b00" stroke-width="2""##)
            );
        }
        let _ = writeln!(
            svg,
            "{}",
            polyline(&last.action, r##"stroke="#1a9e3a" stroke-width="3""##)
        );
        let _ = writeln!(
            svg,
            r##"<circle cx="{}" cy="{}" r="{}" fill="#d22" fill-opacity="0.3" stroke="#d22"/>"##,
            tx(goal[0]),
            ty(goal[1]),
            (tol * scale).max(3.0)
        );
        let _ = writeln!(
            svg,
            r##"<text x="{}" y="16">goal {} — {} calls: <tspan fill="#1f6fd1">start</tspan>, <tspan fill="#e07b00">overshoot</tspan>, <tspan fill="#1a9e3a">last</tspan></text>"##,
            p as f64 * size + 8.0,
            p + 1,
            trace.rows.len()
        );
        let _ = writeln!(
            svg,
            r##"<text x="{}" y="{}" font-size="10" fill="#555"><tspan fill="#999">grey: every arm tried</tspan>; dark line: the hand's path; <tspan fill="#d22">red: the goal ± tolerance</tspan></text>"##,
            p as f64 * size + 8.0,
            h - 8.0
        );
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use gdmi_core::trace::{CallKind, Trace, TraceRow};

    #[test]
    fn a_failed_call_leaves_no_nan_in_the_arm_plot() {
        let spec = gdmi_spec::load_str(
            std::path::Path::new("arm.yaml"),
            "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\n",
        )
        .unwrap();
        let row = |call, action: Vec<f64>, outcome: Option<Vec<f64>>| TraceRow {
            call,
            kind: CallKind::Proposed,
            goal: vec![0.5, 0.5],
            action,
            outcome,
            error: f64::NAN,
            failure: None,
            log: None,
        };
        let trace = Trace {
            rows: vec![
                row(1, vec![f64::NAN, 0.0], Some(vec![f64::NAN, f64::NAN])),
                row(2, vec![0.1, 0.2], None),
                row(3, vec![0.3, 0.4], Some(vec![1.2, 0.5])),
            ],
        };
        let svg = super::arm_sequence(&spec, &[trace]).unwrap();
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        // The good call is still drawn: its end effector is a point of the path.
        assert!(svg.matches("<polyline").count() >= 5, "{svg}");
    }
}
