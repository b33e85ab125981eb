#!/usr/bin/env python3
"""Median plant calls against the number of joints, one line per method, from the JSON
reports of `gdmi compare --format json` on arms of several lengths (docs/comparison.md,
"Many joints"). A point where a method reached under half its goals is drawn hollow at
the cap, and every point is labelled with its success rate.

    python3 scripts/dof_plot.py target/dof/arm3.json target/dof/arm10.json ... \
        --out docs/comparison-dof.svg [--label 'METHOD:legend name' ...] [--only METHOD ...]

Plain Python, no dependencies.
"""
import argparse
import json
import math
from xml.sax.saxutils import escape

COLOURS = ["#1f6fd1", "#e07b00", "#1a9e3a", "#d22", "#7b3fb5", "#555", "#0aa", "#b5651d"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("reports", nargs="+", help="gdmi compare --format json outputs")
    ap.add_argument("--out", required=True)
    ap.add_argument("--label", action="append", default=[], metavar="METHOD:LABEL",
                    help="the legend's name for a method (method names hold no colon)")
    ap.add_argument("--only", action="append", default=[], metavar="METHOD",
                    help="draw this method only (repeatable; default: every method)")
    args = ap.parse_args()
    runs = []
    for path in args.reports:
        with open(path) as f:
            v = json.load(f)
        runs.append(v)
    # The number of joints is in the spec's name (armN); the reports carry the spec name
    # only in text output, so it is read off the file name (target/dof/armN.json).
    dofs = [int("".join(c for c in p.rsplit("/", 1)[-1] if c.isdigit())) for p in args.reports]
    cap = max(v["max_calls"] for v in runs)
    methods = [m["method"] for m in runs[0]["methods"]]
    missing = [m for m in args.only if m not in methods]
    if missing:
        ap.error(f"--only {missing[0]}: no such method in {args.reports[0]}")
    if args.only:
        methods = [m for m in methods if m in args.only]
    labels = dict(pair.split(":", 1) for pair in args.label)
    w, h, left, right, top, bottom = 760.0, 420.0, 70.0, 250.0, 40.0, 50.0
    x0, x1 = math.log10(min(dofs)) - 0.05, math.log10(max(dofs)) + 0.05
    y0, y1 = 1.0, math.log10(cap) + 0.1

    def px(d):
        return left + (math.log10(d) - x0) / (x1 - x0) * (w - left - right)

    def py(calls):
        return h - bottom - (math.log10(max(calls, 10)) - y0) / (y1 - y0) * (h - top - bottom)

    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" '
        f'viewBox="0 0 {w} {h}" font-family="sans-serif" font-size="12">',
        f'<rect width="{w}" height="{h}" fill="white"/>',
        f'<text x="{left}" y="22" font-size="14">Median plant calls against joints '
        f'({runs[0]["goals"]} goals per arm, seed {runs[0]["seed"]}, cap {cap})</text>',
        f'<rect x="{left}" y="{top}" width="{w - left - right}" height="{h - top - bottom}" '
        f'fill="none" stroke="#333"/>',
    ]
    for calls in [10, 20, 50, 100, 200, 500, 1000, 2000]:
        if calls <= cap:
            y = py(calls)
            out.append(f'<line x1="{left}" x2="{w - right}" y1="{y:.1f}" y2="{y:.1f}" stroke="#eee"/>')
            out.append(f'<text x="{left - 6}" y="{y + 4:.1f}" text-anchor="end">{calls}</text>')
    for d in dofs:
        out.append(f'<text x="{px(d):.1f}" y="{h - bottom + 16}" text-anchor="middle">{d}</text>')
    out.append(f'<text x="{(left + w - right) / 2}" y="{h - 12}" text-anchor="middle">joints (log scale)</text>')
    mid = (top + h - bottom) / 2
    out.append(f'<text x="16" y="{mid}" text-anchor="middle" transform="rotate(-90 16 {mid})">'
               f'median plant calls per goal (log scale)</text>')
    for i, name in enumerate(methods):
        c = COLOURS[i % len(COLOURS)]
        pts = []
        for d, v in sorted(zip(dofs, runs)):
            m = next(m for m in v["methods"] if m["method"] == name)
            pts.append((d, m["plant_calls"]["median"], m["success_rate"]))
        line = " ".join(f"{px(d):.1f},{py(c_):.1f}" for d, c_, _ in pts)
        out.append(f'<polyline points="{line}" fill="none" stroke="{c}" stroke-width="2"/>')
        for d, calls, rate in pts:
            fill = c if rate >= 0.5 else "white"
            out.append(f'<circle cx="{px(d):.1f}" cy="{py(calls):.1f}" r="4" fill="{fill}" stroke="{c}"/>')
            out.append(f'<text x="{px(d) + 6:.1f}" y="{py(calls) - 6 - 11 * (i % 2):.1f}" '
                       f'font-size="9" fill="{c}">{100 * rate:.0f} %</text>')
        ly = top + 14 + 18 * i
        out.append(f'<line x1="{w - right + 12}" x2="{w - right + 32}" y1="{ly}" y2="{ly}" '
                   f'stroke="{c}" stroke-width="2"/><text x="{w - right + 38}" y="{ly + 4}">{escape(labels.get(name, name))}</text>')
    ly = top + 18 * len(methods) + 20
    out.append(f'<text x="{w - right + 12}" y="{ly}" font-size="10" fill="#444">labels: goals reached</text>')
    out.append(f'<text x="{w - right + 12}" y="{ly + 14}" font-size="10" fill="#444">hollow: under half reached</text>')
    out.append(f'<text x="{w - right + 12}" y="{ly + 28}" font-size="10" fill="#444">(the median is then the cap)</text>')
    out.append("</svg>\n")
    with open(args.out, "w") as f:
        f.write("\n".join(out))


if __name__ == "__main__":
    main()
