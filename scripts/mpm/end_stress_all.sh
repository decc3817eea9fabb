#!/bin/bash
# Every validation scene with the MPM defaults (return map), gauges on the two particles of the last
# cell, then scripts/mpm/end_stress.py [MULT] on each run. Usage: scripts/mpm/end_stress_all.sh CELLS [MULT [--set KEY=VALUE ...]]
# Run from the source directory after a release build; writes /tmp/end_<CELLS>_<case>.
set -e
N=$1
MULT=${2:-1}
shift; shift || true
BIN=${SMAWAVE:-build/release/smawave}
g1=$(/usr/bin/python3 -c "print(1 - 0.25 / $N)")
g2=$(/usr/bin/python3 -c "print(1 - 0.75 / $N)")
for c in verify_elastic verify_bilinear_soft verify_bilinear_stiff verify_rate_independent fig10_three_wave \
         fig12_elastic_reflection fig13_high_stress_reflection fig15_tension fig15_compression \
         fig17_rate_500 fig17_rate_1500 fig17_rate_2100 fig17_rate_3000; do
  $BIN run cases/$c.toml --set solver.rod=mpm --set rod.cells=$N --set output.plots=false \
    --set solver.point_integrator=return-map --set "output.gauges_m=[$g2,$g1]" "$@" --out /tmp/end_${N}_$c >/dev/null 2>&1
  /usr/bin/python3 scripts/mpm/end_stress.py /tmp/end_${N}_$c "$MULT"
done
