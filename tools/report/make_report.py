#!/usr/bin/env python3
"""The lesson report a teacher can read: RUN/report.md with plots in RUN/plots/.

  make_report.py --run RUN

RUN is the run folder of `dtr-launch lesson` (scripts/lesson.sh): data/*.csv written by the
launcher from the DDS topics, summary.json, lesson.yaml, the face video, the recording, the
student's files. Plots: CPS over practices on the Table I colour bands, the zone limits with
the error of each figure, Kd and Kf, force and velocity during the stop test (Fig. 7).
"""
import argparse
import json
import math
import os

import yaml  # python3-yaml

from dtr_plots import BANDS, ZONE_COLOURS, colour_bands, col, plt, read_csv, save

ZONES = ["blue", "green", "yellow", "orange", "grey"]
MU = {"blue": 3, "green": 2, "yellow": 1, "orange": 0.5, "grey": 0}


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return {}


def scenario_stops(path):
    """(at_s, duration_s) of the scripted stops of a scenario file, lesson clock."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f) or {}
    except OSError:
        return []
    out = []
    for b in doc.get("behaviours") or []:
        if b.get("kind") == "stop":
            out.append((float(b.get("at_s", 0)), float(b.get("duration_s", float("inf")))))
    return out


def fmt(v, digits=1):
    try:
        return f"{float(v):.{digits}f}"
    except (TypeError, ValueError):
        return "-"


def plot_cps(fb, out):
    fig, ax = plt.subplots(figsize=(8, 4))
    colour_bands(ax)
    x = list(range(1, len(fb) + 1))
    cps = col(fb, "cps")
    ax.plot(x, cps, "k-", lw=1.2, zorder=3)
    ax.scatter(x, cps, c=[ZONE_COLOURS.get(r["zone"], "#fff") for r in fb], edgecolors="k", s=28, zorder=4,
               label="figure (colour: its on-line zone)")
    for name, lo, hi, _ in BANDS:
        ax.text(x[-1] + 0.5 if x else 0.5, (lo + hi) / 2, name, va="center", fontsize=8)
    ax.set_xlabel("practice (scored figure)")
    ax.set_ylabel("CPS")
    ax.set_title("Cumulative performance score (Table I colour bands)")
    ax.legend(loc="lower right", fontsize=8)
    save(fig, out)


def plot_zones(fb, out):
    fig, ax = plt.subplots(figsize=(8, 4))
    x = list(range(1, len(fb) + 1))
    limits = [col(fb, f"L{i}") for i in range(1, 5)]
    lower = [0.0] * len(x)
    top = max([max(l) for l in limits if l] + [1.0]) * 1.3
    for i, z in enumerate(ZONES[:4]):
        ax.fill_between(x, lower, limits[i], step="mid", color=ZONE_COLOURS[z], alpha=0.45, lw=0, label=z)
        lower = limits[i]
    ax.fill_between(x, lower, [top] * len(x), step="mid", color=ZONE_COLOURS["grey"], alpha=0.45, lw=0, label="grey")
    ax.plot(x, col(fb, "error"), "ko", ms=4, label="error E of the figure")
    ax.set_ylim(0, top)
    ax.set_xlabel("practice (scored figure)")
    ax.set_ylabel("E (cm/s, deg/s)")
    ax.set_title("Score zones (eq. 7) narrowing with practice, and the error of each figure")
    ax.legend(loc="upper right", fontsize=7, ncol=3)
    save(fig, out)


def plot_gains(gains, couple, t0, out):
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    if couple:
        t = [v - t0 for v in col(couple, "t_s")]
        a.plot(t, col(couple, "kd_x"), label="Kd x (applied)")
        a.plot(t, col(couple, "kd_y"), "--", label="Kd y")
        a.plot(t, col(couple, "kd_phi"), ":", label="Kd phi")
        b.plot(t, col(couple, "kf_x"), label="Kf (applied)")
    if gains:
        tg = [v - t0 for v in col(gains, "t_s")]
        a.plot(tg, col(gains, "kd_x"), "k.", ms=5, label="Kd x from the coach")
        b.plot(tg, col(gains, "kf_x"), "k.", ms=5, label="Kf from the coach")
    a.set_ylabel("Kd (N s/m, N m s/rad)")
    a.set_title("Adaptive gains (eq. 14-15)")
    a.legend(fontsize=7, loc="best")
    b.set_ylabel("Kf")
    b.set_xlabel("time since the first figure (s)")
    b.legend(fontsize=7, loc="best")
    save(fig, out)


def plot_stop_test(couple, t0, stops, out):
    at, dur = stops[0]
    lo, hi = max(0.0, at - 2.0), at + (dur if math.isfinite(dur) else 4.0) + 3.0
    rows = [r for r in couple if lo <= float(r["t_s"]) - t0 <= hi]
    if len(rows) < 5:
        return False
    t = [float(r["t_s"]) - t0 for r in rows]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    for ax in (a, b):
        ax.axvspan(at, at + (dur if math.isfinite(dur) else hi - at), color="red", alpha=0.15, lw=0)
    a.plot(t, col(rows, "fi_x"), label="$F_{iX}$")
    a.plot(t, col(rows, "fd_x"), "--", label="$F_{dX}$ (clamped)")
    a.axhline(32, color="k", ls=":", lw=0.8)
    a.axhline(-60, color="k", ls=":", lw=0.8)
    a.set_ylabel("force x (N)")
    a.set_title("Stop test: the partner stops (red), the force rises to the limit")
    a.legend(fontsize=8)
    b.plot(t, col(rows, "xd_x"), "--", label="desired $\\dot X_d$")
    b.plot(t, col(rows, "x_x"), label="measured $\\dot X$")
    b.set_ylabel("velocity x (m/s)")
    b.set_xlabel("time since the first figure (s)")
    b.legend(fontsize=8)
    save(fig, out)
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", required=True, help="run folder")
    args = ap.parse_args()
    run = args.run
    data = os.path.join(run, "data")
    plots = os.path.join(run, "plots")
    os.makedirs(plots, exist_ok=True)
    summary = load_json(os.path.join(run, "summary.json"))
    fb = [r for r in read_csv(os.path.join(data, "feedback.csv")) if r.get("figure") not in ("none", "", None)]
    figures = read_csv(os.path.join(data, "figures.csv"))
    couple = read_csv(os.path.join(data, "couple.csv"))
    gains = read_csv(os.path.join(data, "gains.csv"))
    stops_csv = [r for r in read_csv(os.path.join(data, "stops.csv"))
                 if r.get("active") == "1" and r.get("during_lesson", "1") != "0"]
    starts = [float(r["t_s"]) for r in figures if r.get("kind") == "start"]
    t0 = starts[0] if starts else 0.0
    scripted = scenario_stops(summary.get("scenario", ""))

    lines = []
    student = summary.get("student", "?")
    lines.append(f"# Lesson report: {student}")
    lines.append("")
    lines.append(f"Mode: **{'progressive teaching (adaptive gains)' if summary.get('mode') == 'pt' else 'constant gains (non-PT baseline)'}**. "
                 f"Figures planned: {summary.get('figures_planned', '?')}, scored: {len(fb)}. "
                 f"Lesson {'finished' if summary.get('lesson_ended') else '**did not finish**'}"
                 + (f" (stopped: {summary.get('stop_reason')})" if summary.get("stop_reason") else "") + ".")
    lines.append("")
    if fb:
        last = fb[-1]
        zone_counts = {z: sum(1 for r in fb if r["zone"] == z) for z in ZONES}
        lines.append("## Summary")
        lines.append("")
        lines.append(f"- Final CPS: **{fmt(last['cps'])}**, face colour **{last['colour']}** "
                     f"(blue 30..50, green 10..30, yellow -10..10, orange -30..-10, grey -50..-30).")
        lines.append(f"- Accuracy of the session (eq. 11): **{fmt(last['accuracy'], 2)}** (1 = every figure blue).")
        lines.append("- Figures by zone: " + ", ".join(f"{z} {zone_counts[z]}" for z in ZONES) + ".")
        errs = col(fb, "error")
        lines.append(f"- Velocity error E per figure (eq. 5-6, cm/s and deg/s): first {fmt(errs[0], 2)}, "
                     f"last {fmt(errs[-1], 2)}, mean {fmt(sum(errs) / len(errs), 2)}.")
        lines.append(f"- Learning gain G (eq. 13) at the end: {fmt(last['learning_gain'], 3)}.")
    else:
        lines.append("No figure was scored: the coach's feedback (dtr/coach/feedback) did not arrive.")
    lines.append(f"- Stop requests during the lesson: {len(stops_csv)}"
                 + (" (" + "; ".join(sorted({r['source'] + ': ' + r['reason'] for r in stops_csv})) + ")" if stops_csv else "")
                 + ".")
    lines.append("")

    lines.append("## Plots")
    lines.append("")
    if fb:
        plot_cps(fb, os.path.join(plots, "cps.png"))
        lines.append("CPS after each figure on the colour bands of Table I (what the face showed):")
        lines.append("")
        lines.append("![CPS](plots/cps.png)")
        lines.append("")
        plot_zones(fb, os.path.join(plots, "zones.png"))
        lines.append("The score zones of each figure (they narrow as the student practises the figure) and the error "
                     "of the figure:")
        lines.append("")
        lines.append("![zones](plots/zones.png)")
        lines.append("")
    if couple or gains:
        plot_gains(gains, couple, t0, os.path.join(plots, "gains.png"))
        lines.append("Damping Kd and force gain Kf: the coach's decision after each figure and what the controller "
                     "applied (rate limited):")
        lines.append("")
        lines.append("![gains](plots/gains.png)")
        lines.append("")
    if scripted and couple:
        if plot_stop_test(couple, t0, scripted, os.path.join(plots, "stop_test.png")):
            at, dur = scripted[0]
            lines.append(f"The stop test (the student stops at {fmt(at)} s for {fmt(dur)} s, as in the paper's "
                         "Fig. 7): the force rises towards the guidance limit and the robot's velocity falls, then "
                         "the dance goes on:")
            lines.append("")
            lines.append("![stop test](plots/stop_test.png)")
            lines.append("")

    if fb:
        lines.append("## Figure by figure")
        lines.append("")
        lines.append("| # | figure | earlier practices n | error E | zone | CPS | colour |")
        lines.append("|---|---|---|---|---|---|---|")
        for i, r in enumerate(fb, 1):
            lines.append(f"| {i} | {r['figure']} | {r['practice_count']} | {fmt(r['error'], 2)} | {r['zone']} | "
                         f"{fmt(r['cps'])} | {r['colour']} |")
        lines.append("")

    lines.append("## Files")
    lines.append("")
    for name, what in [("face.avi", "the face screen during the lesson (video)"),
                       ("face.png", "the last snapshot of the face"),
                       ("lesson.mcap", "the recording of every topic (open it in Foxglove Studio)"),
                       ("students", "the student's database and what the simulated student learned"),
                       ("data", "the lesson's topics as CSV (feedback, figures, couple state, ground truth, gains, stops)"),
                       ("logs/lesson.log", "the output of every process, prefixed with its name")]:
        path = os.path.join(run, name)
        lines.append(f"- `{name}`: {what}" + ("" if os.path.exists(path) else " (not produced in this run)"))
    sd = summary.get("students_dir")
    if sd:
        lines.append("")
        lines.append(f"The student persists in `{sd}` (coach database `students.db`, simulated student "
                     f"`{student}.sim.yaml`): running the lesson again continues where this one ended.")
    lines.append("")
    with open(os.path.join(run, "report.md"), "w") as f:
        f.write("\n".join(lines))
    print(os.path.join(run, "report.md"))


if __name__ == "__main__":
    main()
