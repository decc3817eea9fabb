#!/usr/bin/python3
# Ringing behind a shock, from the profiles of a `smawave run`: docs/mpm.md, "Ringing behind a shock".
#   scripts/mpm/ringing.py DIR t_ms ahead behind x_lo x_hi [cells]
# Shock running toward -x with `ahead` on its low-x side and `behind` on its high-x side.
# Particles (default): plateau zone = from the first particle (scanning from the shock toward +x)
# whose stress reaches `behind`, up to x_hi (the next wave / the end, minus margin); prints
# max |sigma - plateau| / |jump|, plateau = median of the zone. What this leaves out: the
# particles behind the shock that approach the plateau from below (the smeared shock's tail).
# `cells`: the same on the means of each cell's two particles (2k, 2k+1; two particles per cell),
# with the zone from the end of the cell means' rise instead (where they come within 0.5% of the
# jump of `behind` or first fall back by more than that): it counts the tail and any cell-scale
# oscillation, and leaves out the split between a cell's two particles (the odd-even mode,
# largest inside the shock's own cells).
# `fallback`: the largest fall back of the cell means anywhere behind the shock's mid level,
# against the jump's direction: the peak-to-trough height of a swing, 0 for a monotone tail.
import sys
import numpy as np
d=np.genfromtxt(sys.argv[1]+'/profiles.csv',delimiter=',',names=True)
t,ah,bh,xlo,xhi=map(float,sys.argv[2:7])
mode = sys.argv[7] if len(sys.argv) > 7 else ''
cells = mode in ('cells', 'fallback')
m=(abs(d['time_ms']-t)<1e-9)
x=d['x_m'][m]; s=d['stress_MPa'][m]
if cells:
    n = len(x) // 2 * 2
    x = 0.5 * (x[0:n:2] + x[1:n:2])
    s = 0.5 * (s[0:n:2] + s[1:n:2])
J=bh-ah; sg=np.sign(J)
sel=(x>=xlo)&(x<=xhi)
xs, ss = x[sel], s[sel]
mid=ah+0.5*J
i=np.argmax(sg*(ss-mid)>0)  # first point past mid level
if mode == 'fallback':
    # the largest fall back of the cell means behind the mid-level crossing, against the jump's
    # direction (peak to trough of a swing; a monotone tail gives 0)
    z = sg * ss[i:]
    print('%s t=%.3f fallback -> %.2f%% of jump %.1f' % (sys.argv[1], t, 100 * np.max(np.maximum.accumulate(z) - z) / abs(J), J))
    sys.exit(0)
if cells:
    j = i
    # the end of the rise: within 0.5% of the jump of `behind`, or its first fall back by more
    while (j + 1 < len(ss) and sg * (bh - ss[j]) > 0.005 * abs(J)
           and sg * ss[j + 1] >= sg * ss[j] - 0.005 * abs(J)):
        j += 1
else:
    j=i+np.argmax(sg*(ss[i:]-bh)>=0)  # first reach of plateau
z=ss[j:]
P=np.median(z)
dev=np.max(np.abs(z-P))
k=np.argmax(np.abs(z-P))
print('%s t=%.3f shock at x=%.4f zone [%.4f,%.4f] n=%d plateau %.2f maxdev %.2f at x=%.4f -> %.2f%% of jump %.1f'%(sys.argv[1],t,xs[i],xs[j],xs[-1],len(z),P,dev,xs[j+k],100*dev/abs(J),J))
