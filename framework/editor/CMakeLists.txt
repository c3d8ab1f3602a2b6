# sqe::editor — what `sqe edit` runs: the editing session on problem objects (handle groups, undo,
# drag frames, settle) and its local web server with the page built in (cpp-httplib, three.js).
# Optional: without cpp-httplib or three.js (Debian libcpp-httplib-dev, libjs-three) there is no
# `sqe edit`, and the program says so.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB QUIET IMPORTED_TARGET cpp-httplib)  # Debian builds it as a library
find_file(SQE_THREE_JS three.min.js PATHS /usr/share/javascript/three/build /usr/share/javascript/three NO_DEFAULT_PATH)
find_file(SQE_ORBIT_CONTROLS_JS OrbitControls.js PATHS /usr/share/javascript/three/examples/js/controls NO_DEFAULT_PATH)
find_package(nlohmann_json 3 QUIET)
if(NOT HTTPLIB_FOUND OR NOT SQE_THREE_JS OR NOT SQE_ORBIT_CONTROLS_JS OR NOT nlohmann_json_FOUND)
  message(STATUS "sqe: no sqe edit (needs cpp-httplib, three.js and nlohmann-json: libcpp-httplib-dev libjs-three nlohmann-json3-dev)")
  return()
endif()
enable_language(ASM)
set(SQE_EDITOR_WEB ${CMAKE_CURRENT_SOURCE_DIR}/web)
configure_file(src/editor_assets.S.in ${CMAKE_CURRENT_BINARY_DIR}/editor_assets.S @ONLY)
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/editor_assets.S PROPERTIES OBJECT_DEPENDS
  "${SQE_EDITOR_WEB}/index.html;${SQE_EDITOR_WEB}/editor.js;${SQE_EDITOR_WEB}/editor.css;${SQE_THREE_JS};${SQE_ORBIT_CONTROLS_JS}")
find_package(Threads REQUIRED)
sqe_add_component(editor
  src/handle_groups.cpp
  src/editor_session.cpp
  src/editor_server.cpp
  src/editor_assets.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/editor_assets.S)
target_link_libraries(sqe_editor PUBLIC sqe::apps sqe::io PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
if(TARGET sqe::render)
  target_link_libraries(sqe_editor PRIVATE sqe::render)
  target_compile_definitions(sqe_editor PRIVATE SQE_EDITOR_WITH_RENDER)
endif()
set(SQE_WITH_EDITOR ON PARENT_SCOPE)
