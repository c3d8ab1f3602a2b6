# sqe::render — PNG / SVG figures with Cairo (optional: SQE_WITH_RENDER).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
sqe_add_component(render src/render.cpp src/colour_scale.cpp src/gltf.cpp)
target_link_libraries(sqe_render PUBLIC sqe::io)
sqe_add_version(sqe_render)
# The drawing (Cairo): in a shared build a module beside libsqe_render, loaded on the first figure
# (src/figure_drawing.h), so that a process that draws nothing does not load Cairo; linked in a
# static build.
set(drawing_sources src/cairo_figure.cpp src/figure_layout.cpp)
if(BUILD_SHARED_LIBS)
  sqe_add_module(sqe_render_cairo ${drawing_sources})
  target_link_libraries(sqe_render_cairo PRIVATE sqe_render PkgConfig::CAIRO)
  target_compile_definitions(sqe_render_cairo PRIVATE SQE_RENDER_CAIRO_MODULE)
  sqe_add_version(sqe_render_cairo)
  set_target_properties(sqe_render_cairo PROPERTIES LIBRARY_OUTPUT_DIRECTORY "$<TARGET_FILE_DIR:sqe_render>")
  target_compile_definitions(sqe_render PRIVATE "SQE_RENDER_CAIRO_MODULE_FILE=\"$<TARGET_SONAME_FILE_NAME:sqe_render_cairo>\"")
  target_link_libraries(sqe_render PRIVATE ${CMAKE_DL_LIBS})
else()
  target_sources(sqe_render PRIVATE ${drawing_sources})
  target_link_libraries(sqe_render PRIVATE PkgConfig::CAIRO)
endif()
