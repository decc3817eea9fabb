#!/usr/bin/python3
# The stress of the MPM particles of the last cell against the applied (step) traction, from a
# `smawave run` whose gauges sit on those particles (scripts/mpm/end_stress_all.sh sets them).
#   scripts/mpm/end_stress.py OUTDIR [MULT]
# prints the largest |sigma - traction| / |traction| once each load step has been held for
# MULT x L / (100 C_A) (MULT = 1 by default), C_A = sqrt(E_A / rho). docs/mpm.md, "Loaded end".
import json
import sys

import numpy as np

out = sys.argv[1]
mult = float(sys.argv[2]) if len(sys.argv) > 2 else 1.0
scene = json.load(open(out + '/manifest.json'))['scene']
L = scene['rod']['length_m']
C_A = (scene['material']['E_A_MPa'] * 1e6 / scene['rod']['density_kg_m3']) ** 0.5
hold = L / (100 * C_A) * 1e3  # ms
tb, vb = scene['loading']['times_ms'], scene['loading']['values_MPa']
h = L / scene['rod']['cells']
d = np.genfromtxt(out + '/gauges.csv', delimiter=',', names=True)
worst, at = 0.0, None
for g in np.unique(d['gauge_m']):
    if g < L - h:
        continue
    s = d['gauge_m'] == g
    t, st = d['time_ms'][s], d['stress_MPa'][s]
    k = np.searchsorted(tb, t, side='right') - 1
    traction = np.array([vb[i] for i in k])
    since = t - np.array([tb[i] for i in k])
    sel = since >= hold * mult
    e = np.abs(st[sel] - traction[sel]) / np.abs(traction[sel])
    i = int(np.argmax(e))
    if e[i] > worst:
        worst, at = e[i], (g, t[sel][i], st[sel][i], traction[sel][i])
print('%s (hold x%g): worst %.4f at X = %.6f m, t = %.5f ms: %.1f MPa against %.1f MPa (hold %.5f ms)'
      % (out, mult, worst, *at, hold))
