//! Line charts: axes with round ticks (or decades), one polyline per series, a legend.

use super::{svg_start, xml};
use std::fmt::Write;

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
    let tick_label = |svg: &mut String, y: f64, text: String| {
        let _ = writeln!(
            svg,
            r#"<text x="{}" y="{:.1}" text-anchor="end">{text}</text>"#,
            left - 6.0,
            py(y) + 4.0,
        );
    };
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
            tick_label(&mut svg, y, decimal(y));
        }
    } else {
        for k in 0..=4 {
            let y = y0 + (y1 - y0) * k as f64 / 4.0;
            tick_label(&mut svg, y, tick(y));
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

fn tick(v: f64) -> String {
    if v.abs() >= 1000.0 || v == v.round() {
        format!("{v:.0}")
    } else {
        format!("{v:.3}")
    }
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

#[cfg(test)]
mod tests {
    use super::{decimal, log_ticks, nice_ticks};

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
}
