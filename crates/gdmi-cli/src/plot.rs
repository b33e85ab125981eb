//! SVG drawings, written by hand: a plot here is a few lines and circles, and a plotting
//! crate would cost more build time than it saves.

use anyhow::bail;
use gdmi_arm::Arm;
use gdmi_core::{CallKind, Trace};
use gdmi_spec::{PlantBinding, Spec};
use std::fmt::Write;

/// The arm's learning sequence, one panel per goal (the seed's figure 6): the workspace,
/// the goal with its tolerance, every configuration tried (faint), the start (blue), the
/// farthest overshoot past the goal (orange), the last (green), and the end-effector path.
pub fn arm_sequence(spec: &Spec, traces: &[Trace]) -> anyhow::Result<String> {
    let PlantBinding::Arm(config) = &spec.plant else {
        bail!("--plot draws the arm's learning sequence; this spec's plant is not an arm");
    };
    let goal_names: Vec<&str> = spec
        .problem
        .goal
        .iter()
        .map(|g| g.component.name.as_str())
        .collect();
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
    let mut svg = String::new();
    let (w, h) = (size * panels as f64, size + 30.0);
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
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
        let Some(first) = trace.rows.first() else {
            continue;
        };
        let goal = [first.goal[ix], first.goal[iy]];
        let tol = spec.problem.goal[ix]
            .tolerance
            .max(spec.problem.goal[iy].tolerance);
        let polyline = |action: &[f64], style: &str| -> String {
            let pts: Vec<String> = arm
                .joint_positions(action)
                .iter()
                .map(|q| format!("{:.2},{:.2}", tx(q[0]), ty(q[1])))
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
            .map(|o| format!("{:.2},{:.2}", tx(o[ix]), ty(o[iy])))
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
    }
    svg.push_str("</svg>\n");
    Ok(svg)
}
