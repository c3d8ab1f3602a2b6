#pragma once
// Helpers shared by the tests: the external data folder and small generated meshes.
#include <gtest/gtest.h>

#include <Eigen/Sparse>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "sqe/mesh.h"
#include "sqe/mesh_generators.h"

namespace sqe::test {

/// The folder of real meshes (../shared/data in CI), from SQE_DATA_DIR; empty when absent.
inline std::string data_dir() {
  const char* dir = std::getenv("SQE_DATA_DIR");
  if (!dir || !*dir || !std::filesystem::is_directory(dir)) return "";
  return dir;
}

/// Skips the current test, saying why, when `relative` is not in the data folder.
#define SQE_REQUIRE_DATA_FILE(variable, relative)                                                      \
  const std::string variable = [&] {                                                                   \
    const std::string dir = ::sqe::test::data_dir();                                                   \
    return dir.empty() ? std::string() : dir + "/" + (relative);                                       \
  }();                                                                                                 \
  if (variable.empty()) GTEST_SKIP() << "SQE_DATA_DIR is not set to the shared data folder; skipping"; \
  if (!std::filesystem::exists(variable)) GTEST_SKIP() << variable << " is absent; skipping"

/// A planar grid with its interior vertices jittered (so no two triangles are alike).
inline Mesh jittered_grid(int nx, int ny, unsigned seed = 1, double amount = 0.25) {
  Mesh mesh = planar_grid(nx, ny, 1.0 * nx, 1.0 * ny);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-amount, amount);
  for (Index j = 1; j < ny; ++j)
    for (Index i = 1; i < nx; ++i) {
      const Index v = j * (nx + 1) + i;
      mesh.vertices(v, 0) += jitter(rng);
      mesh.vertices(v, 1) += jitter(rng);
    }
  return mesh;
}

/// n x n symmetric, strictly diagonally dominant (so SPD), about `per_row` off-diagonal entries
/// per row with random values and positions.
inline Eigen::SparseMatrix<double> random_spd(int n, int per_row, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> column(0, n - 1);
  std::uniform_real_distribution<double> value(-1.0, 1.0);
  std::vector<Eigen::Triplet<double>> entries;
  Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(n, 0.5);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < per_row / 2; ++k) {
      const int j = column(rng);
      if (j == i) continue;
      const double v = value(rng);
      entries.emplace_back(i, j, v);
      entries.emplace_back(j, i, v);
      diagonal(i) += std::abs(v);
      diagonal(j) += std::abs(v);
    }
  for (int i = 0; i < n; ++i) entries.emplace_back(i, i, diagonal(i));
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  return A;
}

/// A matrix of standard normal entries from a fixed seed.
inline Eigen::MatrixXd random_matrix(Index rows, Index cols, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

/// A path in the current test's own folder, build/tests/tmp/SUITE.NAME/ (created on first use),
/// so tests run in parallel (ctest -j) never share a file; outside a test, build/tests/tmp/.
inline std::string temp_path(const std::string& name) {
  std::string dir = SQE_TEST_TMP;
  if (const auto* info = ::testing::UnitTest::GetInstance()->current_test_info()) {
    std::string test = std::string(info->test_suite_name()) + "." + info->name();
    for (char& c : test)
      if (c == '/') c = '_';  // parameterised tests: Prefix/Suite.Name/0
    dir += "/" + test;
    std::filesystem::create_directories(dir);
  }
  return dir + "/" + name;
}

}  // namespace sqe::test
