# sqe::apps — the pipelines the program runs (planar, surface and volume deformation, parametrisation),
# their initial guesses and quality metrics.
sqe_add_component(apps
  src/beta_search.cpp
  src/deformation_metrics.cpp
  src/continuous_deformation.cpp
  src/planar_deformation.cpp
  src/planar_edit_session.cpp
  src/surface_deformation.cpp
  src/volume_deformation.cpp
  src/volume_metrics.cpp
  src/parametrization.cpp
  src/slim_parametrization.cpp
  src/per_vertex_deformation.cpp
  src/registered_energy.cpp)
target_link_libraries(sqe_apps PUBLIC sqe::energies sqe::backends sqe::core)
