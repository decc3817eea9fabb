#!/usr/bin/env python3
"""Figures of a validation run (smawave validate): the paper's figures redrawn with the
reference, MPM and MOL stress profiles overlaid at the paper's times, and an x-t diagram per
scene (one panel per solver).

    python3 validation/plot_validation.py DIR

DIR is the output of `smawave validate` (it reads DIR/suite.json and
DIR/<scene>/<solver>/{profiles,xt}.csv) and receives DIR/<figure>.png and DIR/<scene>_xt.png.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

STYLE = {
    "reference": dict(color="black", linewidth=2.0, alpha=0.6),
    "mpm": dict(color="tab:red", linewidth=1.1),
    "mol": dict(color="tab:blue", linewidth=1.1),
}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    if not body:
        return {h: np.array([]) for h in head}
    data = np.array(body, dtype=float)
    return {h: data[:, i] for i, h in enumerate(head)}


def profiles(run_dir):
    path = os.path.join(run_dir, "profiles.csv")
    if not os.path.exists(path):
        return {}
    d = read_csv(path)
    out = {}
    for t in np.unique(d["time_ms"]):
        m = d["time_ms"] == t
        out[float(t)] = (d["x_m"][m], d["stress_MPa"][m])
    return out


def nearest(times, t):
    return min(times, key=lambda s: abs(s - t)) if times else None


def ok_solvers(scene):
    return [s["solver"] for s in scene["solvers"] if s["status"] == "ok"]


def plot_figure(root, fig, scenes):
    names = fig["scenes"]
    n = len(names)
    cols = 1 if n == 1 else 2
    rows = (n + cols - 1) // cols
    f, axes = plt.subplots(rows, cols, figsize=(6.5 * cols, 4.2 * rows), squeeze=False)
    for k, name in enumerate(names):
        ax = axes[k // cols][k % cols]
        sc = scenes[name]
        times = fig["times_ms"] or sc.get("profile_times_ms", [])
        for solver in ok_solvers(sc):
            prof = profiles(os.path.join(root, name, solver))
            for i, t in enumerate(times):
                tt = nearest(list(prof.keys()), t)
                if tt is None or abs(tt - t) > 1e-3 * max(1.0, t):
                    continue
                x, s = prof[tt]
                st = dict(STYLE.get(solver, {}))
                # colour: solver; line style: time
                st["linestyle"] = ["-", "--", ":", "-."][i % 4]
                label = f"{solver}, t = {tt:g} ms"
                ax.plot(x, s, label=label, **st)
        failed = [f"{s['solver']}: {s['status']}" for s in sc["solvers"] if s["status"] != "ok"]
        ax.set_title(name + ("  (" + ", ".join(failed) + ")" if failed else ""), fontsize=11)
        ax.set_xlabel("x (m), fixed end at 0", fontsize=10)
        ax.set_ylabel("stress (MPa)", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=9, framealpha=0.85)
    for k in range(n, rows * cols):
        axes[k // cols][k % cols].axis("off")
    f.suptitle(fig["title"], fontsize=12)
    f.tight_layout()
    f.savefig(os.path.join(root, fig["name"] + ".png"), dpi=150)
    plt.close(f)


def plot_xt(root, sc):
    solvers = ok_solvers(sc)
    if not solvers:
        return
    f, axes = plt.subplots(1, len(solvers), figsize=(3.0 * len(solvers) + 1.2, 3.8), squeeze=False, sharey=True,
                           constrained_layout=True)
    vmax = 0.0
    fields = []
    for solver in solvers:
        path = os.path.join(root, sc["name"], solver, "xt.csv")
        if not os.path.exists(path):
            fields.append(None)
            continue
        d = read_csv(path)
        t = np.unique(d["time_ms"])
        x = np.unique(d["x_m"])
        if len(t) * len(x) != len(d["stress_MPa"]):
            fields.append(None)
            continue
        s = d["stress_MPa"].reshape(len(t), len(x))
        vmax = max(vmax, float(np.max(np.abs(s))) if s.size else 0.0)
        fields.append((x, t, s))
    for ax, solver, fld in zip(axes[0], solvers, fields):
        ax.set_title(f"{sc['name']}: {solver}", fontsize=10)
        ax.set_xlabel("x (m)", fontsize=10)
        if fld is None:
            ax.text(0.5, 0.5, "no x-t field", ha="center", transform=ax.transAxes)
            continue
        x, t, s = fld
        im = ax.pcolormesh(x, t, s, shading="auto", cmap="RdBu_r", vmin=-vmax, vmax=vmax)
    axes[0][0].set_ylabel("t (ms)")
    if vmax > 0:
        f.colorbar(im, ax=axes[0].tolist(), label="stress (MPa)")
    f.savefig(os.path.join(root, sc["name"] + "_xt.png"), dpi=150, bbox_inches="tight")
    plt.close(f)


def main():
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    with open(os.path.join(root, "suite.json")) as fh:
        suite = json.load(fh)
    scenes = {s["name"]: s for s in suite["scenes"]}
    for fig in suite["figures"]:
        plot_figure(root, fig, scenes)
    for sc in suite["scenes"]:
        plot_xt(root, sc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
