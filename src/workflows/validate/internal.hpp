#pragma once
// Inside the validation workflow (src/workflows/validate/): the job list that plan.cpp builds
// and jobs.cpp runs, and the suite.json writer of report.cpp.
#include <filesystem>
#include <string>
#include <vector>

#include "smawave/io/case.hpp"
#include "smawave/rod/run.hpp"
#include "smawave/workflows/validate.hpp"

namespace smawave::workflows::detail {

// The rod solvers a suite may list, in the error table's column order.
// The suite's solvers, from the rod solver registry: the exact reference first, then the others.
inline const std::vector<std::string> kSuiteSolvers = [] {
  std::vector<std::string> v{name_of(RodSolver::reference)};
  for (const auto& e : rod_solvers())
    if (e.id != RodSolver::reference) v.emplace_back(e.name);
  return v;
}();

// One (scene, solver) job with its case loaded (every override applied).
struct Job {
  const SuiteScene* scene = nullptr;
  std::string solver;
  io::LoadedCase lc;
};

// Every job of the suite at the resolution of opt.full, in suite order; InputError when a case
// does not load with its overrides (before anything runs).
std::vector<Job> plan_jobs(const Suite& suite, const ValidateOptions& opt);

void write_suite_json(const std::filesystem::path& file, const Suite& suite, const std::vector<Job>& jobs,
                      const std::vector<JobResult>& res, bool full);

inline std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

}  // namespace smawave::workflows::detail
