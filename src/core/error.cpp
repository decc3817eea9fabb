#include "smawave/core/error.hpp"

#include <fmt/format.h>

namespace smawave {

namespace {

// Values are shown as the user wrote them, cut to 80 characters and kept on one line.
std::string shown_value(std::string v) {
  for (auto& c : v)
    if (c == '\n' || c == '\r') c = ' ';
  if (v.size() > 80) v = v.substr(0, 77) + "...";
  return v;
}

std::string input_message(const std::string& file, const std::string& key, const std::string& value,
                          const std::string& reason) {
  std::string where = file.empty() ? std::string{} : file + ": ";
  if (key.empty()) return where + reason;
  if (value.empty()) return fmt::format("{}{}: {}", where, key, reason);
  return fmt::format("{}{} = {}: {}", where, key, shown_value(value), reason);
}

}  // namespace

InputError::InputError(std::string file, std::string key, std::string value, std::string reason)
    : std::runtime_error(input_message(file, key, value, reason)),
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
