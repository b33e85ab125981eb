//! The comparison's plot, as hand-written SVG: for each method, the fraction of goals
//! reached within x plant calls per goal, on a logarithmic x axis.

use crate::compare::Row;
use crate::plot::svg_titled;
use std::fmt::Write;

const COLOURS: [&str; 8] = [
    "#1f6fd1", "#d22f2f", "#1a9e3a", "#e07b00", "#7b3fb5", "#8c564b", "#17a3b8", "#555555",
];

/// Cumulative success against plant calls per goal, one step curve per method, with a
/// legend that also names each method's training calls.
pub fn cumulative_success(title: &str, rows: &[Row], max_calls: usize) -> String {
    // The legend sits below the axes, one line per method.
    let legend = 18.0 * rows.len() as f64 + 10.0;
    let (w, h) = (640.0, 400.0 + legend);
    let (left, right, top, bottom) = (60.0, 20.0, 40.0, 50.0 + legend);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let x_max = (max_calls.max(10) as f64).log10();
    let tx = |calls: f64| left + pw * calls.max(1.0).log10() / x_max;
    let ty = |fraction: f64| top + ph * (1.0 - fraction);
    let mut svg = svg_titled(w, h, title);
    // Axes, grid and ticks.
    for k in 0..=10 {
        let f = k as f64 / 10.0;
        let y = ty(f);
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" y1="{y:.1}" x2="{:.1}" y2="{y:.1}" stroke="#eee"/>"##,
            left + pw
        );
        if k % 2 == 0 {
            let _ = writeln!(
                svg,
                r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{:.0} %</text>"#,
                left - 6.0,
                y + 4.0,
                100.0 * f
            );
        }
    }
    let mut decade = 1.0;
    while decade <= max_calls.max(10) as f64 * 1.0001 {
        let x = tx(decade);
        let _ = writeln!(
            svg,
            r##"<line x1="{x:.1}" y1="{top}" x2="{x:.1}" y2="{:.1}" stroke="#eee"/>"##,
            top + ph
        );
        let _ = writeln!(
            svg,
            r#"<text x="{x:.1}" y="{:.1}" text-anchor="middle">{decade}</text>"#,
            top + ph + 16.0
        );
        decade *= 10.0;
    }
    let _ = writeln!(
        svg,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#333"/>"##
    );
    let _ = writeln!(
        svg,
        r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">plant calls per goal (log scale)</text>"#,
        left + pw / 2.0,
        top + ph + 36.0
    );
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{:.1}" text-anchor="middle" transform="rotate(-90 16 {:.1})">goals reached</text>"#,
        top + ph / 2.0,
        top + ph / 2.0
    );
    // One step curve per method.
    for (m, row) in rows.iter().enumerate() {
        let colour = COLOURS[m % COLOURS.len()];
        let n = row.results.len().max(1) as f64;
        let mut calls: Vec<usize> = row
            .results
            .iter()
            .filter(|r| r.reached())
            .map(|r| r.plant_calls)
            .collect();
        calls.sort_unstable();
        let mut points = vec![format!("{:.1},{:.1}", tx(1.0), ty(0.0))];
        let (mut reached, mut level) = (0usize, 0usize);
        for (i, &c) in calls.iter().enumerate() {
            reached += 1;
            if calls.get(i + 1) == Some(&c) {
                continue;
            }
            // A step: along at the old level to these calls, then up to the new one.
            let x = tx(c as f64);
            points.push(format!("{x:.1},{:.1}", ty(level as f64 / n)));
            points.push(format!("{x:.1},{:.1}", ty(reached as f64 / n)));
            level = reached;
        }
        points.push(format!(
            "{:.1},{:.1}",
            tx(max_calls as f64),
            ty(reached as f64 / n)
        ));
        let _ = writeln!(
            svg,
            r#"<polyline points="{}" fill="none" stroke="{colour}" stroke-width="2"/>"#,
            points.join(" ")
        );
        let ly = top + ph + 58.0 + 18.0 * m as f64;
        let _ = writeln!(
            svg,
            r#"<line x1="{:.1}" y1="{ly:.1}" x2="{:.1}" y2="{ly:.1}" stroke="{colour}" stroke-width="3"/>"#,
            left + 10.0,
            left + 34.0
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}">{} — {:.1} % reached, {} training calls</text>"#,
            left + 40.0,
            ly + 4.0,
            crate::plot::xml(&row.method),
            100.0 * row.success_rate(),
            row.training_calls
        );
    }
    svg.push_str("</svg>\n");
    svg
}
