// A mesh partitioned over processes, simulated in one process: the parts own every element and
// facet once, and the processes' shares of E^T W_n E (each assembled from its own rows of E and
// its share W_r of W_n) sum to the whole matrix; so do the shares of the energy. The targets of
// a part are the whole targets at its sites and zero elsewhere. A solver that cannot add the
// shares is refused.
#include <Eigen/Dense>

#include <algorithm>
#include <set>
#include <utility>

#include "sqe/energies/linear_planar_deformation.h"
#include "sqe/energies/planar_arap.h"
#include "sqe/energy_minimizer.h"
#include "sqe/errors.h"
#include "sqe/mesh_part.h"
#include "sqe/mesh_partition.h"
#include "sqe/quadratic_problem.h"
#include "sqe/smoothing_norm.h"
#include "test_support.h"

namespace sqe {
namespace {

/// Rank r of P's part, with a sum that leaves each share as it is (one process plays all).
std::shared_ptr<const MeshPart> part_of(const Mesh& mesh, int rank, int P) {
  return std::make_shared<MeshPart>(contiguous_mesh_part(mesh, rank, P, [](double*, std::size_t) {}));
}

SmoothingNorm norm_of(const Mesh& mesh, double beta, std::shared_ptr<const MeshPart> part = nullptr) {
  SmoothingNormOptions options;
  options.beta = beta;
  options.part = std::move(part);
  return SmoothingNorm(mesh, options);
}

TEST(MeshPart, ContiguousPartsOwnEveryElementAndFacetOnce) {
  const Mesh mesh = test::jittered_grid(12, 9);
  const InteriorFacets facets = interior_facets(mesh);
  const int P = 3;
  Index owned = 0;
  std::vector<int> facet_owners(static_cast<size_t>(facets.count()), 0);
  for (int r = 0; r < P; ++r) {
    const auto part = part_of(mesh, r, P);
    owned += part->owned;
    EXPECT_LE(std::abs(part->owned * P - mesh.element_count()), P) << "rank " << r << ": a third of the elements";
    // The facets between two blocks belong to the lower rank: its ghosts are the next block's edge.
    if (r + 1 < P) {
      EXPECT_GT(part->ghosts, 0) << "rank " << r;
    } else {
      EXPECT_EQ(part->ghosts, 0) << "the last rank owns no facet to a later block";
    }
    EXPECT_LT(part->ghosts, part->owned / 2) << "rank " << r << ": a layer, not a copy";
    for (Index e = 0; e < facets.count(); ++e)
      if (part->owns_facet(facets, e)) {
        ++facet_owners[static_cast<size_t>(e)];
        EXPECT_TRUE(part->assembled[facets.left(e)] && part->assembled[facets.right(e)]) << "facet " << e;
      }
  }
  EXPECT_EQ(owned, mesh.element_count());
  for (Index e = 0; e < facets.count(); ++e) EXPECT_EQ(facet_owners[static_cast<size_t>(e)], 1) << "facet " << e;
  EXPECT_THROW(contiguous_mesh_part(mesh, 0, 2, nullptr), InvalidArgument);
  EXPECT_THROW(contiguous_mesh_part(mesh, 2, 2, [](double*, std::size_t) {}), InvalidArgument);
}

TEST(MeshPart, DualGraphIsTheInteriorFacetsBothWays) {
  const Mesh mesh = test::jittered_grid(7, 5);
  const InteriorFacets facets = interior_facets(mesh);
  const DualGraph graph = element_dual_graph(mesh);
  ASSERT_EQ(graph.vertices(), mesh.element_count());
  ASSERT_EQ(static_cast<Index>(graph.neighbours.size()), 2 * facets.count());
  std::set<std::pair<Index, Index>> from_facets, from_graph;
  for (Index e = 0; e < facets.count(); ++e) {
    from_facets.insert({facets.left(e), facets.right(e)});
    from_facets.insert({facets.right(e), facets.left(e)});
  }
  for (Index t = 0; t < graph.vertices(); ++t) {
    const auto begin = graph.neighbours.begin() + graph.offsets[static_cast<size_t>(t)];
    const auto end = graph.neighbours.begin() + graph.offsets[static_cast<size_t>(t) + 1];
    EXPECT_TRUE(std::is_sorted(begin, end)) << "element " << t;
    EXPECT_LE(end - begin, 3) << "a triangle has at most three neighbours";
    for (auto it = begin; it != end; ++it) from_graph.insert({t, *it});
  }
  EXPECT_EQ(from_graph, from_facets);
}

TEST(MeshPart, AnyOwnersGiveTheSameRuleAsContiguousBlocks) {
  const Mesh mesh = test::jittered_grid(12, 9);
  const auto none = [](double*, std::size_t) {};
  const Index T = mesh.element_count();
  std::vector<int> blocks(static_cast<size_t>(T));
  for (Index t = 0; t < T; ++t) blocks[static_cast<size_t>(t)] = t < (T + 1) / 2 ? 0 : 1;
  for (int r = 0; r < 2; ++r) {
    const MeshPart a = contiguous_mesh_part(mesh, r, 2, none), b = mesh_part_of_owners(mesh, r, 2, blocks, none);
    EXPECT_EQ(a.owner, b.owner);
    EXPECT_EQ(a.assembled, b.assembled);
    EXPECT_EQ(a.ghosts, b.ghosts);
  }
  // Interleaved owners (every other element): nearly every facet is cut, so the ghosts are many.
  std::vector<int> interleaved(static_cast<size_t>(T));
  for (Index t = 0; t < T; ++t) interleaved[static_cast<size_t>(t)] = static_cast<int>(t % 2);
  const MeshPart cut = mesh_part_of_owners(mesh, 0, 2, interleaved, none);
  EXPECT_GT(cut.ghosts, cut.owned / 2);
  EXPECT_THROW(mesh_part_of_owners(mesh, 0, 2, std::vector<int>(static_cast<size_t>(T), 0), none), InvalidArgument)
      << "rank 1 owns nothing";
  interleaved[3] = 2;
  EXPECT_THROW(mesh_part_of_owners(mesh, 0, 2, interleaved, none), InvalidArgument) << "owner out of range";
  EXPECT_THROW(mesh_part_of_owners(mesh, 0, 2, std::vector<int>(3, 0), none), InvalidArgument) << "wrong length";
}

TEST(MeshPart, SharesOfTheNormalMatrixAndOfTheEnergySumToTheWhole) {
  const Mesh mesh = test::jittered_grid(12, 9);
  const AsapEnergy asap(mesh);
  const PlanarArapEnergy arap(mesh);
  for (const Energy* energy : {static_cast<const Energy*>(&asap), static_cast<const Energy*>(&arap)})
    for (double beta : {0.0, 0.4}) {
      const SmoothingNorm whole_norm = norm_of(mesh, beta);
      const RowMatrix E = assemble_operator(*energy);
      const Eigen::MatrixXd whole = Eigen::MatrixXd(whole_norm.normal_matrix(E));
      const Eigen::MatrixXd r = Eigen::MatrixXd::Random(E.rows(), target_columns(*energy));
      Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(whole.rows(), whole.cols());
      double integral = 0, variation = 0;
      const int P = 3;
      for (int rank = 0; rank < P; ++rank) {
        const auto part = part_of(mesh, rank, P);
        const SmoothingNorm share = norm_of(mesh, beta, part);
        const RowMatrix E_r = assemble_operator(*energy, &part->assembled);
        EXPECT_LT(E_r.nonZeros(), E.nonZeros() / 2) << "rank " << rank << ": its rows only";
        sum += Eigen::MatrixXd(share.normal_matrix(E_r));
        integral += share.integral_part(r);
        variation += share.variation_part(r);
        EXPECT_EQ(share.site_weights(), nullptr) << "a share's site terms are not the energy's";
      }
      const double scale = whole.cwiseAbs().maxCoeff();
      EXPECT_LT((sum - whole).cwiseAbs().maxCoeff(), 1e-13 * scale) << "beta " << beta;
      EXPECT_NEAR(integral, whole_norm.integral_part(r), 1e-12 * std::abs(integral));
      EXPECT_NEAR(variation, whole_norm.variation_part(r), 1e-12 * std::abs(variation));
    }
}

TEST(MeshPart, TargetsOfAPartAreTheWholeTargetsAtItsSites) {
  const Mesh mesh = test::jittered_grid(10, 8);
  const PlanarArapEnergy arap(mesh);
  Eigen::MatrixXd state = mesh.vertices;
  state.col(0) *= 1.3;
  state.col(1) += 0.2 * mesh.vertices.col(0);
  const Eigen::MatrixXd whole = assemble_target(arap, state);
  const auto part = part_of(mesh, 1, 2);
  const Eigen::MatrixXd mine = assemble_target(arap, state, &part->assembled);
  const int n = arap.components();
  for (Index t = 0; t < mesh.element_count(); ++t) {
    const Eigen::MatrixXd expected =
        part->assembled[t] ? Eigen::MatrixXd(whole.middleRows(n * t, n)) : Eigen::MatrixXd::Zero(n, whole.cols());
    EXPECT_TRUE(mine.middleRows(n * t, n) == expected) << "element " << t;
  }
}

TEST(MeshPart, ASolverThatCannotAddTheSharesIsRefused) {
  const Mesh mesh = test::jittered_grid(6, 5);
  const AsapEnergy asap(mesh);
  const SmoothingNorm share = norm_of(mesh, 0.4, part_of(mesh, 0, 2));
  SolverOptions ldlt;
  ldlt.name = "ldlt";
  try {
    EnergyMinimizer minimizer(asap, share, VertexConstraints::hard({0, 1, 40}), ldlt);
    FAIL() << "a share solved as the whole system";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("cannot solve a system assembled in parts on 2 processes"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace sqe
