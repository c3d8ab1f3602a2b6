# The framework's parts, each its own target; dependencies point one way:
#   mesh <- operators <- solve <- backends, energies <- apps;
#   mesh <- io <- render;  solve, energies <- references (with Ceres);
#   sqe::core = mesh + operators + solve (an interface target);
#   sqe::sqe = all of them but references.
# tests/tools/check_part_includes.py (ctest part_includes) checks that no header or source of a
# part includes a header of a part it does not depend on.
add_subdirectory(mesh)
add_subdirectory(operators)
add_subdirectory(solve)
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(apps)
# Nonlinear references (Ceres Solver): not part of the umbrella sqe::sqe, so that consumers of it
# need no Ceres; link sqe::references explicitly.
if(Ceres_FOUND)
  add_subdirectory(references)
endif()
if(SQE_WITH_RENDER)
  add_subdirectory(render)
endif()
# The editor of `sqe edit` (optional: it needs cpp-httplib and three.js).
add_subdirectory(editor)
set(SQE_WITH_EDITOR ${SQE_WITH_EDITOR} PARENT_SCOPE)

# The umbrella target and its header <sqe/sqe.h>.
sqe_add_interface_component(sqe sqe::core sqe::io sqe::backends sqe::energies sqe::apps)
if(SQE_WITH_RENDER)
  target_link_libraries(sqe_sqe INTERFACE sqe::render)
  if(TARGET sqe_render_cairo)
    add_dependencies(sqe_sqe sqe_render_cairo)  # loaded by sqe::render, not linked
  endif()
endif()
