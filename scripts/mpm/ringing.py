#!/usr/bin/python3
# Ringing behind a shock, from the profiles of a `smawave run`: docs/mpm.md, "Ringing behind a shock".
# scripts/mpm/ringing.py DIR t_ms ahead behind x_lo x_hi : shock running toward -x with `ahead` on its low-x side
# and `behind` on its high-x side; plateau zone = from the first point (scanning from the shock
# toward +x) where stress reaches `behind`, up to x_hi (the next wave / the end, minus margin).
# prints max |sigma - plateau| / |jump|, plateau = median of the zone
import sys
import numpy as np
d=np.genfromtxt(sys.argv[1]+'/profiles.csv',delimiter=',',names=True)
t,ah,bh,xlo,xhi=map(float,sys.argv[2:7])
m=(abs(d['time_ms']-t)<1e-9)
x=d['x_m'][m]; s=d['stress_MPa'][m]
J=bh-ah; sg=np.sign(J)
sel=(x>=xlo)&(x<=xhi)
xs, ss = x[sel], s[sel]
mid=ah+0.5*J
i=np.argmax(sg*(ss-mid)>0)  # first point past mid level
j=i+np.argmax(sg*(ss[i:]-bh)>=0)  # first reach of plateau
z=ss[j:]
P=np.median(z)
dev=np.max(np.abs(z-P))
k=np.argmax(np.abs(z-P))
print('%s t=%.3f shock at x=%.4f zone [%.4f,%.4f] n=%d plateau %.2f maxdev %.2f at x=%.4f -> %.2f%% of jump %.1f'%(sys.argv[1],t,xs[i],xs[j],xs[-1],len(z),P,dev,xs[j+k],100*dev/abs(J),J))
