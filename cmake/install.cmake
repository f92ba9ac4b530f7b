# `cmake --install build --prefix P`: the CLI, the library with its headers and CMake package,
# and the data the binary reads (core/paths.hpp finds P/share/gaitlab from P/bin/gaitlab):
#   P/bin/gaitlab
#   P/lib/libgaitlab.a                      static: the binary and consumers carry no RPATH and
#                                           link the same objects the tests ran
#   P/include/gaitlab/<folder>/*.hpp        so `#include "core/problem.hpp"` works as in the tree
#   P/lib/cmake/gaitlab/                    find_package(gaitlab) -> gaitlab::gaitlab
#   P/share/gaitlab/robots/steve/...        URDF, gait presets, parameter spaces
#   P/share/gaitlab/data/reference/         the published figures `table`/`experiment` compare to
#   P/share/gaitlab/tools/plot_front.py     `table` plots with it
# The bin -> share layout is fixed: core/paths.cpp looks for ../share/gaitlab next to the binary.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(GAITLAB_INSTALL_DATADIR share/gaitlab)
set(GAITLAB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/gaitlab)

# Consumers link gaitlab::gaitlab, in the build tree too (python/, examples built in-tree).
set_target_properties(gaitlab_lib PROPERTIES OUTPUT_NAME gaitlab EXPORT_NAME gaitlab)
add_library(gaitlab::gaitlab ALIAS gaitlab_lib)

install(TARGETS gaitlab RUNTIME DESTINATION bin)
install(TARGETS gaitlab_lib EXPORT gaitlabTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(dir ${GAITLAB_DIRS})
  file(GLOB dir_headers CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.hpp)
  install(FILES ${dir_headers} DESTINATION include/gaitlab/${dir})
endforeach()

install(FILES ${CMAKE_SOURCE_DIR}/robots/steve/steve.urdf DESTINATION ${GAITLAB_INSTALL_DATADIR}/robots/steve)
install(DIRECTORY ${CMAKE_SOURCE_DIR}/robots/steve/gaits ${CMAKE_SOURCE_DIR}/robots/steve/spaces
        DESTINATION ${GAITLAB_INSTALL_DATADIR}/robots/steve FILES_MATCHING PATTERN "*.toml")
install(DIRECTORY ${CMAKE_SOURCE_DIR}/data/reference DESTINATION ${GAITLAB_INSTALL_DATADIR}/data)
install(PROGRAMS ${CMAKE_SOURCE_DIR}/tools/plot_front.py DESTINATION ${GAITLAB_INSTALL_DATADIR}/tools)

install(EXPORT gaitlabTargets NAMESPACE gaitlab:: DESTINATION ${GAITLAB_INSTALL_CMAKEDIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/gaitlabConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/gaitlabConfig.cmake
                              INSTALL_DESTINATION ${GAITLAB_INSTALL_CMAKEDIR}
                              PATH_VARS GAITLAB_INSTALL_DATADIR)
# 0.x: a minor version may change the headers, so only the same minor version is compatible.
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/gaitlabConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/gaitlabConfig.cmake
              ${CMAKE_BINARY_DIR}/cmake/gaitlabConfigVersion.cmake
        DESTINATION ${GAITLAB_INSTALL_CMAKEDIR})
