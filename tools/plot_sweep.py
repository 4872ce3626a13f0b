#!/usr/bin/python3
"""Plots a `hybrid bench --sweep ... --csv FILE` table: milliseconds and steps per pixel against the
error, one curve per method (matplotlib, headless).

Usage: tools/plot_sweep.py SWEEP.csv --out PLOT.png [--title TEXT]
"""
import argparse
import csv
import os
import sys

import matplotlib  # python3-matplotlib from Debian: run with /usr/bin/python3

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("csv")
    ap.add_argument("--out", required=True)
    ap.add_argument("--title", default="")
    args = ap.parse_args()
    try:
        with open(args.csv, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sys.exit(f"error: {args.csv}: {e.strerror}")
    if not rows or "method" not in rows[0]:
        sys.exit(f"error: {args.csv}: not a sweep table (no rows or no method column)")

    methods = sorted({r["method"] for r in rows}, key=lambda m: (m != "enhanced", m))
    param = rows[0]["param"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    for method in methods:
        pts = [r for r in rows if r["method"] == method]
        ms = [float(r["sdf_ms"]) for r in pts]
        steps = [float(r["steps_per_pixel"]) for r in pts]
        # A floor keeps exact points on the log axis.
        err = [max(float(r["depth_rel_err_max"]), 1e-7) for r in pts]
        rmse = [max(float(r.get("rmse_srgb", r["rmse"])), 1e-7) for r in pts]
        axes[0].plot(ms, err, "o-", label=method)
        axes[1].plot(steps, err, "o-", label=method)
        axes[2].plot(ms, rmse, "o-", label=method)
        for x, y, r in zip(steps, err, pts):
            axes[1].annotate(r["value"], (x, y), fontsize=7, xytext=(3, 3), textcoords="offset points")
    labels = [("SDF pass ms", "max relative depth error"), ("primary steps per pixel", "max relative depth error"),
              ("SDF pass ms", "colour RMSE (8-bit sRGB)")]
    for ax, (x, y) in zip(axes, labels):
        ax.set_xlabel(x)
        ax.set_ylabel(y)
        ax.set_yscale("log")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend()
    fig.suptitle(f"{args.title}  (sweep of {param}; labels: its values)")
    fig.tight_layout()
    fig.savefig(args.out + ".tmp.png", dpi=90)


    os.replace(args.out + ".tmp.png", args.out)  # never a half-written plot


if __name__ == "__main__":
    main()
