# sqe::operators — the Energy interface and its local operators, parallel assembly of E, the
# gradient operator, the norms (W_n per element and per vertex, stacked norms), the smoothed
# normal matrix, beta normalisation and the sparse products E^T W_n E. Depends on sqe::mesh.
sqe_add_component(operators
  src/assembly.cpp
  src/gradient_operator.cpp
  src/sparse_products.cpp
  src/smoothing_norm.cpp
  src/smoothed_normal_matrix.cpp
  src/piecewise_linear_norm.cpp
  src/stacked_norm.cpp)
target_link_libraries(sqe_operators PUBLIC sqe::mesh)
# The parallel bucket sort (bucket_sort.h) is shared with sqe::mesh's topology; internal to both.
target_include_directories(sqe_operators PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../mesh/src)
