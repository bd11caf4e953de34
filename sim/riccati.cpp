#include "sim/riccati.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <sstream>
#include <vector>

#include "sim/lapack_argument_error.h"

extern "C" {
// SLICOT 5.0 SB02OD (Fortran 77): every argument by reference, LOGICAL as int, and the hidden
// lengths of the six CHARACTER arguments appended (gfortran passes them as size_t).
void sb02od_(const char* dico, const char* jobb, const char* fact, const char* uplo,
             const char* jobl, const char* sort, const int* n, const int* m, const int* p,
             const double* a, const int* lda, const double* b, const int* ldb, const double* q,
             const int* ldq, const double* r, const int* ldr, const double* l, const int* ldl,
             double* rcond, double* x, const int* ldx, double* alfar, double* alfai, double* beta,
             double* s, const int* lds, double* t, const int* ldt, double* u, const int* ldu,
             const double* tol, int* iwork, double* dwork, const int* ldwork, int* bwork, int* info,
             std::size_t dico_len, std::size_t jobb_len, std::size_t fact_len, std::size_t uplo_len,
             std::size_t jobl_len, std::size_t sort_len);
}

namespace subfdc::sim {
namespace {

enum class TimeDomain { kDiscrete, kContinuous };

std::string Shape(const Eigen::MatrixXd& m) {
  return std::to_string(m.rows()) + "x" + std::to_string(m.cols());
}

void RequireShape(const Eigen::MatrixXd& m, const char* name, Eigen::Index rows,
                  Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    throw std::invalid_argument(std::string("Riccati: ") + name + " is " + Shape(m) + ", must be " +
                                std::to_string(rows) + "x" + std::to_string(cols));
  }
}

void RequireFinite(const Eigen::MatrixXd& m, const char* name) {
  for (Eigen::Index j = 0; j < m.cols(); ++j) {
    for (Eigen::Index i = 0; i < m.rows(); ++i) {
      if (!std::isfinite(m(i, j))) {
        std::ostringstream out;
        out << "Riccati: " << name << "(" << i << "," << j << ") = " << m(i, j)
            << ", every entry must be finite";
        throw std::invalid_argument(out.str());
      }
    }
  }
}

// SB02OD reads one triangle only, so an asymmetric weight would be silently replaced: reject it.
void RequireSymmetric(const Eigen::MatrixXd& m, const char* name) {
  const double asymmetry = (m - m.transpose()).cwiseAbs().maxCoeff();
  const double scale = m.cwiseAbs().maxCoeff();
  if (asymmetry > 1e-12 * scale) {
    std::ostringstream out;
    out << "Riccati: " << name << " is not symmetric (max |" << name << " - " << name
        << "'| = " << asymmetry << " against max |" << name << "| = " << scale << ")";
    throw std::invalid_argument(out.str());
  }
}

// Smallest eigenvalue of a symmetric matrix and the largest magnitude, for definiteness tests
// relative to the matrix's own scale.
std::pair<double, double> EigenvalueRange(const Eigen::MatrixXd& m) {
  const Eigen::VectorXd eigenvalues =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m, Eigen::EigenvaluesOnly).eigenvalues();
  return {eigenvalues.minCoeff(), eigenvalues.cwiseAbs().maxCoeff()};
}

void ValidateArguments(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, const Eigen::MatrixXd& Q,
                       const Eigen::MatrixXd& R) {
  if (A.rows() == 0 || A.rows() != A.cols()) {
    throw std::invalid_argument("Riccati: A is " + Shape(A) + ", must be square and non-empty");
  }
  const Eigen::Index n = A.rows();
  if (B.rows() != n || B.cols() == 0) {
    throw std::invalid_argument("Riccati: B is " + Shape(B) + ", must have " + std::to_string(n) +
                                " rows (as A) and at least one column");
  }
  RequireShape(Q, "Q", n, n);
  RequireShape(R, "R", B.cols(), B.cols());
  RequireFinite(A, "A");
  RequireFinite(B, "B");
  RequireFinite(Q, "Q");
  RequireFinite(R, "R");
  RequireSymmetric(Q, "Q");
  RequireSymmetric(R, "R");
  const auto [q_min, q_scale] = EigenvalueRange(Q);
  if (q_min < -1e-12 * q_scale) {
    std::ostringstream out;
    out << "Riccati: Q has eigenvalue " << q_min << ", must be positive semidefinite";
    throw std::invalid_argument(out.str());
  }
  const auto [r_min, r_scale] = EigenvalueRange(R);
  if (!(r_min > 1e-14 * r_scale)) {
    std::ostringstream out;
    out << "Riccati: R has eigenvalue " << r_min << " (largest magnitude " << r_scale
        << "), must be positive definite";
    throw std::invalid_argument(out.str());
  }
}

