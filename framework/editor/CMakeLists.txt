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
  src/editor_server.cpp)
target_link_libraries(sqe_editor PUBLIC sqe::apps sqe::io PRIVATE Threads::Threads)
sqe_add_version(sqe_editor)
# The web server (cpp-httplib with OpenSSL and brotli, the page's files): in a shared build a
# module beside libsqe_editor, loaded when the first server is made (src/editor_server.cpp), so
# that a process that does not serve the page does not load them; linked in a static build.
set(http_sources src/editor_http_server.cpp src/editor_assets.cpp ${CMAKE_CURRENT_BINARY_DIR}/editor_assets.S)
if(BUILD_SHARED_LIBS)
  sqe_add_module(sqe_editor_http ${http_sources})
  target_link_libraries(sqe_editor_http PRIVATE sqe_editor PkgConfig::HTTPLIB nlohmann_json::nlohmann_json Threads::Threads)
  target_compile_definitions(sqe_editor_http PRIVATE SQE_EDITOR_HTTP_MODULE)
  sqe_add_version(sqe_editor_http)
  set_target_properties(sqe_editor_http PROPERTIES LIBRARY_OUTPUT_DIRECTORY "$<TARGET_FILE_DIR:sqe_editor>")
  target_compile_definitions(sqe_editor PRIVATE "SQE_EDITOR_HTTP_MODULE_FILE=\"$<TARGET_SONAME_FILE_NAME:sqe_editor_http>\"")
  target_link_libraries(sqe_editor PRIVATE ${CMAKE_DL_LIBS})
  set(http_target sqe_editor_http)
else()
  target_sources(sqe_editor PRIVATE ${http_sources})
  target_link_libraries(sqe_editor PRIVATE PkgConfig::HTTPLIB nlohmann_json::nlohmann_json)
  set(http_target sqe_editor)
endif()
if(TARGET sqe::render)
  target_link_libraries(${http_target} PRIVATE sqe::render)
  target_compile_definitions(${http_target} PRIVATE SQE_EDITOR_WITH_RENDER)
endif()
set(SQE_WITH_EDITOR ON PARENT_SCOPE)
