// smawave._core: the Python binding of smawave's typed workflows (include/smawave/workflows/run.hpp,
// workflows/validate.hpp).
// The package smawave (python/smawave/__init__.py) wraps it; users call smawave.load_case, run,
// point, validate. Arrays are numpy float64 in the units of the CSV columns (ms, m, MPa, m/s),
// with the same finite check and the same round-off cleaning as the files (io::finite,
// io::clean). The GIL is released while a solver runs; every C++ error becomes a Python
// exception: smawave.InputError (ValueError; file, key, value, reason), smawave.SolverError
// (RuntimeError), NotImplementedError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "smawave/core/error.hpp"
#include "smawave/core/units.hpp"
#include "smawave/io/case.hpp"
#include "smawave/io/output.hpp"
#include "smawave/io/run_files.hpp"
#include "smawave/rod/run.hpp"
#include "smawave/workflows/run.hpp"
#include "smawave/workflows/validate.hpp"

namespace py = pybind11;
using namespace smawave;

namespace {

// A vector converted (times `scale`, values below `tiny` written as 0, as the CSVs do) into a
// new numpy array; a NaN or an infinity is a SolverError naming `what`.
py::array_t<double> array(const std::vector<double>& v, const char* what, double scale = 1.0, double tiny = 0.0) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  auto m = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < v.size(); ++i) m(static_cast<py::ssize_t>(i)) = io::clean(io::finite(v[i], what) * scale, tiny);
  return a;
}

py::dict case_dict(const io::LoadedCase& lc) {
  py::dict d;
  d["name"] = lc.scene.name;
  d["title"] = lc.scene.title;
  d["source"] = lc.scene.source;
  d["solver"] = name_of(lc.scene.solver.rod);
  d["resolved_toml"] = lc.resolved_toml;
  d["resolved_json"] = lc.resolved_json;
  return d;
}

// summary.json's content (waves, reflection, energy, stats, notes, reference) as Python objects.
py::object summary(const RodResult& r, const analysis::Measurements& m, const Scene& s) {
  return py::module_::import("json").attr("loads")(io::summary_json(r, m, s).dump());
}

py::dict run_dict(const RodResult& r, const analysis::Measurements& m, const Scene& s) {
  constexpr double ms = 1e3, MPa = 1e-6;
  py::dict d;
  d["solver"] = r.solver;
  d["method"] = r.method;
  py::list profiles;
  for (const auto& p : r.profiles) {
    py::dict o;
    o["time_ms"] = io::finite(p.t, "profile time") * ms;
    o["x_m"] = array(p.x, "profile position");
    o["stress_MPa"] = array(p.stress, "profile stress", MPa, io::kTinyMPa);
    o["velocity_m_per_s"] = array(p.velocity, "profile velocity", 1.0, io::kTinyVelocity);
    std::vector<double> strain = p.strain;
    strain.resize(p.x.size(), 0.0);  // as profiles.csv: 0 where a solver has no strain
    o["strain"] = array(strain, "profile strain", 1.0, io::kTinyStrain);
    profiles.append(o);
  }
  d["profiles"] = profiles;
  py::list gauges;
  for (const auto& g : r.gauges) {
    py::dict o;
    o["x_m"] = io::finite(g.x, "gauge position");
    o["time_ms"] = array(g.t, "gauge time", ms);
    o["stress_MPa"] = array(g.stress, "gauge stress", MPa, io::kTinyMPa);
    std::vector<double> vel = g.velocity;
    vel.resize(g.t.size(), 0.0);
    o["velocity_m_per_s"] = array(vel, "gauge velocity", 1.0, io::kTinyVelocity);
    gauges.append(o);
  }
  d["gauges"] = gauges;
  py::dict xt;
  xt["time_ms"] = array(r.xt.t, "x-t time", ms);
  xt["x_m"] = array(r.xt.x, "x-t position");
  py::array_t<double> field = array(r.xt.stress, "x-t stress", MPa, io::kTinyMPa);
  xt["stress_MPa"] = field.reshape({static_cast<py::ssize_t>(r.xt.t.size()), static_cast<py::ssize_t>(r.xt.x.size())});
  d["xt"] = xt;
  d["summary"] = summary(r, m, s);
  d["sundials_stats"] = r.sundials_stats_table;
  return d;
}

py::dict point_dict(const workflows::PointOutput& p) {
  constexpr double ms = 1e3, MPa = 1e-6;
  auto column = [&](auto get, const char* what, double scale, double tiny) {
    std::vector<double> v;
    v.reserve(p.rows.size());
    for (const auto& r : p.rows) v.push_back(get(r));
    return array(v, what, scale, tiny);
  };
  py::dict d;
  d["integrator"] = p.integrator;
  d["time_ms"] = column([](const PointRow& r) { return r.t; }, "point time", ms, 0.0);
  d["strain"] = column([](const PointRow& r) { return r.strain; }, "point strain", 1.0, io::kTinyStrain);
  d["stress_MPa"] = column([](const PointRow& r) { return r.stress; }, "point stress", MPa, io::kTinyMPa);
  d["eps_tr"] = column([](const PointRow& r) { return r.eps_tr; }, "point eps_tr", 1.0, io::kTinyStrain);
  d["eps_p"] = column([](const PointRow& r) { return r.eps_p; }, "point eps_p", 1.0, io::kTinyStrain);
  d["n"] = column([](const PointRow& r) { return r.n; }, "point n", 1.0, io::kTinyStrain);
  d["R_MPa"] = column([](const PointRow& r) { return r.R; }, "point R", MPa, io::kTinyMPa);
  d["speed_m_per_s"] = column([](const PointRow& r) { return r.speed; }, "point speed", 1.0, 0.0);
  py::list stage;
  for (const auto& r : p.rows) stage.append(std::string(stage_name(r.stage)));
  d["stage"] = stage;
  d["stats"] = io::point_stats_map(p.stats);
  return d;
}

