#pragma once
// Errors of smawave. Two kinds reach the user:
//  - InputError: bad input (file, key, value, reason); the CLI prints it on one line, exits 2.
//  - SolverError: a numerical solver failed; carries the solver's own diagnosis
//    (function, flag and flag name, time); the CLI prints it and exits 3.
#include <stdexcept>
#include <string>

namespace smawave {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string key, std::string value, std::string reason);
  const std::string& file() const noexcept { return file_; }
  const std::string& key() const noexcept { return key_; }
  const std::string& value() const noexcept { return value_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string file_, key_, value_, reason_;
};

class SolverError : public std::runtime_error {
 public:
  // solver: e.g. "arkode-dirk"; function: e.g. "ARKStepEvolve"; flag: the SUNDIALS return
  // value; flag_name: e.g. "ARK_CONV_FAILURE"; t: the time reached (s).
  SolverError(std::string solver, std::string function, int flag, std::string flag_name,
              double t, std::string detail = {});
  const std::string& solver() const noexcept { return solver_; }
  const std::string& function() const noexcept { return function_; }
  int flag() const noexcept { return flag_; }
  const std::string& flag_name() const noexcept { return flag_name_; }
  double time() const noexcept { return t_; }

 private:
  std::string solver_, function_;
  int flag_;
  std::string flag_name_;
  double t_;
};

// Program-logic failure (a bug, not bad input).
class InternalError : public std::logic_error {
  using std::logic_error::logic_error;
};

}  // namespace smawave

namespace smawave {
// A capability that a later issue fills in; the CLI exits 4 and writes nothing.
class NotImplemented : public std::runtime_error {
  using std::runtime_error::runtime_error;
};
}  // namespace smawave
