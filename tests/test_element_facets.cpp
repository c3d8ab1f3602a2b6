// The facets around each element (element_facets, behind the smoothed normal matrix) and the
// interior facets they are built from: the same for any thread count, sorted.
#include "sqe/mesh_generators.h"
#include "sqe/parallelism.h"
#include "sqe/smoothed_normal_matrix.h"
#include "sqe/topology.h"
#include "test_support.h"

namespace sqe {
namespace {

TEST(Topology, InteriorFacetsAndElementFacetsDoNotDependOnTheThreads) {
  // Bucketed and scattered with atomic slots in parallel: the sorted result must be the same.
  for (const Mesh& mesh : {planar_grid(200, 150, 1.0, 1.0), tet_box(12, 10, 8, 1.0, 1.0, 1.0)}) {
    const InteriorFacets all = interior_facets(mesh);
    const ElementFacets around = element_facets(all, mesh.element_count());
    const ThreadLimit one(1);
    const InteriorFacets serial = interior_facets(mesh);
    EXPECT_EQ(serial.vertices, all.vertices);
    EXPECT_EQ(serial.left, all.left);
    EXPECT_EQ(serial.right, all.right);
    const ElementFacets serial_around = element_facets(serial, mesh.element_count());
    EXPECT_EQ(serial_around.outer, around.outer);
    EXPECT_EQ(serial_around.facet, around.facet);
    // Facets sorted by their sorted vertices; every element lists its facets in increasing order.
    for (Index t = 0; t < mesh.element_count(); ++t)
      for (int q = around.outer[t] + 1; q < around.outer[t + 1]; ++q) EXPECT_LT(around.facet[q - 1], around.facet[q]);
  }
}

}  // namespace
}  // namespace sqe
