#!/usr/bin/python3
"""A vectorised numpy MPM rod: the lower bound of what "a numpy script of the same scene" costs.

The same numerics as smawave's MPM kernel on an elastic rod (docs/mpm.md): GIMP weights of
contiguous particle domains (tracked corners), MUSL (the updated momenta re-mapped for the strain
rate), FLIP, a surface traction at the loaded end, linear + quadratic artificial viscosity, and
the corners moved with the re-mapped grid velocity. Constitutive law: Hooke (a four-stage law
would only add work). It reports the time per step and per particle update, and the elastic-only
lower bound of a run with the particle and step counts of a given scene.

    /usr/bin/python3 scripts/perf/numpy_mpm.py --particles 16000 --steps 1000
    /usr/bin/python3 scripts/perf/numpy_mpm.py --particles 4000 --steps 4125   # Fig. 10, 2000 cells, 0.3 ms

Results: docs/perf/mpm.md ("A numpy script of the same scene").
"""
import argparse
import time

import numpy as np


def phi(u):
    """Antiderivative of the hat max(0, 1 - |u|) from -inf (units of h)."""
    u = np.clip(u, -1.0, 1.0)
    return 0.5 + u - 0.5 * u * np.abs(u)


def hat(u):
    return np.maximum(0.0, 1.0 - np.abs(u))


def run(n, steps, E=100e9, rho=8000.0, L=1.0, cfl=0.5, traction=100e6, cL=0.1, cQ=1.0):
    cells = n // 2
    h = L / cells
    C = np.sqrt(E / rho)
    dt = cfl * h / C
    area = 1.0
    corners = np.linspace(0.0, L, n + 1)
    m = np.full(n, rho * area * L / n)
    v = np.zeros(n)
    sigma = np.zeros(n)
    V0 = area * np.diff(corners)
    nn = cells + 5
    k3 = np.arange(3)
    tiny = 1e-12 * m[0]
    t0 = time.perf_counter()
    for _ in range(steps):
        a, b = corners[:-1], corners[1:]
        x = 0.5 * (a + b)
        V = area * (b - a)
        i0 = np.floor(x / h + 0.5).astype(np.int64) - 1
        idx = i0[:, None] + k3 + 1                   # (n, 3) nodes; index 0 a ghost at x = -h
        Xn = (idx - 1) * h
        ua = (a[:, None] - Xn) / h
        ub = (b[:, None] - Xn) / h
        inv = 1.0 / (b - a)[:, None]
        w = h * (phi(ub) - phi(ua)) * inv
        g = (hat(ub) - hat(ua)) * inv
        flat = idx.ravel()
        q = np.zeros(n)  # viscosity of the last step enters the force
        mg = np.bincount(flat, (m[:, None] * w).ravel(), nn)
        pg = np.bincount(flat, ((m * v)[:, None] * w).ravel(), nn)
        fg = np.bincount(flat, ((-(V * sigma + q))[:, None] * g).ravel(), nn)
        # surface traction at the end: the hats' values there
        e = corners[-1] / h
        j = int(np.floor(e))
        fg[j + 1] += traction * area * (1.0 - (e - j))
        fg[j + 2] += traction * area * (e - j)
        ok = mg > tiny
        vg = np.where(ok, pg / np.where(ok, mg, 1.0), 0.0)
        vg[:2] = 0.0
        vL = np.where(ok, vg + dt * fg / np.where(ok, mg, 1.0), 0.0)
        vL[:2] = 0.0
        v = v + np.sum(w * (vL[idx] - vg[idx]), axis=1)            # FLIP
        p2 = np.bincount(flat, ((m * v)[:, None] * w).ravel(), nn)  # MUSL re-map
        v2 = np.where(ok, p2 / np.where(ok, mg, 1.0), 0.0)
        v2[:2] = 0.0
        d = np.sum(g * v2[idx], axis=1)
        sigma = sigma + E * d * (V / V0) * dt
        q = m * h * (cL * C + cQ * h * np.abs(d)) * d
        corners = corners + dt * np.interp(corners, (np.arange(nn) - 1) * h, v2)
    wall = time.perf_counter() - t0
    return wall, sigma


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--particles", type=int, default=16000)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--repeat", type=int, default=3)
    args = ap.parse_args()
    best = min(run(args.particles, args.steps)[0] for _ in range(args.repeat))
    ups = args.particles * args.steps / best
    print(f"numpy MPM (elastic, GIMP, MUSL): {args.particles} particles x {args.steps} steps: "
          f"{best:.3f} s (best of {args.repeat}), {1e6 * best / args.steps:.1f} us per step, "
          f"{ups:.3g} particle updates/s")


if __name__ == "__main__":
    main()
