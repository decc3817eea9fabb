#!/usr/bin/python3
# Particle stress deviation behind a shock split into the mean of particle pairs (cells) and the
# odd-even half-difference: scripts/mpm/odd_even.py DIR t_ms x0 x1 plateau jump (MPa). docs/mpm.md.
import sys
import numpy as np
d=np.genfromtxt(sys.argv[1]+'/profiles.csv',delimiter=',',names=True)
t=float(sys.argv[2]); x0=float(sys.argv[3]); x1=float(sys.argv[4]); P=float(sys.argv[5]); J=float(sys.argv[6])
m=(abs(d['time_ms']-t)<1e-9)
x=d['x_m'][m]; s=d['stress_MPa'][m]
n=len(x)//2*2
pa=0.5*(s[0:n:2]+s[1:n:2]); xa=0.5*(x[0:n:2]+x[1:n:2])
sel=(x>=x0)&(x<=x1); sa=(xa>=x0)&(xa<=x1)
print('particles: max|s-P|/J %.2f%%   pair (2-particle) means: %.2f%%   odd-even half-difference max %.2f%%'%(100*np.max(abs(s[sel]-P))/J, 100*np.max(abs(pa[sa]-P))/J, 100*np.max(abs(0.5*(s[0:n:2]-s[1:n:2])[sa]))/J))
