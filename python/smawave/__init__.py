"""smawave: stress waves in a NiTi shape-memory-alloy rod (Cui et al., Materials 2018).

The Python face of smawave's typed workflows, the same code as the `smawave` command:

    import smawave
    case = smawave.load_case("cases/fig10_three_wave.toml", overrides={"rod.cells": 400})
    r = smawave.run(case, solver="mol")          # RunResult: numpy arrays, wave table, stats
    p = smawave.point(smawave.load_case("cases/fig08_backbone.toml"))
    v = smawave.validate(jobs=2)                 # the error table (errors.csv) as dicts

Arrays are numpy float64 in the units their names spell (time_ms, x_m, stress_MPa,
velocity_m_per_s), the same numbers the CSV files hold (docs/outputs.md). Bad input raises
smawave.InputError (a ValueError) with the CLI's one-line message and .file, .key, .value,
.reason; a solver failure raises smawave.SolverError (a RuntimeError) with the solver's diagnosis.
The GIL is released while a solver runs, so runs in Python threads proceed in parallel.
"""
import json as _json
import math as _math
import os as _os

from . import _core
from ._core import InputError, SolverError

__all__ = ["Case", "RunResult", "InputError", "SolverError", "load_case", "run", "point", "validate",
           "version", "data_dir"]


def version():
    """smawave's version and git commit, e.g. '0.1.0 (git 9ef1c57)'."""
    return _core.version()


def data_dir():
    """The folder of the cases, plot scripts and validation suite this module uses."""
    return _core.data_dir()


def _toml(value):
    """A Python value as the TOML text of a --set override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if _math.isnan(value):
            return "nan"
        if _math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return _json.dumps(value)  # a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    raise TypeError(f"an override value must be a bool, number, string or list, not {type(value).__name__}")


def _override_list(overrides):
    if overrides is None:
        return []
    if isinstance(overrides, dict):
        return [f"{k}={_toml(v)}" for k, v in overrides.items()]
    return [str(o) for o in overrides]  # "key=VALUE" strings, as --set takes them


class Case:
    """A case file loaded and checked with its overrides (what `smawave run CASE --set ...` reads).

    name, title, source, solver (the [solver] rod), resolved_toml (every key after overrides and
    defaults), resolved (the same as a dict), path, overrides (the --set strings).
    """

    def __init__(self, path, overrides, info):
        self.path = path
        self.overrides = list(overrides)
        self.name = info["name"]
        self.title = info["title"]
        self.source = info["source"]
        self.solver = info["solver"]
        self.resolved_toml = info["resolved_toml"]
        self.resolved = _json.loads(info["resolved_json"])

    def with_overrides(self, overrides):
        """This case with more overrides (applied after the existing ones), loaded and checked."""
        return load_case(self.path, self.overrides + _override_list(overrides))

    def __repr__(self):
        return f"smawave.Case({self.path!r}, name={self.name!r}, solver={self.solver!r})"


def load_case(path, overrides=None):
    """Load a case file (TOML) with overrides, checked exactly as the CLI checks them.

    overrides: a dict {"material.E_A_MPa": 60000, "physics.plasticity": False} (values as Python
    bool, int, float, str or list), or a list of "key=VALUE" strings as `--set` takes them.
    Raises InputError (file, key, value, reason) on bad input.
    """
    path = _os.fspath(path)
    ov = _override_list(overrides)
    return Case(path, ov, _core.load_case(path, ov))


def _as_case(scene, overrides, key, value):
    """scene (a Case or a path) with overrides and, unless value is None, key = value."""
    case = scene if isinstance(scene, Case) else load_case(scene)
    extra = _override_list(overrides) + ([] if value is None else [f"{key}={_toml(value)}"])
    return case.with_overrides(extra) if extra else case


class RunResult:
    """A rod run: what `smawave run` writes, as Python objects.

    solver, method; profiles: list of dicts (time_ms, and arrays x_m, stress_MPa,
    velocity_m_per_s, strain); gauges: list of dicts (x_m, and arrays time_ms, stress_MPa,
    velocity_m_per_s); xt: dict (time_ms [nt], x_m [nx], stress_MPa [nt, nx]); waves (the wave
    table), reflection (None without one), energy (dict of arrays), stats (dict), notes,
    reference (whether the exact reference is exact here), summary (summary.json's content);
    sundials_stats (SUNDIALS' own table, MOL). case: the Case it ran.
    """

    def __init__(self, d, case):
        self.case = case
        self.solver = d["solver"]
        self.method = d["method"]
        self.profiles = d["profiles"]
        self.gauges = d["gauges"]
        self.xt = d["xt"]
        self.summary = d["summary"]
        self.waves = self.summary["waves"]
        self.reflection = self.summary["reflection"]
        self.stats = self.summary["stats"]
        self.notes = self.summary["notes"]
        self.reference = self.summary["reference"]
        self.sundials_stats = d["sundials_stats"]
        import numpy as _np
        keys = self.summary["energy"][0].keys() if self.summary["energy"] else []
        self.energy = {k: _np.array([e[k] for e in self.summary["energy"]]) for k in keys}

    def profile(self, time_ms):
        """The profile nearest to time_ms."""
        return min(self.profiles, key=lambda p: abs(p["time_ms"] - time_ms))

    def __repr__(self):
        return (f"smawave.RunResult({self.summary['scene']!r}, solver={self.solver!r}, method={self.method!r}, "
                f"{len(self.profiles)} profiles, {len(self.waves)} waves)")


def run(scene, solver=None, overrides=None):
    """Run a rod scene (a Case or a case file path) and measure its waves; no file is written.

    solver: "mpm", "mol" or "reference" (as `smawave run --solver`); overrides as load_case's.
    Returns a RunResult. Raises InputError (bad input, a budget exceeded) or SolverError.
    """
    case = _as_case(scene, overrides, "solver.rod", solver)
    return RunResult(_core.run(case.path, case.overrides), case)


def point(scene, integrator=None, overrides=None):
    """Drive one material point through the case's [point] path (as `smawave point`).

    Returns a dict: arrays time_ms, strain, stress_MPa, eps_tr, eps_p, n, R_MPa, speed_m_per_s
    (the columns of point.csv), stage (a list of names), integrator, stats, case.
    """
    case = _as_case(scene, overrides, "solver.point_integrator", integrator)
    d = _core.point(case.path, case.overrides)
    d["case"] = case
    return d


def validate(suite=None, jobs=0, full=False, overrides=None):
    """Run the validation suite (validation/suite.toml by default) as `smawave validate` does.

    jobs: parallel jobs (0: every core); full: the fine resolutions; overrides: applied last to
    every job. Returns a dict: errors (the rows of errors.csv as dicts, empty cells None), jobs
    (scene, solver, status, message, wall_s, reference, result: a RunResult or None),
    bands_checked, bands_failed, wall_s. Nothing is written.
    """
    d = _core.validate("" if suite is None else _os.fspath(suite), int(jobs), bool(full), _override_list(overrides))
    for j in d["jobs"]:
        if j["result"] is not None:
            j["result"] = RunResult(j["result"], None)
    return d
