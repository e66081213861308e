// AugmentedCholesky (facet/vtpi/detail/augmented_cholesky.h) against Eigen's dense solvers on
// random KKT matrices [W, J^T; J, -C]: the same solutions (refined to the unperturbed matrix,
// C = 0 included) and the inertia of a minimizer decided as the dense eigenvalues decide it.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <omp.h>
#include <random>

#include "facet/vtpi/detail/augmented_cholesky.h"

using facet::vtpi::detail::AugmentedCholesky;

namespace {

struct RandomKkt {
  int n = 0, m = 0;
  Eigen::MatrixXd K;               ///< dense, symmetric
  Eigen::SparseMatrix<double> lower;
};

// W: a sparse symmetric matrix on a ring of n unknowns (shift on the diagonal), J: m rows of
// 4 random unknowns each (as a coplanarity row touches a face's corners), -c on the rows' diagonal.
RandomKkt random_kkt(int n, int m, double shift, double c, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  RandomKkt k;
  k.n = n, k.m = m;
  k.K = Eigen::MatrixXd::Zero(n + m, n + m);
  for (int i = 0; i < n; ++i) {
    k.K(i, i) = shift + u(rng);
    const int j = (i + 1) % n;
    const double v = 0.3 * u(rng);
    k.K(i, j) += v, k.K(j, i) += v;
  }
  for (int r = 0; r < m; ++r) {
    for (int t = 0; t < 4; ++t) {
      const int col = static_cast<int>(rng() % n);
      const double v = u(rng);
      k.K(n + r, col) += v, k.K(col, n + r) += v;
    }
    k.K(n + r, n + r) = -c;
  }
  std::vector<Eigen::Triplet<double>> t;
  for (int col = 0; col < n + m; ++col)
    for (int row = col; row < n + m; ++row)
      if (k.K(row, col) != 0 || row == col) t.emplace_back(row, col, k.K(row, col));
  k.lower.resize(n + m, n + m);
  k.lower.setFromTriplets(t.begin(), t.end());
  k.lower.makeCompressed();
  return k;
}

int negative_eigenvalues(const Eigen::MatrixXd& K) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  return static_cast<int>((ev.array() < 0).count());
}

}  // namespace

TEST(AugmentedCholesky, SolvesTheUnperturbedSystemByRefinement) {
  for (double c : {0.0, 1e-9, 1e-3}) {
    const RandomKkt k = random_kkt(60, 20, 3.0, c, 7);
    ASSERT_EQ(negative_eigenvalues(k.K), k.m);  // W positive definite: a minimizer's inertia
    AugmentedCholesky chol;
    ASSERT_TRUE(chol.analyze(k.lower, k.n));
    ASSERT_TRUE(chol.factorize(k.lower.valuePtr()));
    EXPECT_TRUE(chol.positive_definite());
    EXPECT_EQ(chol.negative_pivots(), k.m);
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(-1, 1);
    Eigen::VectorXd b(k.n + k.m);
    for (int i = 0; i < b.size(); ++i) b[i] = u(rng);
    const Eigen::VectorXd x = chol.solve(b);
    const Eigen::VectorXd ref = k.K.fullPivLu().solve(b);
    EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-9 * ref.lpNorm<Eigen::Infinity>()) << "c = " << c;
    EXPECT_LT((k.K * x - b).lpNorm<Eigen::Infinity>(), 1e-10) << "c = " << c;
  }
}

TEST(AugmentedCholesky, DecidesTheInertiaAsTheEigenvaluesDo) {
  // W indefinite with growing shifts: the inertia is a minimizer's exactly for the large ones.
  int decided_both_ways[2] = {0, 0};
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const double shift = -0.5 + 0.15 * (seed % 20);
    const RandomKkt k = random_kkt(30, 10, shift, 0.0, seed);
    const bool minimizer = negative_eigenvalues(k.K) == k.m &&
                           (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(k.K).eigenvalues().array().abs() > 1e-8).all();
    AugmentedCholesky chol;
    ASSERT_TRUE(chol.analyze(k.lower, k.n));
    ASSERT_TRUE(chol.factorize(k.lower.valuePtr()));
    EXPECT_EQ(chol.positive_definite(), minimizer) << "seed " << seed << " shift " << shift;
    ++decided_both_ways[minimizer ? 1 : 0];
  }
  EXPECT_GT(decided_both_ways[0], 0);  // the sample covers both answers
  EXPECT_GT(decided_both_ways[1], 0);
}

