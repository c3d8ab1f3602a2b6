# sqe::mesh — the base types and errors, thread control, meshes (generators, refinement,
# validation), topology, boundary surfaces and handles. Depends on Eigen and oneTBB only.
sqe_add_component(mesh
  src/errors.cpp
  src/parallelism.cpp
  src/mesh.cpp
  src/mesh_generators.cpp
  src/mesh_refinement.cpp
  src/mesh_validation.cpp
  src/topology.cpp
  src/boundary_surface.cpp
  src/handles.cpp
  src/handle_paths.cpp
  src/mesh_part.cpp
  src/mesh_partition.cpp
  src/loadable_module.cpp)
target_link_libraries(sqe_mesh PUBLIC Eigen3::Eigen TBB::tbb PRIVATE ${CMAKE_DL_LIBS})
