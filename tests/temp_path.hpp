#pragma once
// Temp paths for tests. ctest runs every test case as its own process, two at a time, so a
// fixed name under /tmp would be shared by concurrent tests: each path here lives in a folder
// named after the process and the running test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace gaitlab::testing {

inline std::filesystem::path temp_path(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test =
      info ? std::string(info->test_suite_name()) + "." + info->name() : std::string("global");
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gaitlab_" + std::to_string(::getpid()) + "_" + test);
  std::filesystem::create_directories(dir);
  return dir / name;
}

}  // namespace gaitlab::testing