std::string ExplainInfo(int info) {
  switch (info) {
    case 1:
      return "the extended matrix pencil is singular, possibly due to rounding errors";
    case 2:
      return "the QZ (or QR) algorithm failed";
    case 3:
      return "reordering of the generalized eigenvalues failed";
    case 4:
      return "after reordering, roundoff changed complex eigenvalues so the leading ones are no "
             "longer stable (eigenvalues near the stability boundary)";
    case 5:
      return "the computed dimension of the stable deflating subspace is not N: eigenvalues on the "
             "stability boundary, (A, B) not stabilizable or (Q, A) not detectable";
    case 6:
      return "a singular matrix was met while computing X: no stabilizing solution, typically "
             "(A, B) not stabilizable or (Q, A) not detectable";
    default:
      return "unknown INFO code";
  }
}

Eigen::MatrixXd Solve(TimeDomain domain, const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                      const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  ValidateArguments(A, B, Q, R);
  const int n = static_cast<int>(A.rows());
  const int m = static_cast<int>(B.cols());
  const int p = 0;  // Unused with FACT = 'N'.
  const int two_n = 2 * n;
  const int lds = two_n + m;  // S and T hold the extended pencil of order 2N+M before compression.
  const int ldl = 1;          // L is not referenced with JOBL = 'Z'.
  const int ldu = two_n;
  const int ldwork = std::max({14 * n + 23, 16 * n, 2 * n + m, 3 * m});
  const double tolerance = 0.0;  // SLICOT's default, machine epsilon.
  const double unused_l = 0.0;

  Eigen::MatrixXd x(n, n);
  std::vector<double> alfar(two_n), alfai(two_n), beta(two_n);
  std::vector<double> s(static_cast<std::size_t>(lds) * lds),
      t(static_cast<std::size_t>(lds) * two_n), u(static_cast<std::size_t>(ldu) * two_n),
      dwork(ldwork);
  std::vector<int> iwork(std::max({1, m, two_n})), bwork(two_n);
  double rcond = 0.0;
  int info = 0;
  const char dico = domain == TimeDomain::kDiscrete ? 'D' : 'C';
  const char jobb = 'B', fact = 'N', uplo = 'U', jobl = 'Z', sort = 'S';

  internal::TakeLapackArgumentError();  // Start clean on this thread.
  sb02od_(&dico, &jobb, &fact, &uplo, &jobl, &sort, &n, &m, &p, A.data(), &n, B.data(), &n,
          Q.data(), &n, R.data(), &m, &unused_l, &ldl, &rcond, x.data(), &n, alfar.data(),
          alfai.data(), beta.data(), s.data(), &lds, t.data(), &lds, u.data(), &ldu, &tolerance,
          iwork.data(), dwork.data(), &ldwork, bwork.data(), &info, 1, 1, 1, 1, 1, 1);
  const std::string equation = domain == TimeDomain::kDiscrete ? "DARE" : "CARE";
  if (auto report = internal::TakeLapackArgumentError(); report || info < 0) {
    throw RiccatiError(equation + ": SB02OD rejected an argument (INFO = " + std::to_string(info) +
                           "): " + report.value_or("no XERBLA report"),
                       info);
  }
  if (info > 0) {
    throw RiccatiError(
        equation + ": SB02OD failed with INFO = " + std::to_string(info) + ": " + ExplainInfo(info),
        info);
  }
  if (!x.allFinite()) {
    throw RiccatiError(
        equation + ": SB02OD returned a non-finite X (rcond = " + std::to_string(rcond) + ")", 0);
  }
  x = (0.5 * (x + x.transpose())).eval();

  // SB02OD assumes stabilizability and detectability rather than checking them; verify that the
  // returned X really is the stabilizing solution.
  Eigen::MatrixXd gain;
  if (domain == TimeDomain::kDiscrete) {
    gain = (R + B.transpose() * x * B).ldlt().solve(B.transpose() * x * A);
  } else {
    gain = R.ldlt().solve(B.transpose() * x);
  }
  const Eigen::VectorXcd poles = (A - B * gain).eigenvalues();
  for (Eigen::Index i = 0; i < poles.size(); ++i) {
    const bool stable =
        domain == TimeDomain::kDiscrete ? std::abs(poles(i)) < 1.0 : poles(i).real() < 0.0;
    if (!stable) {
      std::ostringstream out;
      out << equation << ": SB02OD's X does not stabilize the loop (closed-loop eigenvalue "
          << poles(i) << "); (A, B) is probably not stabilizable or (Q, A) not detectable";
      throw RiccatiError(out.str(), 0);
    }
  }
  return x;
}

}  // namespace

Eigen::MatrixXd SolveDiscreteAlgebraicRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                              const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R) {
  return Solve(TimeDomain::kDiscrete, A, B, Q, R);
}

Eigen::MatrixXd SolveContinuousAlgebraicRiccati(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                                const Eigen::MatrixXd& Q,
                                                const Eigen::MatrixXd& R) {
  return Solve(TimeDomain::kContinuous, A, B, Q, R);
}

}  // namespace subfdc::sim
