# libFuzzer targets, one per parser (GAITLAB_FUZZ=ON, clang only; tools/fuzz.sh drives them).
# Only the sources the parsers need are compiled, with coverage and sanitizers; toml++ is used
# header-only here so its parser is instrumented too (the packaged shared library is not).
set(GAITLAB_FUZZ_FLAGS -fsanitize=address,undefined -fno-sanitize-recover=all
                       -fno-omit-frame-pointer -g -O1 -D_GLIBCXX_ASSERTIONS)
add_library(gaitlab_fuzz_lib STATIC
            ${CMAKE_SOURCE_DIR}/core/csv.cpp ${CMAKE_SOURCE_DIR}/core/param_space.cpp
            ${CMAKE_SOURCE_DIR}/core/problem.cpp ${CMAKE_SOURCE_DIR}/core/paths.cpp ${CMAKE_SOURCE_DIR}/core/toml_guard.cpp
            ${CMAKE_SOURCE_DIR}/robots/steve/walk.cpp ${CMAKE_SOURCE_DIR}/robots/steve/replay_page.cpp
            ${CMAKE_SOURCE_DIR}/driver/run_files.cpp ${CMAKE_SOURCE_DIR}/core/pareto.cpp
            # walk.cpp's gait presets need STEVE's model, hence the kinematics chain
            ${CMAKE_SOURCE_DIR}/robots/steve/leg.cpp ${CMAKE_SOURCE_DIR}/robots/steve/steve_model.cpp
            ${CMAKE_SOURCE_DIR}/core/kinematics.cpp ${CMAKE_SOURCE_DIR}/core/urdf_model.cpp)
target_compile_options(gaitlab_fuzz_lib PUBLIC ${GAITLAB_FUZZ_FLAGS} -fsanitize=fuzzer-no-link)
target_compile_definitions(gaitlab_fuzz_lib PUBLIC BT_USE_DOUBLE_PRECISION TOML_HEADER_ONLY=1)
target_include_directories(gaitlab_fuzz_lib PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_include_directories(gaitlab_fuzz_lib SYSTEM PUBLIC ${URDFDOM_INCLUDE_DIRS})
target_link_libraries(gaitlab_fuzz_lib PUBLIC Eigen3::Eigen Ceres::ceres PkgConfig::URDFDOM)

set(GAITLAB_FUZZ_TARGETS csv_fuzz space_fuzz params_fuzz checkpoint_fuzz replay_fuzz names_fuzz)
foreach(target ${GAITLAB_FUZZ_TARGETS})
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gaitlab_fuzz_lib)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
add_custom_target(fuzz_targets DEPENDS ${GAITLAB_FUZZ_TARGETS})
