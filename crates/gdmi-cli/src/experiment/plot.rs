//! The experiments' figure: grouped bars with standard-deviation whiskers (the seed's
//! figure 7), as hand-written SVG.

use super::{write_plot, Setup};
use crate::cli::ExperimentArgs;
use crate::plot::{svg_titled, xml};
use gdmi_core::experiment::LegSummary;
use std::fmt::Write;

const COLOURS: [&str; 6] = ["#1f6fd1", "#e07b00", "#1a9e3a", "#d22", "#7b3fb5", "#555"];

/// One bar: its height, the half-length of its whisker, and a note written above it
/// (cut-off runs, say). A bar of `few` runs (under half its trials reached the goal) is
/// drawn pale and dashed: its mean is over the few that did, so a short bar there does
/// not mean fast.
pub struct Bar {
    pub mean: f64,
    pub std: f64,
    pub note: Option<String>,
    pub few: bool,
}

/// Under this share of its trials reaching the goal a bar is [`Bar::few`].
pub const FEW: f64 = 0.5;

/// The y label of the bars [`Bar::calls`] makes.
pub const CALLS_LABEL: &str = "plant calls to reach the goal (mean ± std)";

impl Bar {
    /// The plant calls of the legs of `s` that reached their goal.
    pub fn calls(s: &LegSummary, note: Option<String>) -> Bar {
        Bar {
            mean: s.mean_calls,
            std: s.std_calls,
            note,
            few: s.success_rate < FEW,
        }
    }
}

/// The groups' names, the series' names and the bars of a [`grouped_bars`] figure.
pub type Groups = (Vec<String>, Vec<String>, Vec<Vec<Bar>>);

impl Setup {
    /// `--plot`: the plant calls of the [`Groups`] `groups` makes (only when the plot is
    /// asked for), titled `<spec>: <what> — <method> (<trials> <per>)`, the caption
    /// `caption` and then the seed.
    pub(super) fn plot_calls(
        &self,
        c: &ExperimentArgs,
        (what, per): (&str, &str),
        caption: &str,
        groups: impl FnOnce() -> Groups,
    ) -> anyhow::Result<()> {
        let (spec, settings) = (&self.spec, &self.settings);
        write_plot(c, || {
            let (groups, series, bars) = groups();
            grouped_bars(
                &format!(
                    "{}: {what} — {} ({} {per})",
                    spec.name, c.method, settings.trials
                ),
                CALLS_LABEL,
                &groups,
                &series,
                &bars,
                &format!("{caption} Seed {}.", settings.seed),
            )
        })
    }
}

