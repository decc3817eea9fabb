"""The Python module against the CLI (CTest test_python, label regression).

The same case through `smawave run` (its CSVs and summary.json) and through smawave.run must
give the same numbers, at the CSV's printed precision; bad input must raise smawave.InputError
and a solver failure smawave.SolverError with the message the CLI prints; the GIL must be released while a solver runs; the README's
Python example must run. Environment (set by tests/python/CMakeLists.txt): PYTHONPATH (the
build tree's module), SMAWAVE_BINARY, SMAWAVE_SOURCE_DIR.
"""
import csv as csv_module
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import unittest

import numpy as np

import smawave

SOURCE = os.environ["SMAWAVE_SOURCE_DIR"]
BINARY = os.environ["SMAWAVE_BINARY"]
FIG10 = os.path.join(SOURCE, "cases", "fig10_three_wave.toml")
FIG08 = os.path.join(SOURCE, "cases", "fig08_backbone.toml")
SMALL = ["rod.cells=100", "output.plots=false"]


def cli(*args, out=None):
    """Run the smawave program; returns (exit code, stdout, stderr)."""
    cmd = [BINARY, *args, "-q"] + (["--out", out] if out else [])
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=SOURCE)
    return p.returncode, p.stdout, p.stderr


def csv(path):
    return np.genfromtxt(path, delimiter=",", names=True, dtype=None, encoding="utf-8")


def read_json(path):
    with open(path) as f:
        return json.load(f)


def read_text(path):
    with open(path) as f:
        return f.read()


def assert_printed(test, python, printed, digits, what):
    """python equals printed (a CSV value written with {:.<digits>g}) to that precision."""
    python = np.asarray(python, dtype=float)
    printed = np.asarray(printed, dtype=float)
    test.assertEqual(python.shape, printed.shape, what)
    scale = np.maximum(np.abs(printed), np.abs(python))
    bad = np.abs(python - printed) > 0.6 * 10.0 ** (1 - digits) * scale
    test.assertFalse(bad.any(), f"{what}: {np.count_nonzero(bad)} values differ, first at {np.argmax(bad)}: "
                                f"{python[bad][:3]} against {printed[bad][:3]}")


