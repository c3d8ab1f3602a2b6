# sqe::render — PNG / SVG figures with Cairo (optional: SQE_WITH_RENDER).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
sqe_add_component(render src/render.cpp src/colour_scale.cpp src/figure_layout.cpp src/gltf.cpp)
target_link_libraries(sqe_render PUBLIC sqe::io PRIVATE PkgConfig::CAIRO)