/// Bars in groups: `bars[g][s]` is series `s` of group `g`. Every bar is a
/// `<rect class="bar">` and every whisker a `<line class="std">`; a bar whose mean is not
/// a number is left out, its note (or `n/a`) in its place.
pub fn grouped_bars(
    title: &str,
    y_label: &str,
    groups: &[String],
    series: &[String],
    bars: &[Vec<Bar>],
    caption: &str,
) -> String {
    let (w, h) = (680.0, 440.0);
    let (left, right, top, bottom) = (70.0, 20.0, 40.0, 95.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let top_value = bars
        .iter()
        .flatten()
        .filter(|b| b.mean.is_finite())
        .map(|b| b.mean + if b.std.is_finite() { b.std } else { 0.0 })
        .fold(0.0, f64::max);
    let y_max = nice_ceiling(top_value * 1.08);
    let ty = |v: f64| top + ph * (1.0 - (v / y_max).clamp(0.0, 1.0));
    let mut svg = svg_titled(w, h, title);
    for k in 0..=5 {
        let v = y_max * k as f64 / 5.0;
        let y = ty(v);
        let _ = writeln!(
            svg,
            r##"<line x1="{left}" x2="{:.1}" y1="{y:.1}" y2="{y:.1}" stroke="#eee"/>"##,
            left + pw
        );
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="end">{}</text>"#,
            left - 6.0,
            y + 4.0,
            tick(v)
        );
    }
    let _ = writeln!(
        svg,
        r#"<text x="16" y="{0:.1}" text-anchor="middle" transform="rotate(-90 16 {0:.1})">{1}</text>"#,
        top + ph / 2.0,
        xml(y_label)
    );
    let gw = pw / groups.len().max(1) as f64;
    let bw = 0.8 * gw / series.len().max(1) as f64;
    for (g, name) in groups.iter().enumerate() {
        let gx = left + g as f64 * gw + 0.1 * gw;
        for (s, bar) in bars.get(g).into_iter().flatten().enumerate() {
            let x = gx + s as f64 * bw;
            let cx = x + bw / 2.0;
            if !bar.mean.is_finite() {
                let _ = writeln!(
                    svg,
                    r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="10">{}</text>"#,
                    top + ph - 4.0,
                    xml(bar.note.as_deref().unwrap_or("n/a"))
                );
                continue;
            }
            let c = COLOURS[s % COLOURS.len()];
            let y = ty(bar.mean);
            let style = if bar.few {
                format!(
                    r#"fill="{c}" data-few="1" fill-opacity="0.25" stroke="{c}" stroke-dasharray="3 2""#
                )
            } else {
                format!(r#"fill="{c}""#)
            };
            let _ = writeln!(
                svg,
                r#"<rect class="bar" x="{:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" {style}><title>{}: {} ± {}</title></rect>"#,
                x + 1.0,
                (bw - 2.0).max(1.0),
                top + ph - y,
                xml(&series[s]),
                tick(bar.mean),
                tick(bar.std)
            );
            let mut label_y = y;
            if bar.std.is_finite() && bar.std > 0.0 {
                let (lo, hi) = (ty(bar.mean - bar.std), ty(bar.mean + bar.std));
                let _ = writeln!(
                    svg,
                    r##"<line class="std" x1="{cx:.1}" x2="{cx:.1}" y1="{lo:.1}" y2="{hi:.1}" stroke="#222"/><line x1="{:.1}" x2="{:.1}" y1="{hi:.1}" y2="{hi:.1}" stroke="#222"/>"##,
                    cx - bw / 4.0,
                    cx + bw / 4.0
                );
                label_y = hi;
            }
            if let Some(note) = &bar.note {
                let _ = writeln!(
                    svg,
                    r#"<text x="{cx:.1}" y="{:.1}" text-anchor="middle" font-size="10">{}</text>"#,
                    label_y - 4.0,
                    xml(note)
                );
            }
        }
        let _ = writeln!(
            svg,
            r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
            left + (g as f64 + 0.5) * gw,
            top + ph + 18.0,
            xml(name)
        );
    }
    let _ = writeln!(
        svg,
        r##"<line x1="{left}" x2="{:.1}" y1="{:.1}" y2="{:.1}" stroke="#333"/>"##,
        left + pw,
        top + ph,
        top + ph
    );
    for (s, name) in series.iter().enumerate() {
        let x = left + s as f64 * 130.0;
        let y = top + ph + 44.0;
        let _ = writeln!(
            svg,
            r#"<rect x="{x:.1}" y="{:.1}" width="12" height="12" fill="{}"/><text x="{:.1}" y="{y:.1}">{}</text>"#,
            y - 10.0,
            COLOURS[s % COLOURS.len()],
            x + 16.0,
            xml(name)
        );
    }
    let _ = writeln!(
        svg,
        r##"<text x="{left}" y="{:.1}" font-size="11" fill="#444">{}</text>"##,
        top + ph + 70.0,
        xml(caption)
    );
    if bars.iter().flatten().any(|b| b.few && b.mean.is_finite()) {
        let _ = writeln!(
            svg,
            r##"<text x="{left}" y="{:.1}" font-size="11" fill="#444">{}</text>"##,
            top + ph + 86.0,
            xml(&format!(
                "pale dashed bars: under {:.0} % of the trials reached the goal; the mean is of those that did",
                100.0 * FEW
            ))
        );
    }
    svg.push_str("</svg>\n");
    svg
}

/// The smallest of 1, 2, 2.5, 5 times a power of ten at or above `v` (1 for nothing).
fn nice_ceiling(v: f64) -> f64 {
    if v.is_nan() || v <= 0.0 || v.is_infinite() {
        return 1.0;
    }
    let p = 10f64.powf(v.log10().floor());
    [1.0, 2.0, 2.5, 5.0, 10.0]
        .iter()
        .map(|m| m * p)
        .find(|&c| c >= v)
        .unwrap_or(10.0 * p)
}

fn tick(v: f64) -> String {
    if v.abs() >= 100.0 || v == v.round() {
        format!("{v:.0}")
    } else {
        format!("{v:.1}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_rect_per_bar_and_a_whisker_per_spread() {
        let bar = |mean, std| Bar {
            mean,
            std,
            note: None,
            few: false,
        };
        let svg = grouped_bars(
            "t <1>",
            "calls",
            &["15".into(), "30".into()],
            &["A".into(), "B".into(), "A again".into()],
            &[
                vec![bar(100.0, 40.0), bar(50.0, 0.0), bar(f64::NAN, f64::NAN)],
                vec![bar(80.0, 20.0), bar(40.0, 10.0), bar(30.0, 5.0)],
            ],
            "caption",
        );
        assert_eq!(svg.matches(r#"<rect class="bar""#).count(), 5);
        assert_eq!(svg.matches(r#"class="std""#).count(), 4);
        assert!(svg.contains("n/a") && svg.contains("t &lt;1&gt;"));
        assert!(svg.trim_end().ends_with("</svg>"));
        assert!(!svg.contains("pale dashed"), "no bar of few runs");
    }

    #[test]
    fn a_bar_of_few_successful_runs_is_pale_and_said_to_be() {
        let bar = |mean, few| Bar {
            mean,
            std: 1.0,
            note: None,
            few,
        };
        let svg = grouped_bars(
            "t",
            "calls",
            &["5".into()],
            &["fixed".into(), "scaled".into()],
            &[vec![bar(3.0, true), bar(40.0, false)]],
            "caption",
        );
        assert_eq!(svg.matches(r#"<rect class="bar""#).count(), 2);
        assert_eq!(svg.matches(r#"data-few="1""#).count(), 1);
        assert!(svg.contains("pale dashed bars: under 50 % of the trials reached the goal"));
    }

    #[test]
    fn axes_end_on_round_numbers() {
        assert_eq!(nice_ceiling(151.0), 200.0);
        assert_eq!(nice_ceiling(230.0), 250.0);
        assert_eq!(nice_ceiling(9.0), 10.0);
        assert_eq!(nice_ceiling(f64::NAN), 1.0);
    }
}
