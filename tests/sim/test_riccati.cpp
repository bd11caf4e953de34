// SolveDiscreteAlgebraicRiccati / SolveContinuousAlgebraicRiccati (SLICOT SB02OD) against scipy's
// independent solvers, the equations' own residuals, closed forms, and bad input.

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "sim/lapack_argument_error.h"
#include "sim/riccati.h"
#include "tests/sim/scipy_reference.h"

namespace subfdc::sim {
namespace {

using testing::RelativeError;
using testing::ScipyReference;

// SB02OD solves to roughly machine precision times the condition of the problem; the systems are
// well conditioned, and scipy agrees to ~1e-13 on them.
constexpr double kAgreement = 1e-10;

Eigen::MatrixXd DareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                             const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd btxa = B.transpose() * X * A;
  return A.transpose() * X * A - X -
         btxa.transpose() * (R + B.transpose() * X * B).ldlt().solve(btxa) + Q;
}

Eigen::MatrixXd CareResidual(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                             const Eigen::MatrixXd& Q, const Eigen::MatrixXd& R,
                             const Eigen::MatrixXd& X) {
  const Eigen::MatrixXd btx = B.transpose() * X;
  return A.transpose() * X + X * A - btx.transpose() * R.ldlt().solve(btx) + Q;
}

// Residual relative to the size of the terms that cancel in it.
double RelativeResidual(const Eigen::MatrixXd& residual, const Eigen::MatrixXd& A,
                        const Eigen::MatrixXd& Q, const Eigen::MatrixXd& X) {
  const double scale = Q.norm() + X.norm() * (1.0 + A.norm() * A.norm());
  return residual.norm() / scale;
}

TEST(RiccatiTest, DiscreteMatchesScipyWithSmallResidualAndStableLoop) {
  for (const auto& system : ScipyReference()) {
    SCOPED_TRACE(system.name);
    const Eigen::MatrixXd& A = system.matrix("Ad");
    const Eigen::MatrixXd& B = system.matrix("Bd");
    const Eigen::MatrixXd& Q = system.matrix("Q");
    const Eigen::MatrixXd& R = system.matrix("R");
    const Eigen::MatrixXd X = SolveDiscreteAlgebraicRiccati(A, B, Q, R);
    EXPECT_LT(RelativeError(X, system.matrix("X_dare")), kAgreement);
    EXPECT_LT(RelativeResidual(DareResidual(A, B, Q, R, X), A, Q, X), 1e-13);
    EXPECT_EQ(X, X.transpose());
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(X).eigenvalues().minCoeff(), 0.0);
    const Eigen::MatrixXd K = (R + B.transpose() * X * B).ldlt().solve(B.transpose() * X * A);
    const Eigen::VectorXcd poles = (A - B * K).eigenvalues();
    for (Eigen::Index i = 0; i < poles.size(); ++i) EXPECT_LT(std::abs(poles(i)), 1.0);
  }
}

TEST(RiccatiTest, ContinuousMatchesScipyWithSmallResidualAndStableLoop) {
  for (const auto& system : ScipyReference()) {
    SCOPED_TRACE(system.name);
    const Eigen::MatrixXd& A = system.matrix("A");
    const Eigen::MatrixXd& B = system.matrix("B");
    const Eigen::MatrixXd& Q = system.matrix("Q");
    const Eigen::MatrixXd& R = system.matrix("R");
    const Eigen::MatrixXd X = SolveContinuousAlgebraicRiccati(A, B, Q, R);
    EXPECT_LT(RelativeError(X, system.matrix("X_care")), kAgreement);
    EXPECT_LT(RelativeResidual(CareResidual(A, B, Q, R, X), A, Q, X), 1e-13);
    EXPECT_EQ(X, X.transpose());
    const Eigen::VectorXcd poles = (A - B * R.ldlt().solve(B.transpose() * X)).eigenvalues();
    for (Eigen::Index i = 0; i < poles.size(); ++i) EXPECT_LT(poles(i).real(), 0.0);
  }
}

// Scalar DARE x = a^2 x - a^2 b^2 x^2 / (r + b^2 x) + q reduces to
// b^2 x^2 + (r (1 - a^2) - q b^2) x - q r = 0, whose positive root is the stabilizing solution.
TEST(RiccatiTest, ScalarDiscreteMatchesClosedForm) {
  for (const double a : {0.5, 1.0, 1.7}) {
    const double b = 0.8, q = 2.0, r = 0.3;
    const double c = r * (1.0 - a * a) - q * b * b;
    const double expected = (-c + std::sqrt(c * c + 4.0 * b * b * q * r)) / (2.0 * b * b);
    const Eigen::MatrixXd X = SolveDiscreteAlgebraicRiccati(
        Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
        Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    EXPECT_NEAR(X(0, 0), expected, 1e-13 * expected) << "a = " << a;
  }
}

// Scalar CARE 2 a x - b^2 x^2 / r + q = 0: x = r (a + sqrt(a^2 + b^2 q / r)) / b^2.
TEST(RiccatiTest, ScalarContinuousMatchesClosedForm) {
  for (const double a : {-1.0, 0.0, 2.5}) {
    const double b = 1.5, q = 0.7, r = 4.0;
    const double expected = r * (a + std::sqrt(a * a + b * b * q / r)) / (b * b);
    const Eigen::MatrixXd X = SolveContinuousAlgebraicRiccati(
        Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b),
        Eigen::MatrixXd::Constant(1, 1, q), Eigen::MatrixXd::Constant(1, 1, r));
    EXPECT_NEAR(X(0, 0), expected, 1e-13 * expected) << "a = " << a;
  }
}

