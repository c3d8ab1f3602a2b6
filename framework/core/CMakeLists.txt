# sqe::core — mesh geometry, the operator framework and the solve stack together, with the
# header <sqe/core.h>: an interface target linking sqe::mesh, sqe::operators and sqe::solve, so
# that a consumer of core (and find_package(sqe COMPONENTS core)) gets all three.
sqe_add_interface_component(core sqe::mesh sqe::operators sqe::solve)
