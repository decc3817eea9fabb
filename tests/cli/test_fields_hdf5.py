"""output.fields = "hdf5" read back (h5py, Debian's python3-h5py): fields.h5 against profiles.csv
at the profile times, its layout (units, chunking, compression, the resolved scene), and
fields.xmf as XML whose every HDF reference names an existing dataset of the right shape.

Run by CTest with /usr/bin/python3: test_fields_hdf5.py SMAWAVE_BINARY SOURCE_DIR
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile
import xml.etree.ElementTree as ET

import h5py
import numpy as np

SMAWAVE, SOURCE = sys.argv[1], sys.argv[2]
FIG10 = os.path.join(SOURCE, "cases", "fig10_three_wave.toml")
FIELDS = ["stress", "velocity", "strain", "eps_tr", "eps_p", "n", "R", "stage"]
UNITS = {"stress": "MPa", "velocity": "m/s", "strain": "1", "eps_tr": "1", "eps_p": "1", "n": "1", "R": "MPa",
         "stage": "stage index"}
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


def run(out, *sets, solver):
    args = [SMAWAVE, "run", FIG10, "--solver", solver, "--out", out, "-q", "--set", "output.plots=false"]
    for s in sets:
        args += ["--set", s]
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    if r.returncode != 0:
        raise SystemExit(f"smawave failed ({r.returncode}): {' '.join(args)}\n{r.stderr}")


def profiles(out):
    return np.genfromtxt(os.path.join(out, "profiles.csv"), delimiter=",", names=True)


def check_layout(out, f, solver, moving):
    check(f.attrs["solver"] == solver, f"{solver}: root attribute solver")
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    check(f.attrs["scene_toml"] == manifest["scene_toml"], f"{solver}: scene_toml is the manifest's resolved scene")
    nt = f["time"].shape[0]
    n = f["stress"].shape[1]
    check(f["time"].attrs["units"] == "ms" and f["x"].attrs["units"] == "m", f"{solver}: units of time and x")
    check(f["x"].shape == ((nt, n) if moving else (n,)), f"{solver}: x shape {f['x'].shape}")
    check(np.all(np.diff(f["time"][:]) > 0), f"{solver}: times increase")
    for name in FIELDS:
        d = f[name]
        check(d.shape == (nt, n), f"{solver}/{name}: shape {d.shape}")
        check(d.attrs["units"] == UNITS[name], f"{solver}/{name}: units {d.attrs['units']}")
        check(d.chunks is not None and d.compression == "gzip", f"{solver}/{name}: chunked and deflated")
        check(np.all(np.isfinite(d[:])), f"{solver}/{name}: finite")
    check(f["stage"].dtype == np.int8, f"{solver}: stage is int8")
    stage = f["stage"][:]
    check(stage.min() >= 0 and stage.max() <= 4, f"{solver}: stage in 0..4")
    # Fig. 10 transforms (stage 1) and ends with transformed cells (n = 1 somewhere).
    check((stage == 1).any(), f"{solver}: some point transforms")
    nn = f["n"][:]
    check(nn.min() >= 0.0 and nn.max() <= 1.0 and nn[-1].max() == 1.0, f"{solver}: n in [0, 1], 1 at the end")
    check(np.all(np.diff(f["x"][-1] if moving else f["x"][:]) > 0), f"{solver}: positions ordered along the rod")
    return nt, n


def compare_with_profiles(out, f, solver, moving):
    p = profiles(out)
    t = f["time"][:]
    for tp in np.unique(p["time_ms"]):
        k = np.where(np.abs(t - tp) < 1e-9 * t[-1])[0]
        check(len(k) == 1, f"{solver}: one snapshot at the profile time {tp} ms")
        if len(k) != 1:
            continue
        k = k[0]
        q = p[p["time_ms"] == tp]
        for col, name, scale in (("stress_MPa", "stress", 1000.0), ("velocity_m_per_s", "velocity", 100.0),
                                 ("strain", "strain", 0.05)):
            # profiles.csv has 8 significant digits and writes round-off as 0.
            err = np.max(np.abs(f[name][k] - q[col]))
            check(err <= 1e-7 * scale, f"{solver}: {name} at {tp} ms differs from profiles.csv by {err:g}")
        x = f["x"][k] if moving else f["x"][:]
        # MOL: the cell centres of profiles.csv; MPM: current positions, profiles.csv the reference ones.
        # (Fig. 10 is tension: particles move towards the loaded end, by less than 0.1 m.)
        xerr = np.max(np.abs(x - q["x_m"]))
        check(xerr <= (0.1 if moving else 1e-8), f"{solver}: positions at {tp} ms differ from profiles.csv by {xerr:g}")
        if moving:
            check(np.all(x >= q["x_m"] - 1e-12), f"{solver}: particles at {tp} ms moved towards the loaded end")


def check_xdmf(out, f, solver, nt, n):
    root = ET.parse(os.path.join(out, "fields.xmf")).getroot()
    check(root.tag == "Xdmf", f"{solver}: fields.xmf is Xdmf")
    series = root.find("Domain/Grid")
    check(series.get("CollectionType") == "Temporal", f"{solver}: a temporal collection")
    grids = series.findall("Grid")
    check(len(grids) == nt, f"{solver}: {len(grids)} grids for {nt} snapshots")
    times = [float(g.find("Time").get("Value")) for g in grids]
    check(np.allclose(times, f["time"][:], rtol=1e-15, atol=0), f"{solver}: the grids' times are /time")
    refs = 0
    for item in root.iter("DataItem"):
        if item.get("Format") != "HDF":
            continue
        file, _, path = item.text.strip().partition(":")
        check(file == "fields.h5", f"{solver}: XDMF names fields.h5 ({file})")
        check(path.lstrip("/") in f, f"{solver}: XDMF references {path}, which exists")
        if path.lstrip("/") in f:
            dims = tuple(int(v) for v in item.get("Dimensions").split())
            check(dims == f[path].shape, f"{solver}: {path} dimensions {dims} against {f[path].shape}")
        refs += 1
    check(refs == nt * (1 + 3 + len(FIELDS)), f"{solver}: {refs} HDF references")
    names = {a.get("Name") for a in grids[0].findall("Attribute")}
    check(names == set(FIELDS), f"{solver}: attributes {sorted(names)}")


tmp = tempfile.mkdtemp(prefix="smawave_fields_")
try:
    # MOL at a field interval that lands on the profile times (0.15, 0.3 ms).
    out = os.path.join(tmp, "mol")
    run(out, "rod.cells=200", "output.fields=hdf5", "output.field_interval_ms=0.01", solver="mol")
    with h5py.File(os.path.join(out, "fields.h5"), "r") as f:
        nt, n = check_layout(out, f, "mol", moving=False)
        check(nt == 31 and n == 200, f"mol: {nt} x {n} (expected 31 snapshots of 200 cells)")
        check(np.allclose(f["time"][:], np.arange(31) * 0.01, rtol=0, atol=1e-12), "mol: snapshots every 0.01 ms")
        compare_with_profiles(out, f, "mol", moving=False)
        check_xdmf(out, f, "mol", nt, n)
    # The same run without fields writes the same profiles, gauges and x-t field, and no fields.
    plain = os.path.join(tmp, "mol_plain")
    run(plain, "rod.cells=200", solver="mol")
    check(not os.path.exists(os.path.join(plain, "fields.h5")), "no fields.h5 without output.fields")
    for name in ("profiles.csv", "gauges.csv", "xt.csv"):
        check(open(os.path.join(out, name)).read() == open(os.path.join(plain, name)).read(),
              f"mol: {name} is the same with and without fields")

    # MPM at every time step (field_interval_ms = 0): one snapshot per step and t = 0.
    out = os.path.join(tmp, "mpm")
    run(out, "rod.cells=100", "output.fields=hdf5", solver="mpm")
    steps = int(json.load(open(os.path.join(out, "summary.json")))["stats"]["steps"])
    with h5py.File(os.path.join(out, "fields.h5"), "r") as f:
        nt, n = check_layout(out, f, "mpm", moving=True)
        check(nt == steps + 1 and n == 200, f"mpm: {nt} x {n} (expected {steps + 1} snapshots of 200 particles)")
        compare_with_profiles(out, f, "mpm", moving=True)
        check_xdmf(out, f, "mpm", nt, n)
finally:
    shutil.rmtree(tmp, ignore_errors=True)

if failures:
    print(f"{len(failures)} check(s) failed")
    sys.exit(1)
print("all checks passed")
