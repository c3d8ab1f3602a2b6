# sqe_add_component(NAME SOURCES...): the library sqe_NAME (shared or static as BUILD_SHARED_LIBS
# says), exported as sqe::NAME in its own export set (so a consumer can find_package(sqe
# COMPONENTS NAME) without the other parts), with the part's include/ folder as its public
# include directory.
#
# Install components: the shared library in "runtime", its namelink, a static library, the headers
# and the CMake files in "dev" (the Debian packages sqe and sqe-dev, cmake/packaging.cmake).
# _sqe_library_settings(TARGET): what every sqe library file has, a part's or a module's.
function(_sqe_library_settings target)
  # VERSION names the file, SOVERSION the ABI: before 1.0 every minor version may break it
  # (sqeConfigVersion.cmake accepts the same minor version only).
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  # An installed part finds the parts it links in its own folder (the library folder, or the
  # Python package that carries them): a part another part links privately (the petsc backend)
  # is not among the module's or the program's own dependencies.
  set_property(TARGET ${target} PROPERTY INSTALL_RPATH "$ORIGIN" ${CMAKE_INSTALL_RPATH})
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # A shared part must name every part it uses (the dependencies point one way): an undefined
  # symbol fails its link instead of its consumers'. Not with clang's sanitizers, whose runtime
  # only the executables link.
  if(BUILD_SHARED_LIBS AND NOT (CMAKE_CXX_COMPILER_ID MATCHES "Clang" AND CMAKE_CXX_FLAGS MATCHES "sanitize"))
    target_link_options(${target} PRIVATE LINKER:--no-undefined)
  endif()
  # Only the libraries whose symbols the part uses are recorded: Ceres's CMake package adds the
  # BLAS it was built with (ATLAS's libf77blas and libatlas) to CHOLMOD's target, and a part that
  # recorded them would bind CHOLMOD's BLAS calls to ATLAS whatever libblas.so.3 the system's
  # alternatives choose (and make the package depend on ATLAS).
  if(BUILD_SHARED_LIBS)
    target_link_options(${target} PRIVATE LINKER:--as-needed)
  endif()
endfunction()

# sqe_add_module(TARGET SOURCES...): a shared library that another sqe library or the program
# loads with dlopen (not linked, not exported, no headers): the settings of a part, installed in
# "runtime" without a namelink.
function(sqe_add_module target)
  add_library(${target} SHARED ${ARGN})
  _sqe_library_settings(${target})
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_SKIP)
endfunction()

function(sqe_add_component name)
  add_library(sqe_${name} ${ARGN})
  add_library(sqe::${name} ALIAS sqe_${name})
  set_target_properties(sqe_${name} PROPERTIES EXPORT_NAME ${name})
  _sqe_library_settings(sqe_${name})
  target_include_directories(sqe_${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(sqe_${name} PUBLIC cxx_std_17)
  install(TARGETS sqe_${name} EXPORT sqe-${name}-targets
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT runtime NAMELINK_COMPONENT dev
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
  install(EXPORT sqe-${name}-targets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe COMPONENT dev)
endfunction()

# sqe_linked_components(TARGET OUT): the sqe_* library targets TARGET links, directly or through
# other targets, in OUT (each once).
function(sqe_linked_components target out)
  set(seen "")
  set(pending ${target})
  while(pending)
    list(POP_FRONT pending current)
    get_target_property(aliased ${current} ALIASED_TARGET)
    if(aliased)
      set(current ${aliased})
    endif()
    if(current IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${current})
    foreach(property LINK_LIBRARIES INTERFACE_LINK_LIBRARIES)
      get_target_property(linked ${current} ${property})
      foreach(item IN LISTS linked)
        # $<LINK_ONLY:x> of a static library's private dependencies
        string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" item "${item}")
        if(TARGET ${item})
          list(APPEND pending ${item})
        endif()
      endforeach()
    endforeach()
  endwhile()
  set(found "")
  foreach(t IN LISTS seen)
    get_target_property(type ${t} TYPE)
    if(t MATCHES "^sqe_" AND type MATCHES "^(SHARED|STATIC)_LIBRARY$")
      list(APPEND found ${t})
    endif()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# sqe_add_interface_component(NAME PARTS...): the interface target sqe_NAME, exported as sqe::NAME
# in its own export set, linking the parts PARTS (sqe::...) and with the folder's include/ (its
# header <sqe/NAME.h>) as its include directory.
function(sqe_add_interface_component name)
  add_library(sqe_${name} INTERFACE)
  add_library(sqe::${name} ALIAS sqe_${name})
  set_target_properties(sqe_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(sqe_${name} INTERFACE
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sqe_${name} INTERFACE ${ARGN})
  install(TARGETS sqe_${name} EXPORT sqe-${name}-targets)
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT sqe-${name}-targets NAMESPACE sqe:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sqe)
endfunction()
