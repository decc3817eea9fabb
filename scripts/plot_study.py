#!/usr/bin/env python3
"""Charts of `smawave study` (issue [study]).

    python3 scripts/plot_study.py DIR work-precision   # reads DIR/work_precision.csv
    python3 scripts/plot_study.py DIR stability        # reads DIR/stability.csv

work-precision: work_precision_point.png (one panel per point problem: log error against log CPU
time per point update, one line per integrator, each marker labelled with its tolerance or step),
work_precision_rod.png (log error against log CPU time of the whole run, one line per solver,
method and sweep) and cost_vs_size.png (CPU time against cells for the resolution sweeps, with
the slope of the last two points in the legend).
stability: stability_<solver>_<method>.png, one map per method (rows: swept parameter, columns:
its values; green ok, orange inaccurate, red failed), and stability_overview.png.
Failed runs have no error and are not drawn in the work-precision charts.
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def fnum(s):
    try:
        v = float(s)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def short(setting):
    return setting.replace("rtol=", "").replace("cells=", "").replace("dt=", "")


def line_series(rows, key_fields, x_field):
    series = {}
    for r in rows:
        if r["outcome"] != "ok":
            continue
        x, y = fnum(r[x_field]), fnum(r["error"])
        if x is None or y is None or x <= 0:
            continue
        key = tuple(r[k] for k in key_fields)
        series.setdefault(key, []).append((x, max(y, 1e-16), short(r["setting"])))
    return series


def labelled_line(ax, xs, pts, style, label, **kw):
    """A log-log line whose markers carry their setting (tolerance, step or cells)."""
    ys = [p[1] for p in pts]
    (ln,) = ax.loglog(xs, ys, style, label=label, ms=4, **kw)
    for x, y, p in zip(xs, ys, pts):
        ax.annotate(p[2], (x, y), fontsize=6, color=ln.get_color(), xytext=(3, 2), textcoords="offset points")


MACRO = 1e-7  # s: the rod's macro step at which the adaptive point runs are made


def per_macro(r):
    """CPU time per 0.1 us of path: the cost of one point update at the rod's step (a run with a
    smaller step pays for its extra updates)."""
    c, n, dt = fnum(r["cpu_s"]), fnum(r["updates"]), fnum(r["dt_s"])
    if c is None or not n or not dt:
        return None
    return c * MACRO / (n * dt)


def fastest(d, rows):
    """DIR/fastest.md: the cheapest run reaching each error target, per level and problem."""
    out = ["| level | problem | target error | fastest method (setting) | error | cost |", "|---|---|---|---|---|---|"]
    for level, cost, unit, scale in (("point", "per_macro", "us per 0.1 us of path", 1e6), ("rod", "cpu_s", "s", 1.0)):
        sub = [dict(r, per_macro=str(per_macro(r))) for r in rows if r["level"] == level and r["outcome"] == "ok"]
        for prob in sorted({r["problem"] for r in sub}):
            for target in ((1e-2,) if level == "rod" else ()) + (1e-3, 1e-6, 1e-9):
                ok = [r for r in sub if r["problem"] == prob and fnum(r["error"]) is not None
                      and fnum(r["error"]) <= target and fnum(r[cost]) is not None]
                if not ok:
                    out.append(f"| {level} | {prob} | {target:g} | not reached | | |")
                    continue
                b = min(ok, key=lambda r: fnum(r[cost]))
                name = b["method"] if level == "point" else f"{b['solver']} {b['method']}"
                out.append(f"| {level} | {prob} | {target:g} | {name} ({b['setting']}) | {fnum(b['error']):.2g} |"
                           f" {fnum(b[cost]) * scale:.3g} {unit} |")
    with open(os.path.join(d, "fastest.md"), "w") as f:
        f.write("\n".join(out) + "\n")


def work_precision(d):
    rows = read(os.path.join(d, "work_precision.csv"))
    fastest(d, rows)
    point = [r for r in rows if r["level"] == "point"]
    rod = [r for r in rows if r["level"] == "rod"]
    if point:
        problems = sorted({r["problem"] for r in point})
        fig, axes = plt.subplots(1, len(problems), figsize=(7 * len(problems), 5.5), squeeze=False)
        for ax, prob in zip(axes[0], problems):
            ser = line_series([dict(r, per_macro=str(per_macro(r))) for r in point if r["problem"] == prob],
                              ["method"], "per_macro")
            # Colour per integrator; line style: the path itself (solid), the 8-point problem
            # batched (dashed) or per point (dotted); marker per Butcher table other than the default.
            fams = sorted({m.split(" ")[0] for (m,) in ser})
            colour = {f: f"C{i % 10}" for i, f in enumerate(fams)}

            def variant(method):
                rest = method.split(" ", 1)[1] if " " in method else ""
                kind = "batched" if rest.endswith("(batched)") else "per" if rest.endswith("(per point)") else ""
                return kind, rest.replace("(batched)", "").replace("(per point)", "").strip()

            tables = sorted({variant(m)[1] for (m,) in ser} - {""})
            for (method,), pts in sorted(ser.items()):
                kind, table = variant(method)
                marker = "dvPX*"[tables.index(table) % 5] if table else {"batched": "s", "per": "^"}.get(kind, "o")
                style = marker + {"batched": "--", "per": ":"}.get(kind, "-")
                labelled_line(ax, [p[0] * 1e6 for p in pts], pts, style, method, color=colour[method.split(" ")[0]])
            ax.set_xlabel("CPU time per point update at dt = 0.1 us (us; = path CPU / path length x 0.1 us)")
            ax.set_ylabel("max |stress error| / max |stress|")
            ax.set_title(f"point level: {prob}")
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "work_precision_point.png"), dpi=120)
        plt.close(fig)
    if rod:
        # Colour per method family (solver and integrator), marker per variant (sweep and the
        # rest of the method name), the legend outside the axes: 13 series stay distinguishable.
        fig, ax = plt.subplots(figsize=(11, 6))
        ser = line_series(rod, ["solver", "method", "sweep"], "cpu_s")
        families = sorted({(k[0], k[1].split("/")[0]) for k in ser})
        palette = plt.cm.tab10(np.linspace(0, 1, 10))
        colour = {f: palette[i % 10] for i, f in enumerate(families)}
        markers = "osD^vP*Xh<>"
        variants = sorted({(k[2], "/".join(k[1].split("/")[1:])) for k in ser})
        marker = {v: markers[i % len(markers)] for i, v in enumerate(variants)}
        for (solver, method, sweep), pts in sorted(ser.items()):
            fam = (solver, method.split("/")[0])
            var = (sweep, "/".join(method.split("/")[1:]))
            ys = [p[1] for p in pts]
            ax.loglog([p[0] for p in pts], ys, linestyle="-" if sweep == "resolution" else "--",
                      marker=marker[var], color=colour[fam], ms=5, label=f"{solver} {method} ({sweep})")
        ax.set_xlabel("CPU time of the run (s)")
        ax.set_ylabel("error: max(arrival-time error, L1 profile error)")
        ax.set_title(f"rod level: {rod[0]['problem']}")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "work_precision_rod.png"), dpi=150, bbox_inches="tight")
        plt.close(fig)

        fig, ax = plt.subplots(figsize=(8, 6))
        groups = {}
        for r in rod:
            if r["sweep"] != "resolution" or r["outcome"] != "ok":
                continue
            c, t = fnum(r["cells"]), fnum(r["cpu_s"])
            if c and t and t > 0:
                groups.setdefault((r["solver"], r["method"]), []).append((c, t))
        for (solver, method), pts in sorted(groups.items()):
            pts.sort()
            xs = [p[0] for p in pts]
            ys = [p[1] for p in pts]
            slope = ""
            if len(pts) >= 2 and ys[-2] > 0:
                slope = f", slope {math.log(ys[-1] / ys[-2]) / math.log(xs[-1] / xs[-2]):.2f}"
            ax.loglog(xs, ys, "o-", label=f"{solver} {method}{slope}", ms=4)
        ax.set_xlabel("cells")
        ax.set_ylabel("CPU time of the run (s)")
        ax.set_title("cost against resolution (slope 2: explicit, CFL-limited steps)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "cost_vs_size.png"), dpi=120)
        plt.close(fig)


COLORS = {"ok": "#2ca02c", "inaccurate": "#ff7f0e", "failed": "#d62728"}
CODE = {"ok": "ok", "inaccurate": "inacc", "failed": "FAIL"}


def stability_map(ax, rows, title):
    params = []
    for r in rows:
        if r["parameter"] not in params:
            params.append(r["parameter"])
    for iy, par in enumerate(params):
        prow = [r for r in rows if r["parameter"] == par]
        vals = sorted({fnum(r["value"]) for r in prow if fnum(r["value"]) is not None})
        for r in prow:
            v = fnum(r["value"])
            ix = vals.index(v)
            ax.add_patch(plt.Rectangle((ix, iy), 0.95, 0.9, color=COLORS.get(r["outcome"], "grey")))
            err = fnum(r["error"])
            txt = f"{v:g}\n{CODE.get(r['outcome'], '?')}"
            if err is not None:
                txt += f"\n{err:.1e}"
            ax.text(ix + 0.47, iy + 0.45, txt, ha="center", va="center", fontsize=6)
    ncols = max([len({r["value"] for r in rows if r["parameter"] == p}) for p in params] + [1])
    ax.set_xlim(0, ncols)
    ax.set_ylim(0, len(params))
    ax.set_yticks([i + 0.45 for i in range(len(params))])
    ax.set_yticklabels(params)
    ax.set_xticks([])
    ax.set_title(title, fontsize=9)


def stability(d):
    rows = read(os.path.join(d, "stability.csv"))
    methods = []
    for r in rows:
        key = (r["solver"], r["method"])
        if key not in methods:
            methods.append(key)
    for solver, method in methods:
        sub = [r for r in rows if r["solver"] == solver and r["method"] == method]
        nparams = len({r["parameter"] for r in sub})
        fig, ax = plt.subplots(figsize=(9, 0.9 + 0.8 * nparams))
        stability_map(ax, sub, f"stability: {solver} {method} (green ok, orange inaccurate, red failed)")
        fig.tight_layout()
        fig.savefig(os.path.join(d, f"stability_{solver}_{method}.png"), dpi=110)
        plt.close(fig)
    if methods:
        fig, axes = plt.subplots(len(methods), 1, figsize=(9, 1.6 * len(methods) + 1.0), squeeze=False)
        for ax, (solver, method) in zip(axes[:, 0], methods):
            sub = [r for r in rows if r["solver"] == solver and r["method"] == method]
            stability_map(ax, sub, f"{solver} {method}")
        fig.tight_layout()
        fig.savefig(os.path.join(d, "stability_overview.png"), dpi=100)
        plt.close(fig)


def main():
    if len(sys.argv) != 3 or sys.argv[2] not in ("work-precision", "stability"):
        sys.exit("usage: plot_study.py DIR work-precision|stability")
    if sys.argv[2] == "work-precision":
        work_precision(sys.argv[1])
    else:
        stability(sys.argv[1])


if __name__ == "__main__":
    main()
