#!/usr/bin/env python3
"""fit.png from residuals.csv: every target (with its +-sigma) against the quantity at the start
and at the fitted values, and the normalised residuals. Usage: plot_calibration.py DIR"""
import csv
import json
import os
import sys
import textwrap

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    d = sys.argv[1]
    rows = list(csv.DictReader(open(os.path.join(d, "residuals.csv"), encoding="utf-8")))
    cal = json.load(open(os.path.join(d, "calibration.json"), encoding="utf-8"))
    names = [f"{r['quantity']} ({r['unit']})" for r in rows]
    t = [float(r["target"]) for r in rows]
    s = [float(r["sigma"]) for r in rows]
    rel = lambda key: [float(r[key]) / float(r["target"]) if float(r["target"]) != 0 else 0 for r in rows]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 1.5 + 0.5 * len(rows)))
    y = range(len(rows))
    a1.errorbar([1.0] * len(rows), y, xerr=[si / abs(ti) if ti else 0 for si, ti in zip(s, t)], fmt="ks", label="target +- sigma")
    a1.plot(rel("initial"), y, "o", mfc="none", label="initial")
    a1.plot(rel("fitted"), y, "x", ms=9, label="fitted")
    a1.set_yticks(list(y))
    a1.set_yticklabels(names)
    a1.set_xlabel("quantity / target")
    a1.grid(alpha=0.3)
    a1.legend(fontsize=8)
    a2.barh(list(y), [float(r["normalised_residual"]) for r in rows],
            color=["tab:green" if r["met"] == "true" else "tab:red" for r in rows])
    a2.set_yticks(list(y))
    a2.set_yticklabels([])
    a2.set_xlabel("(fitted - target) / sigma")
    a2.axvline(0.0, color="k", lw=0.8)
    a2.grid(axis="x", alpha=0.3)
    fig.suptitle("\n".join(textwrap.wrap(cal["verdict"], 110)), fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fit.png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