TEST(AugmentedCholesky, RefusesRowsCoupledWithEachOther) {
  RandomKkt k = random_kkt(10, 3, 3.0, 0.0, 1);
  k.K(11, 10) = k.K(10, 11) = 0.5;
  std::vector<Eigen::Triplet<double>> t;
  for (int col = 0; col < 13; ++col)
    for (int row = col; row < 13; ++row)
      if (k.K(row, col) != 0 || row == col) t.emplace_back(row, col, k.K(row, col));
  k.lower.setFromTriplets(t.begin(), t.end());
  AugmentedCholesky chol;
  EXPECT_FALSE(chol.analyze(k.lower, k.n));
}

TEST(AugmentedCholesky, ItsResidualShowsASingularSystemItCannotSolve) {
  // Row 1 a copy of row 0 with C = 0: the unperturbed matrix is singular. For a right-hand side
  // outside its range the refinement cannot meet the system, and the residual says so (the
  // Newton path then hands the solve to MUMPS); the full-rank matrix is met to rounding.
  RandomKkt k = random_kkt(30, 10, 3.0, 0.0, 5);
  const int n = k.n;
  for (int col = 0; col < n; ++col) k.K(n + 1, col) = k.K(col, n + 1) = k.K(n, col);
  std::vector<Eigen::Triplet<double>> t;
  for (int col = 0; col < n + k.m; ++col)
    for (int row = col; row < n + k.m; ++row)
      if (k.K(row, col) != 0 || row == col) t.emplace_back(row, col, k.K(row, col));
  k.lower.setFromTriplets(t.begin(), t.end());
  k.lower.makeCompressed();
  AugmentedCholesky chol;
  ASSERT_TRUE(chol.analyze(k.lower, n));
  ASSERT_TRUE(chol.factorize(k.lower.valuePtr()));
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + k.m);
  b[n] = 1, b[n + 1] = -1;  // two copies of one row asked for different values
  chol.solve(b);
  EXPECT_GT(chol.last_relative_residual(), 1e-8);

  const RandomKkt full = random_kkt(30, 10, 3.0, 0.0, 5);
  AugmentedCholesky ok;
  ASSERT_TRUE(ok.analyze(full.lower, n));
  ASSERT_TRUE(ok.factorize(full.lower.valuePtr()));
  ok.solve(b);
  EXPECT_LT(ok.last_relative_residual(), 1e-12);
}

TEST(AugmentedCholesky, SolvesTheSameInsideAnOpenMpTeamAndLeavesOtherRegionsParallel) {
  // The solve runs CHOLMOD's OpenMP regions inline on the calling thread (GOMP_parallel,
  // augmented_cholesky.cpp) only outside a team: inside one, a region body run directly would
  // split its loops over threads that never run them. Other regions still get their team.
  const RandomKkt k = random_kkt(400, 150, 3.0, 0.0, 11);
  const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(k.n + k.m, -1, 1);
  auto factorize_and_solve = [&] {  // CHOLMOD's regions are in the numeric factorization
    AugmentedCholesky chol;
    EXPECT_TRUE(chol.analyze(k.lower, k.n));
    EXPECT_TRUE(chol.factorize(k.lower.valuePtr()));
    return chol.solve(b);
  };
  const Eigen::VectorXd alone = factorize_and_solve();
  Eigen::VectorXd in_team;
  int team = 0;
#pragma omp parallel num_threads(2)
  {
#pragma omp single
    {
      team = omp_get_num_threads();
      in_team = factorize_and_solve();
    }
  }
  EXPECT_EQ((in_team - alone).lpNorm<Eigen::Infinity>(), 0.0) << "team of " << team;
  EXPECT_LT((k.K * alone - b).lpNorm<Eigen::Infinity>(), 1e-10);
  long sum = 0;
  int threads = 0;
#pragma omp parallel for num_threads(2) reduction(+ : sum) reduction(max : threads)
  for (int i = 0; i < 1000; ++i) {
    sum += i;
    threads = std::max(threads, omp_get_num_threads());
  }
  EXPECT_EQ(sum, 999L * 1000 / 2);
  if (omp_get_thread_limit() >= 2 && omp_get_max_active_levels() >= 1) {
    EXPECT_EQ(threads, 2);
  }
}

