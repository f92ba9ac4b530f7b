# A program of your own on gaitlab's library: configure it against an install prefix,
#   cmake --install <gaitlab build> --prefix P
#   cmake -S examples/cpp_problem -B build-example -DCMAKE_PREFIX_PATH=P && cmake --build build-example
#   build-example/cpp_problem [THREADS]
cmake_minimum_required(VERSION 3.20)
project(cpp_problem LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(gaitlab 0.1 REQUIRED)
add_executable(cpp_problem cpp_problem.cpp)
target_link_libraries(cpp_problem PRIVATE gaitlab::gaitlab)
