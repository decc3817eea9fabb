#!/usr/bin/python3
# Fig. 10 convergence table of docs/mpm.md from `smawave run cases/fig10_three_wave.toml --set rod.cells=N --out DIR` runs:
#   scripts/mpm/fig10_convergence.py DIR_250 DIR_500 ... (increasing cells, each twice the last)
# distances from the loaded end (mm, reference coordinates, particle profiles) where the stress first
# falls below 450 / 800 MPa scanning from the end; speeds (m/s) fitted to level crossings of the x-t field.
# conv.py DIR... : Fig. 10 convergence quantities per run directory (cells from the manifest)
import sys, json, math
import numpy as np
def cross_from_end(x, s, level):
    # scanning from the loaded end (largest x) toward x = 0: first point where stress < level
    for i in range(len(x)-1, 0, -1):
        if s[i-1] < level <= s[i]:
            return x[i-1] + (level - s[i-1])/(s[i]-s[i-1])*(x[i]-x[i-1])
    return float('nan')
def cross_from_wall(x, s, level):
    for i in range(1, len(x)):
        if s[i-1] < level <= s[i]:
            return x[i-1] + (level - s[i-1])/(s[i]-s[i-1])*(x[i]-x[i-1])
    return float('nan')
def fit(xt, level, t0, t1, fn):
    ts, xs = [], []
    for t in np.unique(xt['time_ms']):
        if t < t0-1e-12 or t > t1+1e-12: continue
        m = xt['time_ms'] == t
        c = fn(xt['x_m'][m], xt['stress_MPa'][m], level)
        if math.isfinite(c): ts.append(t*1e-3); xs.append(c)
    k = np.polyfit(ts, xs, 1)
    return abs(k[0])
rows = []
for d in sys.argv[1:]:
    man = json.load(open(d+'/manifest.json'))['scene']; N = man['rod']['cells']
    pr = np.genfromtxt(d+'/profiles.csv', delimiter=',', names=True)
    xt = np.genfromtxt(d+'/xt.csv', delimiter=',', names=True)
    st = json.load(open(d+'/summary.json'))['stats']
    r = {'cells': N}
    for t in (0.15, 0.3):
        m = abs(pr['time_ms']-t) < 1e-9
        for lev in (450, 800):
            r['d%d@%g' % (lev, t)] = 1e3*(1.0 - cross_from_end(pr['x_m'][m], pr['stress_MPa'][m], lev))
    r['c_el'] = fit(xt, 190, 0.02, 0.3, cross_from_wall)
    r['c_tr'] = fit(xt, 440, 0.1, 0.25, cross_from_end)
    r['c_2nd'] = fit(xt, 700, 0.1, 0.25, cross_from_end)
    r['c_pl'] = fit(xt, 930, 0.15, 0.3, cross_from_end)
    r['cpu'] = st['cpu_s']; r['eb'] = json.load(open(d+'/summary.json'))['energy'][-1]['balance_error']
    rows.append(r)
keys = ['d450@0.15','d800@0.15','d450@0.3','d800@0.3','c_el','c_tr','c_2nd','c_pl']
print('| cells | ' + ' | '.join(keys) + ' | energy balance | CPU s |')
print('|---:|' + '---:|'*(len(keys)+2))
for r in rows:
    print('| %d | ' % r['cells'] + ' | '.join('%.2f' % r[k] if k.startswith('d') else '%.1f' % r[k] for k in keys) + ' | %.3f%% | %.2f |' % (100*r['eb'], r['cpu']))
print()
print('observed order p = log2(|q(N/4) - q(N/2)| / |q(N/2) - q(N)|), at N =')
print('| N | ' + ' | '.join(keys) + ' |')
print('|---:|' + '---:|'*len(keys))
for i in range(2, len(rows)):
    a, b, c = rows[i-2], rows[i-1], rows[i]
    ps = []
    for k in keys:
        e1, e2 = abs(a[k]-b[k]), abs(b[k]-c[k])
        ps.append('%.2f' % math.log2(e1/e2) if e1 > 0 and e2 > 0 else '-')
    print('| %d | ' % c['cells'] + ' | '.join(ps) + ' |')
print()
print('| N | ' + ' | '.join('diff ' + k for k in keys) + ' |')
for i in range(1, len(rows)):
    print('| %d-%d | ' % (rows[i-1]['cells'], rows[i]['cells']) + ' | '.join('%.2f' % (rows[i][k]-rows[i-1][k]) for k in keys) + ' |')
