# Each example is one program: example_<name> from <file>.cpp.
set(SQE_EXAMPLES
  custom_energy:custom_energy
  custom_energy_akap:custom_energy_akap
  custom_backend:custom_backend
  giraffe_asap:giraffe_asap
  fig1:fig1_planar_deformation
  fig2:fig2_surface_deformation
  fig3:fig3_akap_flow
  fig4:fig4_parametrization
  fig5:fig5_tikhonov
  fig7:fig7_tessellations
  readme:consumer/readme
  harmonic_core:consumer/harmonic_core)
foreach(entry IN LISTS SQE_EXAMPLES)
  string(REPLACE ":" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 file)
  add_executable(example_${name} ${file}.cpp)
  target_link_libraries(example_${name} PRIVATE sqe::sqe)
endforeach()

# A program of its own that registers an energy and runs the sqe command line with it.
if(TARGET sqe::cli)
  add_executable(example_custom_energy_cli custom_energy_cli.cpp)
  target_link_libraries(example_custom_energy_cli PRIVATE sqe::cli)
endif()
