cmake_minimum_required(VERSION 3.20)
project(gaitlab VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

option(GAITLAB_WERROR "Treat warnings as errors" OFF)
option(GAITLAB_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(GAITLAB_FUZZ "Build only the libFuzzer targets (tests/fuzz; clang, ASan, UBSan)" OFF)
option(GAITLAB_MPI "MPI ranks behind the Evaluator when MPI is found (core/mpi.hpp)" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
if(GAITLAB_WERROR)
  add_compile_options(-Werror)
endif()
if(GAITLAB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(NLopt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# Optional: without it core/mpi.cpp compiles to one rank and `gaitlab optimise --help` says so.
if(GAITLAB_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
# Debian's Bullet in double precision: foot positions must agree with FK to 1e-6 m.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

# The source root reaches one translation unit (core/paths.cpp) through a generated header, so
# no other object depends on where the tree lives.
configure_file(${CMAKE_SOURCE_DIR}/core/gaitlab_config.hpp.in ${CMAKE_BINARY_DIR}/generated/gaitlab_config.hpp
               @ONLY)
# A fuzz build is its own build directory (tools/fuzz.sh uses build-fuzz): instrumented parser
# sources and the fuzz targets, nothing else.
if(GAITLAB_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "GAITLAB_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_subdirectory(tests/fuzz)
  return()
endif()

# One library holds the research code; each folder is one concept.
set(GAITLAB_DIRS core analysis robots/steve objectives optimisers benchmarks driver studies)
set(GAITLAB_SOURCES)
foreach(dir ${GAITLAB_DIRS})
  file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/${dir}/*.cpp)
  list(APPEND GAITLAB_SOURCES ${dir_sources})
endforeach()
add_library(gaitlab_lib STATIC ${GAITLAB_SOURCES})
# Installed, the headers keep the tree's layout under include/gaitlab (cmake/install.cmake).
target_include_directories(gaitlab_lib PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}>
                           $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated> $<INSTALL_INTERFACE:include/gaitlab>)
# System headers: third-party warnings must not fail our -Werror build (a consumer gets them from
# the PkgConfig:: targets).
target_include_directories(gaitlab_lib SYSTEM PUBLIC "$<BUILD_INTERFACE:${BULLET_INCLUDE_DIRS};${URDFDOM_INCLUDE_DIRS}>")
target_compile_definitions(gaitlab_lib PUBLIC BT_USE_DOUBLE_PRECISION)
target_link_libraries(gaitlab_lib PUBLIC Eigen3::Eigen Ceres::ceres NLopt::nlopt nlohmann_json::nlohmann_json
                      PkgConfig::BULLET PkgConfig::URDFDOM PkgConfig::TOMLPP Threads::Threads)
# MuJoCo 2.2.2 (Debian: libmujoco-dev), optional: without it `--engine mujoco` says how to install
# it. Found by path: Debian's mujocoConfig.cmake names libqhull_r headers that it does not
# install. Only core/physics_mujoco.cpp sees mujoco.h.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY NAMES mujoco)
if(MUJOCO_INCLUDE_DIR AND MUJOCO_LIBRARY)
  set_source_files_properties(${CMAKE_SOURCE_DIR}/core/physics_mujoco.cpp PROPERTIES
    COMPILE_DEFINITIONS "GAITLAB_HAVE_MUJOCO=1")
  if(NOT MUJOCO_INCLUDE_DIR STREQUAL "/usr/include")
    set_property(SOURCE ${CMAKE_SOURCE_DIR}/core/physics_mujoco.cpp APPEND PROPERTY
      COMPILE_OPTIONS "-isystem;${MUJOCO_INCLUDE_DIR}")
  endif()
  target_link_libraries(gaitlab_lib PUBLIC $<LINK_ONLY:${MUJOCO_LIBRARY}>)
  message(STATUS "MuJoCo found: ${MUJOCO_LIBRARY} (--engine mujoco)")
else()
  message(STATUS "MuJoCo not found: Bullet only (apt-get install libmujoco-dev for --engine mujoco)")
endif()
# Only core/mpi.cpp sees mpi.h (C API only), so nothing else recompiles against it.
if(MPI_CXX_FOUND)
  set(mpi_includes)
  foreach(dir ${MPI_CXX_INCLUDE_DIRS})
    list(APPEND mpi_includes "-isystem" "${dir}")
  endforeach()
  set_source_files_properties(${CMAKE_SOURCE_DIR}/core/mpi.cpp PROPERTIES
    COMPILE_DEFINITIONS "GAITLAB_HAVE_MPI=1;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1"
    COMPILE_OPTIONS "${mpi_includes}")
  target_link_libraries(gaitlab_lib PUBLIC $<LINK_ONLY:MPI::MPI_CXX>)
  message(STATUS "MPI ${MPI_CXX_VERSION} found: gaitlab runs under mpirun/srun (${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "MPI not found (or GAITLAB_MPI=OFF): one rank, threads only")
endif()

file(GLOB APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/apps/*.cpp)
add_executable(gaitlab ${APP_SOURCES})
target_link_libraries(gaitlab PRIVATE gaitlab_lib CLI11::CLI11)
# `gaitlab --version`; only the CLI objects see it.
target_compile_definitions(gaitlab PRIVATE GAITLAB_VERSION="${PROJECT_VERSION}")

# `cmake --install`: the binary, the library and its CMake package, the data (cmake/install.cmake).
include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)

# Microbenchmarks print figures; they are never timed tests.
find_package(benchmark QUIET)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/perf/*_bench.cpp)
if(benchmark_FOUND AND BENCH_SOURCES)
  add_executable(gaitlab_bench ${BENCH_SOURCES})
  target_link_libraries(gaitlab_bench PRIVATE gaitlab_lib benchmark::benchmark_main)
endif()

# gaitlab NSGA-II against pagmo's nsga2 (results/pagmo_nsga2/); only when pagmo is installed
# (Debian: libpagmo-dev). Nothing else needs pagmo.
find_package(Pagmo QUIET)
if(Pagmo_FOUND)
  add_executable(gaitlab_pagmo_compare ${CMAKE_SOURCE_DIR}/perf/pagmo_compare.cpp)
  target_link_libraries(gaitlab_pagmo_compare PRIVATE gaitlab_lib Pagmo::pagmo CLI11::CLI11)
  message(STATUS "pagmo ${Pagmo_VERSION} found: building gaitlab_pagmo_compare")
endif()

enable_testing()
add_subdirectory(tests)
add_subdirectory(python)
