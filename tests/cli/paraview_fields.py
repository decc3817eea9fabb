"""fields.xmf opened by ParaView's XDMF Reader (pvbatch): every snapshot is a time step, and the
arrays and positions ParaView reads at three of them are those of fields.h5 (h5py).

Optional: CTest runs it only where pvbatch is installed (Debian's paraview and python3-paraview;
scripts/install-deps does not install them). pvbatch paraview_fields.py SMAWAVE_BINARY SOURCE_DIR
"""
import os
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np
from paraview.simple import XDMFReader, servermanager
from vtk.util.numpy_support import vtk_to_numpy

SMAWAVE, SOURCE = sys.argv[1], sys.argv[2]
FIG10 = os.path.join(SOURCE, "cases", "fig10_three_wave.toml")
failures = 0
tmp = tempfile.mkdtemp(prefix="smawave_paraview_")
try:
    for solver, extra in (("mol", []), ("mpm", ["--set", "output.field_interval_ms=0.01"])):
        out = os.path.join(tmp, solver)
        subprocess.run([SMAWAVE, "run", FIG10, "--solver", solver, "--out", out, "-q", "--set", "rod.cells=100",
                        "--set", "output.plots=false", "--set", "output.fields=hdf5"] + extra, check=True,
                       capture_output=True, timeout=300)
        reader = XDMFReader(FileNames=[os.path.join(out, "fields.xmf")])
        reader.UpdatePipelineInformation()
        times = list(reader.TimestepValues)
        with h5py.File(os.path.join(out, "fields.h5"), "r") as f:
            nt = f["time"].shape[0]
            ok = len(times) == nt and np.allclose(times, f["time"][:], rtol=1e-12, atol=0)
            worst = 0.0
            for k in (1, nt // 2, nt - 1):
                reader.UpdatePipeline(times[k])
                data = servermanager.Fetch(reader)
                while data.IsA("vtkMultiBlockDataSet"):
                    data = data.GetBlock(0)
                ok = ok and data.GetNumberOfPoints() == f["stress"].shape[1] and data.GetNumberOfCells() == f["stress"].shape[1] - 1
                for name in ("stress", "velocity", "strain", "eps_tr", "eps_p", "n", "R", "stage"):
                    arr = data.GetPointData().GetArray(name)
                    if arr is None:
                        ok = False
                        continue
                    worst = max(worst, float(np.max(np.abs(vtk_to_numpy(arr) - f[name][k]))))
                x = vtk_to_numpy(data.GetPoints().GetData())[:, 0]
                xr = f["x"][k] if f["x"].ndim == 2 else f["x"][:]
                worst = max(worst, float(np.max(np.abs(x - xr))))
        ok = ok and worst == 0.0
        print(f"{solver}: {len(times)} time steps for {nt} snapshots, largest difference {worst:g}:",
              "ok" if ok else "FAIL")
        failures += not ok
finally:
    shutil.rmtree(tmp, ignore_errors=True)
sys.exit(1 if failures else 0)
