#pragma once
// Runs tests/sim/riccati_reference.py under Debian's numpy/scipy interpreter and parses what it
// prints: the fixed test systems and scipy's Riccati, zero-order-hold and LQR results for them.

#include <Eigen/Dense>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace subfdc::sim::testing {

struct ReferenceSystem {
  std::string name;
  std::map<std::string, double> scalars;
  std::map<std::string, Eigen::MatrixXd> matrices;

  const Eigen::MatrixXd& matrix(const std::string& key) const {
    const auto it = matrices.find(key);
    if (it == matrices.end()) throw std::runtime_error(name + ": reference lacks matrix " + key);
    return it->second;
  }
  double scalar(const std::string& key) const {
    const auto it = scalars.find(key);
    if (it == scalars.end()) throw std::runtime_error(name + ": reference lacks scalar " + key);
    return it->second;
  }
};

/// The parsed reference, computed once per test process (the interpreter takes ~0.4 s to start).
inline const std::vector<ReferenceSystem>& ScipyReference();

inline std::vector<ReferenceSystem> LoadScipyReference() {
  const std::string command =
      std::string(SUBFDC_SCIPY_PYTHON) + " " + SUBFDC_TESTS_DIR + "/riccati_reference.py";
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe.get()) != nullptr) output += buffer;
  const int status = pclose(pipe.release());
  if (status != 0) {
    throw std::runtime_error(command + " exited with status " + std::to_string(status));
  }
  std::vector<ReferenceSystem> systems;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    std::istringstream in(line);
    std::string kind;
    in >> kind;
    if (kind == "system") {
      systems.emplace_back();
      in >> systems.back().name;
    } else if (kind == "scalar") {
      std::string key;
      double value = 0.0;
      in >> key >> value;
      systems.back().scalars[key] = value;
    } else if (kind == "matrix") {
      std::string key;
      Eigen::Index rows = 0, cols = 0;
      in >> key >> rows >> cols;
      Eigen::MatrixXd m(rows, cols);
      for (Eigen::Index k = 0; k < rows * cols; ++k) in >> m.data()[k];
      if (!in) throw std::runtime_error("malformed reference line: " + line.substr(0, 80));
      systems.back().matrices[key] = m;
    }
  }
  if (systems.empty()) throw std::runtime_error(command + " printed no systems");
  return systems;
}

inline const std::vector<ReferenceSystem>& ScipyReference() {
  static const std::vector<ReferenceSystem> reference = LoadScipyReference();
  return reference;
}

/// Largest entry-wise difference relative to the reference's largest entry.
inline double RelativeError(const Eigen::MatrixXd& actual, const Eigen::MatrixXd& reference) {
  return (actual - reference).cwiseAbs().maxCoeff() / reference.cwiseAbs().maxCoeff();
}

}  // namespace subfdc::sim::testing