py::object opt(const std::optional<double>& v) { return v ? py::object(py::float_(*v + 0.0)) : py::object(py::none()); }

// One row of errors.csv, its columns by name (empty cells are None).
py::dict error_row(const workflows::ErrorRow& r) {
  py::dict d;
  d["scene"] = r.scene;
  d["quantity"] = r.quantity;
  d["unit"] = r.unit;
  d["reference"] = opt(r.reference);
  d["mpm"] = opt(r.mpm);
  d["mpm_rel_error"] = opt(r.mpm_rel);
  d["mol"] = opt(r.mol);
  d["mol_rel_error"] = opt(r.mol_rel);
  d["paper"] = opt(r.paper);
  d["bekker"] = opt(r.bekker);
  d["band"] = r.band;
  d["pass"] = r.pass ? py::object(py::bool_(*r.pass)) : py::object(py::none());
  d["mpm_mol_rel_error"] = opt(r.mpm_mol_rel);
  d["reference_rel_error"] = opt(r.reference_rel);
  d["rel_to"] = r.rel_to;
  d["note"] = r.note;
  return d;
}

io::LoadedCase load(const std::string& path, const std::vector<std::string>& overrides) {
  return io::load_case(path, overrides);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "smawave's typed workflows (the package smawave wraps them)";
  static py::exception<InputError> input_error(m, "InputError", PyExc_ValueError);
  static py::exception<SolverError> solver_error(m, "SolverError", PyExc_RuntimeError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object exc = py::handle(input_error.ptr())(e.what());
      exc.attr("file") = e.file();
      exc.attr("key") = e.key();
      exc.attr("value") = e.value();
      exc.attr("reason") = e.reason();
      PyErr_SetObject(input_error.ptr(), exc.ptr());
    } catch (const SolverError& e) {
      py::object exc = py::handle(solver_error.ptr())(e.what());
      exc.attr("solver") = e.solver();
      exc.attr("function") = e.function();
      exc.attr("flag_name") = e.flag_name();
      exc.attr("time_s") = e.time();
      PyErr_SetObject(solver_error.ptr(), exc.ptr());
    } catch (const NotImplemented& e) {
      PyErr_SetString(PyExc_NotImplementedError, e.what());
    }
  });

  m.def("version", &io::version_string);
  m.def("data_dir", [] { return io::source_dir().string(); });
  m.def("load_case", [](const std::string& path, const std::vector<std::string>& overrides) {
          return case_dict(load(path, overrides));
        }, py::arg("path"), py::arg("overrides"));
  m.def("run", [](const std::string& path, const std::vector<std::string>& overrides) {
          const auto lc = load(path, overrides);
          if (lc.scene.output.fields != FieldFormat::none)
            throw InputError(lc.scene.source, "output.fields", config::name_of(lc.scene.output.fields),
                             "smawave.run returns the fields as arrays and writes no file; fields.h5 is "
                             "written by the command `smawave run`");
          workflows::RunOutput r;
          {
            py::gil_scoped_release nogil;
            r = workflows::run(lc.scene);
          }
          py::dict d = run_dict(r.result, r.measured, lc.scene);
          d["case"] = case_dict(lc);
          return d;
        }, py::arg("path"), py::arg("overrides"));
  m.def("point", [](const std::string& path, const std::vector<std::string>& overrides) {
          const auto lc = load(path, overrides);
          workflows::PointOutput p;
          {
            py::gil_scoped_release nogil;
            p = workflows::point(lc.scene);
          }
          py::dict d = point_dict(p);
          d["case"] = case_dict(lc);
          return d;
        }, py::arg("path"), py::arg("overrides"));
  m.def("validate", [](const std::string& suite_path, int jobs, bool full, const std::vector<std::string>& overrides) {
          const workflows::Suite suite = workflows::load_suite(suite_path.empty() ? (io::source_dir() / "validation" / "suite.toml").string()
                                                                    : suite_path);
          workflows::ValidateOptions vo;
          vo.full = full;
          vo.jobs = jobs;
          vo.sets = overrides;
          vo.term = nullptr;
          vo.plots = false;
          workflows::ValidationReport rep;
          {
            py::gil_scoped_release nogil;
            rep = workflows::validate(suite, vo);
          }
          py::dict d;
          py::list rows, job_list;
          for (const auto& r : rep.rows) rows.append(error_row(r));
          for (const auto& j : rep.jobs) {
            py::dict o;
            o["scene"] = j.scene;
            o["solver"] = j.solver;
            o["status"] = j.status;
            o["message"] = j.message;
            o["wall_s"] = j.wall_s;
            o["reference"] = j.reference;
            o["result"] = j.status == "ok" ? py::object(run_dict(j.result, j.measured, j.resolved)) : py::object(py::none());
            job_list.append(o);
          }
          d["suite"] = suite.path;
          d["errors"] = rows;
          d["jobs"] = job_list;
          d["bands_checked"] = rep.bands_checked;
          d["bands_failed"] = rep.bands_failed;
          d["wall_s"] = rep.wall_s;
          return d;
        }, py::arg("suite"), py::arg("jobs"), py::arg("full"), py::arg("overrides"));
}