class SameNumbersAsTheCli(unittest.TestCase):
    def check_run(self, solver):
        with tempfile.TemporaryDirectory() as tmp:
            sets = [a for s in SMALL for a in ("--set", s)]
            rc, _, err = cli("run", FIG10, "--solver", solver, *sets, out=os.path.join(tmp, "run"))
            self.assertEqual(rc, 0, err)
            prof = csv(os.path.join(tmp, "run", "profiles.csv"))
            gauges = csv(os.path.join(tmp, "run", "gauges.csv"))
            xt = csv(os.path.join(tmp, "run", "xt.csv"))
            summary = read_json(os.path.join(tmp, "run", "summary.json"))
        r = smawave.run(smawave.load_case(FIG10, overrides={"rod.cells": 100, "output.plots": False}), solver=solver)
        self.assertEqual(r.solver, solver)
        self.assertEqual(r.method, summary["method"])
        # profiles.csv: time {:.6g}, the rest {:.8g}, one block per profile time
        times = sorted(set(prof["time_ms"]))
        self.assertEqual(len(r.profiles), len(times))
        for p, t in zip(r.profiles, times):
            rows = prof[prof["time_ms"] == t]
            assert_printed(self, p["time_ms"], t, 6, "profile time")
            for col in ("x_m", "stress_MPa", "velocity_m_per_s", "strain"):
                assert_printed(self, p[col], rows[col], 8, f"{solver} profile {t} ms {col}")
        for g in r.gauges:
            rows = gauges[np.isclose(gauges["gauge_m"], g["x_m"], rtol=1e-5)]
            for col in ("time_ms", "stress_MPa", "velocity_m_per_s"):
                assert_printed(self, g[col], rows[col], 8, f"{solver} gauge {g['x_m']} m {col}")
        nt, nx = len(r.xt["time_ms"]), len(r.xt["x_m"])
        self.assertEqual(r.xt["stress_MPa"].shape, (nt, nx))
        self.assertEqual(len(xt), nt * nx)
        assert_printed(self, r.xt["stress_MPa"].ravel(), xt["stress_MPa"], 6, f"{solver} x-t stress")
        assert_printed(self, np.repeat(r.xt["time_ms"], nx), xt["time_ms"], 6, f"{solver} x-t time")
        # the wave table and the reflection: the JSON numbers are the same doubles
        self.assertGreater(len(r.waves), 0)
        self.assertEqual([w["kind"] for w in r.waves], [w["kind"] for w in summary["waves"]])
        for a, b in zip(r.waves, summary["waves"]):
            self.assertEqual(a["speed_m_per_s"], b["speed_m_per_s"])
            self.assertEqual(a["stress_behind_MPa"], b["stress_behind_MPa"])
        self.assertEqual(r.reflection, summary["reflection"])
        self.assertEqual(r.stats["steps"], summary["stats"]["steps"])
        self.assertEqual(len(r.energy["time_ms"]), len(summary["energy"]))

    def test_mpm(self):
        self.check_run("mpm")

    def test_mol(self):
        self.check_run("mol")

    def test_point(self):
        with tempfile.TemporaryDirectory() as tmp:
            rc, _, err = cli("point", FIG08, "--set", "point.strain_max=0.03", "--set", "output.plots=false",
                             out=os.path.join(tmp, "p"))
            self.assertEqual(rc, 0, err)
            rows = csv(os.path.join(tmp, "p", "point.csv"))
            stats = read_json(os.path.join(tmp, "p", "point_stats.json"))
        p = smawave.point(smawave.load_case(FIG08, {"point.strain_max": 0.03, "output.plots": False}))
        for col in ("time_ms", "strain", "stress_MPa", "eps_tr", "eps_p"):
            assert_printed(self, p[col], rows[col], 8, "point " + col)
        for col in ("n", "R_MPa", "speed_m_per_s"):
            assert_printed(self, p[col], rows[col], 6, "point " + col)
        self.assertEqual(p["stage"], list(rows["stage"]))
        self.assertEqual(p["integrator"], stats["integrator"])
        self.assertEqual(p["stats"]["steps"], stats["steps"])

    def test_validate(self):
        with tempfile.TemporaryDirectory() as tmp:
            suite = os.path.join(tmp, "suite.toml")
            with open(suite, "w") as f:
                f.write('title = "python test"\nsolvers = ["reference", "mpm"]\n'
                        '[resolution.default]\nset = ["rod.cells=100"]\n'
                        f'[[scene]]\nname = "e"\ncase = "{SOURCE}/cases/verify_elastic.toml"\nexact = true\n')
            rc, _, err = cli("validate", suite, "--jobs", "2", out=os.path.join(tmp, "v"))
            self.assertEqual(rc, 0, err)
            with open(os.path.join(tmp, "v", "errors.csv"), newline="") as f:
                errors = list(csv_module.DictReader(f))
            v = smawave.validate(suite, jobs=2)
        self.assertEqual([(j["scene"], j["solver"], j["status"]) for j in v["jobs"]],
                         [("e", "reference", "ok"), ("e", "mpm", "ok")])
        self.assertEqual(len(v["errors"]), len(errors))
        for mine, row in zip(v["errors"], errors):
            self.assertEqual(mine["quantity"], row["quantity"])
            self.assertEqual(mine["mpm"] is None, row["mpm"] == "")
            if mine["mpm"] is not None:
                assert_printed(self, mine["mpm"], float(row["mpm"]), 6, "validate " + mine["quantity"])
            self.assertEqual(mine["pass"], {"yes": True, "no": False}.get(row["pass"]))
        mpm = v["jobs"][1]["result"]
        self.assertIsInstance(mpm, smawave.RunResult)
        self.assertGreater(len(mpm.profiles), 0)


