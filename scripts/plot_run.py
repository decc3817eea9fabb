#!/usr/bin/env python3
"""Figures of one rod run, sized for print (7 in wide, legible at that size):
  profiles.png  stress, velocity and strain profiles at the output times
  xt.png        x-t diagram of the stress with every measured front, labelled with its kind and speed
  gauges.png    stress against time at each gauge
Usage: plot_run.py DIR [TITLE]"""
import json
import os
import sys
import textwrap

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

plt.rcParams.update({"font.size": 10, "legend.fontsize": 9, "axes.titlesize": 11})

SHORT = {"austenite_elastic": "A el.", "martensite_elastic": "M el.", "transformation": "transf.",
         "plastic": "plastic", "composite": "composite"}


def wrap(text, width=70):
    return "\n".join(textwrap.wrap(text, width))


def read_csv(path):
    return np.atleast_1d(np.genfromtxt(path, delimiter=",", names=True))


def label_of(kind, speed):
    refl = kind.startswith("reflected_")
    base = kind[len("reflected_"):] if refl else kind
    return f"{'refl. ' if refl else ''}{SHORT.get(base, base)} {abs(speed):.0f} m/s"


def profiles(d, title):
    prof = read_csv(os.path.join(d, "profiles.csv"))
    fig, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    for t in np.unique(prof["time_ms"]):
        sel = prof["time_ms"] == t
        for ax, col in zip(axes, ("stress_MPa", "velocity_m_per_s", "strain")):
            ax.plot(prof["x_m"][sel], prof[col][sel], lw=1.2, label=f"t = {t:.4g} ms")
    for ax, lab in zip(axes, ("stress (MPa)", "velocity (m/s)", "strain")):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    axes[0].set_title(wrap(title))
    axes[0].legend(loc="best")
    axes[-1].set_xlabel("x (m), from the fixed end")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "profiles.png"), dpi=150)
    plt.close(fig)


def xt_diagram(d, title):
    xt_path = os.path.join(d, "xt.csv")
    if not os.path.exists(xt_path):
        return
    xt = read_csv(xt_path)
    if xt.size <= 4:
        return
    ts, xs = np.unique(xt["time_ms"]), np.unique(xt["x_m"])
    if ts.size * xs.size != xt.size:
        return
    S = xt["stress_MPa"].reshape(ts.size, xs.size)
    fig, ax = plt.subplots(figsize=(7, 5))
    m = ax.pcolormesh(xs, ts, S, shading="auto", cmap="viridis")
    fig.colorbar(m, ax=ax, label="stress (MPa)")
    summ = os.path.join(d, "summary.json")
    if os.path.exists(summ):
        waves = json.load(open(summ)).get("waves", [])
        colours = plt.cm.tab10(np.linspace(0, 1, 10))
        for i, w in enumerate(waves):
            t0, x0, c = w["born_ms"], w["born_m"], w["speed_m_per_s"]
            t1 = w["died_ms"] if w.get("died_ms") is not None else ts[-1]
            sign = 1.0 if w["kind"].startswith("reflected") else -1.0
            tt = np.array([t0, t1])
            xx = x0 + sign * c * (tt - t0) * 1e-3
            style = "--" if w.get("resolved", True) else ":"
            ax.plot(xx, tt, style, color=colours[i % 10], lw=1.5,
                    label=label_of(w["kind"], c) + ("" if w.get("resolved", True) else " (unresolved)"))
        if waves:
            ax.legend(loc="upper left", bbox_to_anchor=(1.25, 1.0), fontsize=8, frameon=False)
    ax.set_xlim(xs[0], xs[-1])
    ax.set_ylim(ts[0], ts[-1])
    ax.set_xlabel("x (m), from the fixed end")
    ax.set_ylabel("t (ms)")
    ax.set_title(wrap(title + ": x-t diagram", 60))
    fig.tight_layout()
    fig.savefig(os.path.join(d, "xt.png"), dpi=150, bbox_inches="tight")
    plt.close(fig)


def gauges(d, title):
    path = os.path.join(d, "gauges.csv")
    if not os.path.exists(path):
        return
    g = read_csv(path)
    if g.size == 0 or "gauge_m" not in g.dtype.names:
        return
    fig, ax = plt.subplots(figsize=(7, 4))
    for x in np.unique(g["gauge_m"]):
        sel = g["gauge_m"] == x
        ax.plot(g["time_ms"][sel], g["stress_MPa"][sel], lw=1.2, label=f"x = {x:.3g} m")
    ax.set_xlabel("t (ms)")
    ax.set_ylabel("stress (MPa)")
    ax.set_title(wrap(title + ": gauges"))
    ax.grid(alpha=0.3)
    ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "gauges.png"), dpi=150)
    plt.close(fig)


def main():
    d = sys.argv[1]
    title = sys.argv[2] if len(sys.argv) > 2 else os.path.basename(d)
    profiles(d, title)
    xt_diagram(d, title)
    gauges(d, title)


if __name__ == "__main__":
    main()
