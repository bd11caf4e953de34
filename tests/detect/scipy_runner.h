#pragma once

// Runs tests/detect/scipy_values.py with Debian's python3 (numpy/scipy) and returns the numbers
// it prints, one per line.

#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace subfdc::detect::testing {

inline std::vector<double> RunScipy(const std::string& args) {
  const std::string cmd =
      std::string(SUBFDC_SCIPY_PYTHON) + " " + SUBFDC_TESTS_DIR + "/scipy_values.py " + args;
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run: " + cmd);
  std::vector<double> values;
  char line[256];
  while (std::fgets(line, sizeof line, pipe)) values.push_back(std::stod(line));
  if (pclose(pipe) != 0) throw std::runtime_error("failed: " + cmd);
  return values;
}

}  // namespace subfdc::detect::testing
