//! SVG drawings, written by hand: a plot here is a few lines and circles, and a plotting
//! crate would cost more build time than it saves.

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

/// A line chart of one or more series, with axes, ticks and a legend; `log_y` draws the
/// y axis in decades.
pub fn line_chart(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[(&str, Vec<(f64, f64)>)],
    log_y: bool,
) -> String {
    const COLOURS: [&str; 6] = ["#1f6fd1", "#e07b00", "#1a9e3a", "#d22", "#7b3fb5", "#555"];
    let (w, h, left, right, top, bottom) = (640.0, 400.0, 70.0, 20.0, 40.0, 50.0);
    let ty = |y: f64| if log_y { y.max(1e-300).log10() } else { y };
    let pts = series
        .iter()
        .flat_map(|(_, p)| p.iter())
        .filter(|p| p.0.is_finite() && p.1.is_finite() && (!log_y || p.1 > 0.0));
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in pts {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(ty(y));
        y1 = y1.max(ty(y));
    }
    if !x0.is_finite() {
        (x0, x1, y0, y1) = (0.0, 1.0, 0.0, 1.0);
    }
    if log_y {
        (y0, y1) = (y0.floor(), y1.ceil().max(y0.floor() + 1.0));
    }
    if x1 <= x0 {
        x1 = x0 + 1.0;
    }
    if y1 <= y0 {
        y1 = y0 + 1.0;
    }
    let px = |x: f64| left + (x - x0) / (x1 - x0) * (w - left - right);
    let py = |y: f64| h - bottom - (ty(y) - y0) / (y1 - y0) * (h - top - bottom);
    let mut svg = svg_start(w, h);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="22" font-size="14">{}</text>"#,
        left,
        xml(title)
    );
    let _ = writeln!(
        svg,
        r##"<rect x="{left}" y="{top}" width="{}" height="{}" fill="none" stroke="#333"/>"##,
        w - left - right,
        h - top - bottom
    );
    for x in nice_ticks(x0, x1) {
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{}" text-anchor="middle">{}</text>"#,
            px(x),
            h - bottom + 16.0,
            tick(x)
        );
    }
    if log_y {
        for (y, major) in log_ticks(y0 as i32, y1 as i32) {
            let grid = if major { "#ddd" } else { "#f2f2f2" };
            let _ = writeln!(
                svg,
                r##"<line x1="{left}" x2="{}" y1="{:.1}" y2="{:.1}" stroke="{grid}"/>"##,
                w - right,
                py(y),
                py(y)
            );
            let _ = writeln!(
                svg,
                r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
                left - 6.0,
                py(y) + 4.0,
                decimal(y)
            );
        }
    } else {
        for k in 0..=4 {
            let y = y0 + (y1 - y0) * k as f64 / 4.0;
            let _ = writeln!(
                svg,
                r#"<text x="{}" y="{:.1}" text-anchor="end">{}</text>"#,
                left - 6.0,
                py(y) + 4.0,
                tick(y)
            );
        }
    }
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
        (left + w - right) / 2.0,
        h - 12.0,
        xml(x_label)
    );
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{}" text-anchor="middle" transform="rotate(-90 16 {})">{}</text>"#,
        (top + h - bottom) / 2.0,
        (top + h - bottom) / 2.0,
        xml(y_label)
    );
    for (i, (name, points)) in series.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        let line: Vec<String> = points
            .iter()
            .filter(|p| p.0.is_finite() && p.1.is_finite() && (!log_y || p.1 > 0.0))
            .map(|&(x, y)| format!("{:.1},{:.1}", px(x), py(y)))
            .collect();
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{c}" stroke-width="2"/>"#,
            line.join(" ")
        );
        let ly = top + 16.0 + 16.0 * i as f64;
        let _ = writeln!(
            svg,
            r#"<line x1="{}" x2="{}" y1="{ly}" y2="{ly}" stroke="{c}" stroke-width="2"/><text x="{}" y="{}">{}</text>"#,
            w - right - 150.0,
            w - right - 130.0,
            w - right - 124.0,
            ly + 4.0,
            xml(name)
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// Ticks at multiples of 1, 2 or 5 times a power of ten, three to seven of them, from `x0`
/// to `x1` (both ends included when they are such multiples).
fn nice_ticks(x0: f64, x1: f64) -> Vec<f64> {
    let span = x1 - x0;
    if !(span.is_finite() && span > 0.0) {
        return vec![x0];
    }
    let p = 10f64.powf((span / 4.0).log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|s| span / s <= 6.0)
        .unwrap_or(10.0 * p);
    let first = (x0 / step - 1e-9).ceil() as i64;
    let last = (x1 / step + 1e-9).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// The labels of a log axis from 10^`d0` to 10^`d1`: every decade (major), and 2 and 5
/// times it too when the axis spans three decades or fewer.
fn log_ticks(d0: i32, d1: i32) -> Vec<(f64, bool)> {
    let minor = d1 - d0 <= 3;
    let mut ticks = vec![];
    for d in d0..=d1 {
        let p = 10f64.powi(d);
        ticks.push((p, true));
        if minor && d < d1 {
            ticks.extend([(2.0 * p, false), (5.0 * p, false)]);
        }
    }
    ticks
}

/// A tick's value as a decimal (`0.02`, `500`), in powers of ten beyond a thousandth or
/// a million.
fn decimal(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e6).contains(&v.abs()) {
        return format!("{v:e}");
    }
    let s = format!("{v:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

fn tick(v: f64) -> String {
    if v.abs() >= 1000.0 || v == v.round() {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
}

/// The start of a `w` × `h` SVG figure: its root element and a white background.
pub(crate) fn svg_start(w: f64, h: f64) -> String {
    let mut svg = String::new();
    let _ = writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">"#
    );
    let _ = writeln!(svg, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    svg
}

/// The start of a `w` × `h` SVG figure ([`svg_start`]) with `title` centred at its top.
pub(crate) fn svg_titled(w: f64, h: f64, title: &str) -> String {
    let mut svg = svg_start(w, h);
    let _ = writeln!(
        svg,
        r#"<text x="{}" y="22" text-anchor="middle" font-size="14">{}</text>"#,
        w / 2.0,
        xml(title)
    );
    svg
}

/// `s` with the characters XML reserves escaped, for SVG text.
pub(crate) fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

#[cfg(test)]
mod tests {
    use super::{decimal, log_ticks, nice_ticks};
    use gdmi_core::trace::{CallKind, Trace, TraceRow};

    #[test]
    fn axis_ticks_are_round_and_a_short_log_axis_is_labelled_within_its_decades() {
        assert_eq!(
            nice_ticks(0.0, 10000.0),
            [0.0, 2000.0, 4000.0, 6000.0, 8000.0, 10000.0]
        );
        assert_eq!(nice_ticks(100.0, 9034.0).first(), Some(&2000.0));
        assert!(nice_ticks(0.0, 7.0).iter().all(|t| t.fract() == 0.0));
        let labels: Vec<String> = log_ticks(-1, 0).iter().map(|t| decimal(t.0)).collect();
        assert_eq!(labels, ["0.1", "0.2", "0.5", "1"]);
        assert_eq!(log_ticks(-6, 0).len(), 7, "decades only on a long axis");
        assert_eq!(decimal(1e-6), "1e-6");
    }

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
