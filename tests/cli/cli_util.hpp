#pragma once
// Running the smawave executable from a test, without a shell (io::run_process), and looking at
// what it left behind.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "smawave/io/process.hpp"

namespace smawave::test {

inline io::ProcessResult run_smawave(std::vector<std::string> args, double timeout_s = 300.0) {
  args.insert(args.begin(), SMAWAVE_BINARY);
  return io::run_process(args, timeout_s, 1 << 20, /*separate_stderr=*/true);
}

inline std::string source(const std::string& rel) { return std::string(SMAWAVE_SOURCE_DIR) + "/" + rel; }

// A fresh, empty folder under the system temp directory.
inline std::filesystem::path fresh_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("smawave_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline int count_lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  if (!s.empty() && s.back() != '\n') ++n;
  return n;
}

// Entries of dir whose name holds ".staging-" or ".old-" (what a stage leaves while it works).
inline std::vector<std::string> leftovers(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    const auto f = e.path().filename().string();
    if (f.find(".staging-") != std::string::npos || f.find(".old-") != std::string::npos) out.push_back(f);
  }
  return out;
}

}  // namespace smawave::test
