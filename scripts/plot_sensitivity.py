#!/usr/bin/env python3
"""Tornado charts of sensitivity.csv: one figure per quantity, tornado_<quantity>.png, with the
normalised elasticity (p/q) dq/dp of every parameter, one bar per method (CVODES and the
differences), parameters sorted by the largest |elasticity|. Usage: plot_sensitivity.py DIR"""
import csv
import os
import re
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main():
    d = sys.argv[1]
    rows = list(csv.DictReader(open(os.path.join(d, "sensitivity.csv"), encoding="utf-8")))
    quantities = list(dict.fromkeys(r["quantity"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    for q in quantities:
        sel = [r for r in rows if r["quantity"] == q]
        params = list(dict.fromkeys(r["parameter"] for r in sel))
        e = {(r["parameter"], r["method"]): float(r["elasticity"]) for r in sel}
        params.sort(key=lambda p: max(abs(e.get((p, m), 0.0)) for m in methods))
        ms = [m for m in methods if any((p, m) in e for p in params)]
        fig, ax = plt.subplots(figsize=(7, 1.0 + 0.45 * len(params) * max(1, len(ms)) ** 0.5))
        h = 0.8 / max(1, len(ms))
        for k, m in enumerate(ms):
            ys = [i - 0.4 + h * (k + 0.5) for i in range(len(params))]
            ax.barh(ys, [e.get((p, m), 0.0) for p in params], height=h, label=m)
        ax.set_yticks(range(len(params)))
        ax.set_yticklabels(params)
        ax.axvline(0.0, color="k", lw=0.8)
        ax.set_xlabel("elasticity (p/q) dq/dp")
        unit = sel[0]["unit"]
        ax.set_title(f"{q} ({unit}) = {float(sel[0]['value']):.6g}")
        ax.grid(axis="x", alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        name = re.sub(r"[^A-Za-z0-9_.-]+", "_", q)
        fig.savefig(os.path.join(d, f"tornado_{name}.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":
    main()