// Runs `solve` and returns the what() of the exception type E it must throw.
template <typename E, typename F>
std::string MessageOf(F solve) {
  try {
    solve();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "no exception of the expected type";
  return "";
}

bool Contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(RiccatiTest, BadShapesAndValuesAreRejectedNamingTheArgument) {
  const Eigen::MatrixXd A = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd B = Eigen::MatrixXd::Ones(2, 1);
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  using E = std::invalid_argument;
  for (const auto solve : {&SolveDiscreteAlgebraicRiccati, &SolveContinuousAlgebraicRiccati}) {
    EXPECT_TRUE(
        Contains(MessageOf<E>([&] { solve(Eigen::MatrixXd::Ones(2, 3), B, Q, R); }), "A is 2x3"));
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(Eigen::MatrixXd(0, 0), B, Q, R); }), "A is 0x0"));
    EXPECT_TRUE(
        Contains(MessageOf<E>([&] { solve(A, Eigen::MatrixXd::Ones(3, 1), Q, R); }), "B is 3x1"));
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(A, B, Eigen::MatrixXd::Identity(3, 3), R); }),
                         "Q is 3x3, must be 2x2"));
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(A, B, Q, Eigen::MatrixXd::Identity(2, 2)); }),
                         "R is 2x2, must be 1x1"));
    Eigen::MatrixXd bad = A;
    bad(1, 0) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(bad, B, Q, R); }), "A(1,0) = nan"));
    Eigen::MatrixXd bad_q = Q;
    bad_q(0, 0) = std::numeric_limits<double>::infinity();
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(A, B, bad_q, R); }), "Q(0,0) = inf"));
    bad_q = Q;
    bad_q(0, 1) = 0.5;
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(A, B, bad_q, R); }), "Q is not symmetric"));
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(A, B, -Q, R); }), "positive semidefinite"));
    EXPECT_TRUE(Contains(MessageOf<E>([&] { solve(A, B, Q, Eigen::MatrixXd::Zero(1, 1)); }),
                         "R has eigenvalue 0"));
  }
}

// An unstable mode that no input reaches, and that Q sees: no stabilizing solution exists.
TEST(RiccatiTest, UnstabilizablePairRaisesRiccatiError) {
  const Eigen::MatrixXd B = (Eigen::MatrixXd(2, 1) << 0.0, 1.0).finished();
  const Eigen::MatrixXd Q = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::MatrixXd R = Eigen::MatrixXd::Identity(1, 1);
  const Eigen::MatrixXd Ad = Eigen::Vector2d(1.2, 0.5).asDiagonal();
  const std::string discrete =
      MessageOf<RiccatiError>([&] { SolveDiscreteAlgebraicRiccati(Ad, B, Q, R); });
  EXPECT_TRUE(Contains(discrete, "DARE")) << discrete;
  EXPECT_TRUE(Contains(discrete, "stabiliz")) << discrete;
  const Eigen::MatrixXd Ac = Eigen::Vector2d(0.3, -1.0).asDiagonal();
  const std::string continuous =
      MessageOf<RiccatiError>([&] { SolveContinuousAlgebraicRiccati(Ac, B, Q, R); });
  EXPECT_TRUE(Contains(continuous, "CARE")) << continuous;
  EXPECT_TRUE(Contains(continuous, "stabiliz")) << continuous;
}

}  // namespace
}  // namespace subfdc::sim

// SB02OD's own argument check ends in XERBLA; sim/ replaces LAPACK's (which STOPs the process)
// with one that records the report. Calling SB02OD directly with DICO = 'X' must return with
// INFO = -1 and leave the report, and the process must go on.
extern "C" void sb02od_(const char*, const char*, const char*, const char*, const char*,
                        const char*, const int*, const int*, const int*, const double*, const int*,
                        const double*, const int*, const double*, const int*, const double*,
                        const int*, const double*, const int*, double*, double*, const int*,
                        double*, double*, double*, double*, const int*, double*, const int*,
                        double*, const int*, const double*, int*, double*, const int*, int*, int*,
                        std::size_t, std::size_t, std::size_t, std::size_t, std::size_t,
                        std::size_t);

TEST(RiccatiTest, SlicotArgumentErrorIsRecordedNotFatal) {
  const int n = 1, m = 1, p = 0, one = 1, three = 3, two = 2, ldwork = 64;
  double a = 1.0, b = 1.0, q = 1.0, r = 1.0, l = 0.0, rcond = 0.0, x = 0.0, tol = 0.0;
  double alfar[2], alfai[2], beta[2], s[9], t[6], u[4], dwork[64];
  int iwork[2], bwork[2], info = 0;
  subfdc::sim::internal::TakeLapackArgumentError();
  sb02od_("X", "B", "N", "U", "Z", "S", &n, &m, &p, &a, &one, &b, &one, &q, &one, &r, &one, &l,
          &one, &rcond, &x, &one, alfar, alfai, beta, s, &three, t, &three, u, &two, &tol, iwork,
          dwork, &ldwork, bwork, &info, 1, 1, 1, 1, 1, 1);
  EXPECT_EQ(info, -1);
  const auto report = subfdc::sim::internal::TakeLapackArgumentError();
  ASSERT_TRUE(report.has_value());
  EXPECT_NE(report->find("SB02OD"), std::string::npos) << *report;
  EXPECT_NE(report->find("argument 1"), std::string::npos) << *report;
  EXPECT_FALSE(subfdc::sim::internal::TakeLapackArgumentError().has_value());
}
