#pragma once
// Runs tests/sim/riccati_reference.py under Debian's numpy/scipy interpreter and parses what it
// prints: the fixed test systems and scipy's Riccati, zero-order-hold and LQR results for them,
// or scipy's discrete LQR for one system a test passes in a file.

#include <Eigen/Dense>
#include <cstdio>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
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

/// Runs `command` and parses what it prints (the format of riccati_reference.py).
inline std::vector<ReferenceSystem> RunReference(const std::string& command) {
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

inline std::string ReferenceScript() {
  return std::string(SUBFDC_SCIPY_PYTHON) + " " + SUBFDC_TESTS_DIR + "/riccati_reference.py";
}

inline std::vector<ReferenceSystem> LoadScipyReference() {
  return RunReference(ReferenceScript());
}

/// scipy's DARE solution, gain and poles for one discrete system (X_dare, K, poles_re, poles_im),
/// passed to the script through a file at `path` (overwritten).
inline ReferenceSystem ScipyDiscreteLqr(const Eigen::MatrixXd& ad, const Eigen::MatrixXd& bd,
                                        const Eigen::MatrixXd& q, const Eigen::MatrixXd& r,
                                        const std::string& path) {
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + path);
    for (const auto& [name, m] : {std::pair<const char*, const Eigen::MatrixXd*>{"Ad", &ad},
                                  {"Bd", &bd},
                                  {"Q", &q},
                                  {"R", &r}}) {
      std::fprintf(f, "matrix %s %ld %ld", name, static_cast<long>(m->rows()),
                   static_cast<long>(m->cols()));
      for (Eigen::Index k = 0; k < m->size(); ++k) std::fprintf(f, " %.17g", m->data()[k]);
      std::fprintf(f, "\n");
    }
    std::fclose(f);
  }
  return RunReference(ReferenceScript() + " " + path).front();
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
