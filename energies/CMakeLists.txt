# sqe::energies — one energy per file pair: ASAP / LARAP, Poisson, planar ARAP, Tikhonov
# baselines, surface ARAP, volumetric ARAP / ASAP, LSCM, ARAP parametrisation,
# Laplacian editing (per vertex), spokes-and-rims surface ARAP, Tutte maps, symmetric Dirichlet
# and its SLIM proxy.
sqe_add_component(energies
  src/akap.cpp
  src/builtin_energies.cpp
  src/deformation_gradient.cpp
  src/linear_planar_deformation.cpp
  src/gradient_field.cpp
  src/planar_arap.cpp
  src/rotation_fit.cpp
  src/quaternion_rotation_fit.cpp
  src/tikhonov.cpp
  src/surface_geometry.cpp
  src/surface_arap.cpp
  src/volume_arap.cpp
  src/lscm.cpp
  src/arap_parametrization.cpp
  src/laplacian_editing.cpp
  src/spokes_rims_arap.cpp
  src/symmetric_dirichlet.cpp
  src/tutte.cpp
  src/uneven_edge_couplings.cpp)
target_link_libraries(sqe_energies PUBLIC sqe::solve)
# One lane or four of the batched rotation fit: the same bits only if no a * b + c is fused.
set_source_files_properties(src/quaternion_rotation_fit.cpp PROPERTIES COMPILE_OPTIONS
                            "$<$<CXX_COMPILER_ID:GNU,Clang,AppleClang>:-ffp-contract=off>")
