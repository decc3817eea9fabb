#include "smawave/core/error.hpp"

#include <fmt/format.h>

namespace smawave {

InputError::InputError(std::string file, std::string key, std::string value, std::string reason)
    : std::runtime_error(key.empty() ? fmt::format("{}: {}", file.empty() ? "<input>" : file, reason)
                         : value.empty()
                             ? fmt::format("{}: {}: {}", file.empty() ? "<input>" : file, key, reason)
                             : fmt::format("{}: {} = {}: {}", file.empty() ? "<input>" : file, key, value, reason)),
      file_(std::move(file)), key_(std::move(key)), value_(std::move(value)),
      reason_(std::move(reason)) {}

SolverError::SolverError(std::string solver, std::string function, int flag,
                         std::string flag_name, double t, std::string detail)
    : std::runtime_error(fmt::format("{} failed: {} returned {} ({}) at t = {:.6g} s{}{}", solver,
                                     function, flag_name, flag, t, detail.empty() ? "" : ": ",
                                     detail)),
      solver_(std::move(solver)), function_(std::move(function)), flag_(flag),
      flag_name_(std::move(flag_name)), t_(t) {}

}  // namespace smawave
