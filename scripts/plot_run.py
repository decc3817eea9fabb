#!/usr/bin/env python3
"""Figures of one rod run: profiles.png (stress profiles at the output times) and xt.png
(x-t diagram of the stress, with the fronts of summary.json). Usage: plot_run.py DIR [TITLE]"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def read_csv(path):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return np.atleast_1d(data)


def main():
    d = sys.argv[1]
    title = sys.argv[2] if len(sys.argv) > 2 else os.path.basename(d)
    prof = read_csv(os.path.join(d, "profiles.csv"))
    fig, ax = plt.subplots(figsize=(7, 4))
    for t in np.unique(prof["time_ms"]):
        sel = prof["time_ms"] == t
        ax.plot(prof["x_m"][sel], prof["stress_MPa"][sel], label=f"t = {t:.4g} ms")
    ax.set_xlabel("x (m), from the fixed end")
    ax.set_ylabel("stress (MPa)")
    ax.set_title(title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(d, "profiles.png"), dpi=120)
    plt.close(fig)

    xt_path = os.path.join(d, "xt.csv")
    if os.path.exists(xt_path):
        xt = read_csv(xt_path)
        if xt.size > 4:
            ts = np.unique(xt["time_ms"])
            xs = np.unique(xt["x_m"])
            if ts.size * xs.size == xt.size:
                S = xt["stress_MPa"].reshape(ts.size, xs.size)
                fig, ax = plt.subplots(figsize=(6, 5))
                m = ax.pcolormesh(xs, ts, S, shading="auto", cmap="viridis")
                fig.colorbar(m, ax=ax, label="stress (MPa)")
                summ = os.path.join(d, "summary.json")
                if os.path.exists(summ):
                    waves = json.load(open(summ)).get("waves", [])
                    for w in waves:
                        t0, x0, c = w["born_ms"], w["born_m"], w["speed_m_per_s"]
                        t1 = w["died_ms"] if w.get("died_ms") is not None else ts[-1]
                        sign = -1.0 if not w["kind"].startswith("reflected") else 1.0
                        tt = np.array([t0, t1])
                        ax.plot(x0 + sign * c * (tt - t0) * 1e-3, tt, "w--", lw=1)
                ax.set_xlim(xs[0], xs[-1])
                ax.set_ylim(ts[0], ts[-1])
                ax.set_xlabel("x (m)")
                ax.set_ylabel("t (ms)")
                ax.set_title(title + ": x-t")
                fig.tight_layout()
                fig.savefig(os.path.join(d, "xt.png"), dpi=120)
                plt.close(fig)


if __name__ == "__main__":
    main()
