find_package(GTest REQUIRED)
include(GoogleTest)
# The CLI binary's path reaches the tests through one generated header (tests/gaitlab_binary.hpp
# includes it), not a definition on every test object.
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/generated/gaitlab_binary_path.hpp
     CONTENT "#pragma once\n#define GAITLAB_BINARY \"$<TARGET_FILE:gaitlab>\"\n")
# mpirun for tests/core/mpi_test.cpp (empty without MPI: those tests skip). OpenMPI refuses to
# run as root (CI, these machines) unless told; tests_core's tests are told, the user is not.
set(mpiexec "")
if(MPI_CXX_FOUND)
  set(mpiexec "${MPIEXEC_EXECUTABLE}")
endif()
file(GENERATE OUTPUT ${CMAKE_BINARY_DIR}/generated/mpiexec_path.hpp
     CONTENT "#pragma once\n#define GAITLAB_MPIEXEC \"${mpiexec}\"\n")
# One test binary per folder; tests/<folder>/<name>_test.cpp mirrors <folder>/<name>.cpp.
foreach(dir core analysis robots objectives optimisers benchmarks driver studies apps)
  file(GLOB test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*_test.cpp)
  list(FILTER test_sources EXCLUDE REGEX ".*/core/mpi_test\\.cpp$")  # tests_mpi, below
  if(test_sources)
    set(target tests_${dir})
    add_executable(${target} ${test_sources})
    target_link_libraries(${target} PRIVATE gaitlab_lib GTest::gtest_main GTest::gmock)
    add_dependencies(${target} gaitlab)
    gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_BINARY_DIR} DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 900)
  endif()
endforeach()

# tests/core/mpi_test.cpp as its own binary: its tests need OpenMPI's allow-as-root variables
# (a list, which gtest_discover_tests's PROPERTIES cannot pass), so each is added by name.
add_executable(tests_mpi ${CMAKE_CURRENT_SOURCE_DIR}/core/mpi_test.cpp)
target_link_libraries(tests_mpi PRIVATE gaitlab_lib GTest::gtest_main)
add_dependencies(tests_mpi gaitlab)
foreach(t MpiWire.EvaluationRoundTripsBitExact MpiWire.TruncatedMessageThrows
          MpiRanks.WorkerRolloutThatThrowsIsInfeasibleWithItsReason
          MpiCli.Zdt1ByteIdenticalOnTwoAndThreeRanks
          MpiCli.GaitByteIdenticalOnTwoAndThreeRanksAndAnyThreads
          MpiCli.KillNineOfAWorkerThenResumeOnThreeRanks
          MpiCli.KillNineOfRankZeroThenResumeOnTwoRanks
          MpiCli.InputErrorExitsTwoUnderMpirunWithoutHanging
          MpiCli.ExperimentRunsWholeRunsOnTheWorkersWithTheThreadsOnlyFiles
          MpiCli.ExperimentRunRefusedOnAWorkerIsAnExitTwo
          MpiCli.TableJobsRunOnTheWorkersAndGiveTheThreadsOnlyTable
          MpiNone.StartedAsSeveralRanksWithoutMpiExitsTwoAndWritesNothing)
  add_test(NAME ${t} COMMAND tests_mpi --gtest_filter=${t} WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
  set_tests_properties(${t} PROPERTIES TIMEOUT 300 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                       ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()

# Script tests: tests/tools/test_*.py, run with Debian's /usr/bin/python3, the interpreter
# tools/setup.sh gives matplotlib and numpy (a pyenv or venv python3 first on PATH may have
# neither, and plot_front.py no longer re-runs itself under another interpreter).
set(GAITLAB_TEST_PYTHON /usr/bin/python3 CACHE FILEPATH
    "Python with matplotlib and numpy for tests/tools/test_*.py")
file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/test_*.py)
foreach(py ${py_tests})
  get_filename_component(py_name ${py} NAME_WE)
  add_test(NAME tools.${py_name} COMMAND ${GAITLAB_TEST_PYTHON} ${py})
  set_tests_properties(tools.${py_name} PROPERTIES ENVIRONMENT
                       "GAITLAB_SOURCE_DIR=${CMAKE_SOURCE_DIR};GAITLAB_BINARY=$<TARGET_FILE:gaitlab>"
                       TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()

# Install tests (tests/install/test_install.py): `cmake --install` into a prefix under the build
# folder, the prefix moved and its binary run (walk, optimise, GAITLAB_DATA), and
# examples/cpp_problem built against it with find_package(gaitlab). One ctest test per class.
foreach(case RelocatedInstall Consumer)
  add_test(NAME install.${case} COMMAND ${GAITLAB_TEST_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.py
                                        ${case})
  set_tests_properties(install.${case} PROPERTIES TIMEOUT 600 ENVIRONMENT
    "GAITLAB_SOURCE_DIR=${CMAKE_SOURCE_DIR};GAITLAB_BUILD_DIR=${CMAKE_BINARY_DIR};GAITLAB_BINARY=$<TARGET_FILE:gaitlab>;CMAKE_COMMAND=${CMAKE_COMMAND};CXX=${CMAKE_CXX_COMPILER};GAITLAB_CXX_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}")
endforeach()
# Seven headless-Chromium runs with software GL: about 2 min on the shared 2-core VM.
if(TEST tools.test_replay_browser)
  set_tests_properties(tools.test_replay_browser PROPERTIES TIMEOUT 900)
endif()
