#!/usr/bin/python3
"""The paper's Fig. 4(b) and Fig. 5 from the coach's CSV (matplotlib, the project's one
plotting stack: tools/report/dtr_plots.py).

  plot_coach.py fig4b ZONES.csv OUT.png   # ZONES.csv: dtr-coach zones --max-n 100 --out ZONES.csv
  plot_coach.py fig5 CPS.csv OUT.png      # CPS.csv: dtr-coach simulate --practices 200 --out CPS.csv
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "report"))
from dtr_plots import ZONE_COLOURS, col, colour_bands, plt, read_csv, save  # noqa: E402


def fig4b(rows, out):
    """Zone limits L1..L4 (eq. 7, stacked) against the practice count n."""
    if not rows or "L4" not in rows[0]:
        sys.exit("plot_coach.py fig4b: the CSV needs the columns n,L1..L4 of `dtr-coach zones`")
    n = col(rows, "n")
    limits = [col(rows, f"L{x}") for x in range(1, 5)]
    ymax = max(limits[3]) * 1.15
    fig, ax = plt.subplots(figsize=(9, 5.6))
    lower = [0.0] * len(n)
    for name, upper in zip(["blue", "green", "yellow", "orange"], limits):
        ax.fill_between(n, lower, upper, color=ZONE_COLOURS[name], lw=0, label=name)
        lower = upper
    ax.fill_between(n, lower, [ymax] * len(n), color=ZONE_COLOURS["grey"], lw=0, label="grey")
    ax.set_xlim(min(n), max(n))
    ax.set_ylim(0, ymax)
    ax.set_xlabel("practice count n of the figure")
    ax.set_ylabel("velocity error E (cm/s)")
    ax.set_title("Score zones vs practice count (eq. 7, c1 = 7, c2 = 0.07, c3 = 14)")
    ax.grid(alpha=0.3)
    ax.legend(title="zone", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, out)


def fig5(rows, out):
    """CPS of simulated learners: black = zero learning gain, red = learning gain > 0."""
    if not rows:
        sys.exit("plot_coach.py fig5: empty CSV (expected `dtr-coach simulate` output)")
    flat = [k for k in rows[0] if k.startswith("cps_flat_")]
    learn = [k for k in rows[0] if k.startswith("cps_learn_")]
    if not flat or not learn:
        sys.exit("plot_coach.py fig5: the CSV needs the cps_flat_*/cps_learn_* columns of `dtr-coach simulate`")
    x = col(rows, "practice")
    fig, ax = plt.subplots(figsize=(10, 6))
    colour_bands(ax, alpha=0.12)
    ax.set_ylim(-55, 55)
    for i, k in enumerate(flat):
        ax.plot(x, col(rows, k), color="black", lw=1.5, label="zero learning gain" if i == 0 else None)
    for i, k in enumerate(learn):
        ax.plot(x, col(rows, k), color="#d62728", lw=1.5, label="learning gain > 0" if i == 0 else None)
    ax.set_xlim(min(x), max(x))
    ax.set_xlabel("practice")
    ax.set_ylabel("CPS")
    ax.set_title("CPS of simulated learners (eq. 8-10, alpha_z = 0.4, cps_m = 50)")
    ax.grid(alpha=0.3)
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0))
    save(fig, out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("figure", choices=["fig4b", "fig5"])
    ap.add_argument("csv")
    ap.add_argument("png")
    a = ap.parse_args()
    rows = read_csv(a.csv)
    if not rows and not os.path.exists(a.csv):
        sys.exit(f"plot_coach.py: {a.csv} not found")
    (fig4b if a.figure == "fig4b" else fig5)(rows, a.png)
    print(a.png)


if __name__ == "__main__":
    main()
