#!/bin/bash
# Ringing behind a shock at several resolutions and instants (docs/mpm.md, "The defaults"):
#   scripts/mpm/ringing_scan.sh CASE AHEAD BEHIND X_LO X_HI "T1 T2 ..." "CELLS..." [--set KEY=VALUE ...]
# runs `smawave run cases/CASE.toml` at each number of cells to the last instant with profiles at
# every instant, then scripts/mpm/ringing.py at each (ahead / behind: the plateaus in MPa, x_lo /
# x_hi: the zone in m). Prints one line per resolution: the ringing (% of the jump) at each instant,
# of the particles and of the cell means (ringing.py's two measures).
# Run from the source directory after a release build (SMAWAVE overrides the binary); writes /tmp/ring_<CASE>_<N>.
set -e
CASE=$1; AH=$2; BH=$3; XLO=$4; XHI=$5; TIMES=$6; CELLS=$7
shift 7
BIN=${SMAWAVE:-build/release/smawave}
last=$(echo $TIMES | awk '{print $NF}')
list=$(echo $TIMES | tr ' ' ',')
for N in $CELLS; do
  D=/tmp/ring_${CASE}_$N
  $BIN run cases/$CASE.toml --set rod.cells=$N --set output.plots=false --set output.end_time_ms=$last \
    --set "output.profile_times_ms=[$list]" "$@" --quiet --out $D >/dev/null
  r=""; c=""
  for t in $TIMES; do
    r="$r $(/usr/bin/python3 scripts/mpm/ringing.py $D $t $AH $BH $XLO $XHI | sed 's/.*-> \([0-9.]*\)%.*/\1/')"
    c="$c $(/usr/bin/python3 scripts/mpm/ringing.py $D $t $AH $BH $XLO $XHI cells | sed 's/.*-> \([0-9.]*\)%.*/\1/')"
  done
  echo "$CASE $N cells: particles$r | cell means$c"
done
