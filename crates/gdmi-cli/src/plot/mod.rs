//! SVG drawings, written by hand: a plot here is a few lines and circles, and a plotting
//! crate would cost more build time than it saves.
//!
//! Here: what every figure shares (its start, a title, escaped text); [`arm`] draws the
//! arm's learning sequence, [`chart`] line charts.

mod arm;
mod chart;

pub use arm::arm_sequence;
pub use chart::line_chart;

use std::fmt::Write;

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