class SameErrorsAsTheCli(unittest.TestCase):
    def same_message(self, cli_args, load):
        rc, _, err = cli(*cli_args)
        self.assertEqual(rc, 2, err)
        with self.assertRaises(smawave.InputError) as cm:
            load()
        self.assertIsInstance(cm.exception, ValueError)
        self.assertEqual(err.strip(), "smawave: error: " + str(cm.exception))
        return cm.exception

    def test_bad_override(self):
        e = self.same_message(["run", FIG10, "--set", "material.E_A_MPa=-5"],
                              lambda: smawave.load_case(FIG10, overrides={"material.E_A_MPa": -5}))
        self.assertEqual((e.key, e.value), ("material.E_A_MPa", "-5"))

    def test_unknown_key(self):
        e = self.same_message(["run", FIG10, "--set", "rod.celss=10"],
                              lambda: smawave.load_case(FIG10, overrides={"rod.celss": 10}))
        self.assertEqual(e.key, "rod.celss")

    def test_bad_file(self):
        with tempfile.TemporaryDirectory() as tmp:
            bad = os.path.join(tmp, "bad.toml")
            with open(bad, "w") as f:
                text = read_text(FIG10)
                self.assertIn("cells = 1000", text)
                f.write(text.replace("cells = 1000", "cells = -3", 1))
            e = self.same_message(["run", bad], lambda: smawave.run(bad))
            self.assertEqual(e.file.split(":")[0], bad)
            self.assertEqual(e.key, "rod.cells")

    def test_budget(self):
        self.same_message(["run", FIG10, "--set", "rod.cells=100000000"],
                          lambda: smawave.run(FIG10, overrides={"rod.cells": 100000000}))

    def test_bad_solver(self):
        with self.assertRaises(smawave.InputError) as cm:
            smawave.run(FIG10, solver="fem")
        self.assertEqual(cm.exception.key, "solver.rod")

    def test_fields_are_not_silently_dropped(self):
        # output.fields = "hdf5" is a file the CLI writes; smawave.run returns arrays, and says so.
        with self.assertRaises(smawave.InputError) as cm:
            smawave.run(FIG10, overrides={"output.fields": "hdf5", "rod.cells": 50})
        self.assertEqual((cm.exception.key, cm.exception.value), ("output.fields", "hdf5"))


class SolverFailure(unittest.TestCase):
    def test_same_diagnosis_as_the_cli(self):
        sets = ["rod.cells=100", "solver.mol_max_steps=5", "output.plots=false"]
        rc, _, err = cli("run", FIG10, "--solver", "mol", *[a for s in sets for a in ("--set", s)])
        self.assertEqual(rc, 3, err)
        with self.assertRaises(smawave.SolverError) as cm:
            smawave.run(FIG10, solver="mol", overrides=sets)
        self.assertIsInstance(cm.exception, RuntimeError)
        self.assertEqual(err.strip(), "smawave: solver failure: " + str(cm.exception))
        self.assertEqual(cm.exception.flag_name, "ARK_TOO_MUCH_WORK")


class ReleasesTheGil(unittest.TestCase):
    def test_other_threads_run_during_a_solve(self):
        # While the C++ solve holds the GIL no other Python thread runs, so this thread could not
        # see the solving thread inside the call to _core.run more than once (at the instant
        # before the call). It must see it there at several polls, each after a sleep.
        case = smawave.load_case(FIG10, {"rod.cells": 400})
        lines = read_text(smawave.__file__).splitlines()
        call = {i + 1 for i, line in enumerate(lines) if "_core.run(" in line}
        self.assertEqual(len(call), 1)
        worker = threading.Thread(target=smawave.run, args=(case,))
        seen = 0
        worker.start()
        while worker.is_alive():
            frame = sys._current_frames().get(worker.ident)
            if frame is not None and frame.f_code.co_filename == smawave.__file__ and frame.f_lineno in call:
                seen += 1
            time.sleep(0.005)
        worker.join()
        self.assertGreaterEqual(seen, 3)


class ReadmeExample(unittest.TestCase):
    def test_the_readme_script_runs(self):
        readme = read_text(os.path.join(SOURCE, "README.md"))
        m = re.search(r"<!-- python-example -->\n\n((?:    .*\n|\n)+)", readme)
        self.assertIsNotNone(m, "no <!-- python-example --> block in README.md")
        script = "\n".join(line[4:] for line in m.group(1).rstrip().splitlines())
        self.assertLessEqual(len([l for l in script.splitlines() if l.strip()]), 12)
        with tempfile.TemporaryDirectory() as tmp:
            os.symlink(os.path.join(SOURCE, "cases"), os.path.join(tmp, "cases"))
            p = subprocess.run([sys.executable, "-c", script], cwd=tmp, capture_output=True, text=True)
            self.assertEqual(p.returncode, 0, p.stderr)
            pngs = [f for f in os.listdir(tmp) if f.endswith(".png")]
            self.assertEqual(len(pngs), 1, os.listdir(tmp))
            self.assertGreater(os.path.getsize(os.path.join(tmp, pngs[0])), 10000)
        self.assertIn("m/s", p.stdout)


if __name__ == "__main__":
    unittest.main()
