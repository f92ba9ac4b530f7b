#pragma once
// Runs the built `gaitlab` as a user does, in a fresh temporary folder per test: exit code,
// stdout, stderr; JSON output; the one-line exit-2 error every bad input must give.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "tests/gaitlab_binary.hpp"
#include "tests/temp_path.hpp"

namespace gaitlab::testing {

struct Outcome {
  int code = -1;
  std::string out, err;
};

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = gaitlab::testing::temp_path("cli");
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(path(name)) << text;
  }
  std::string read(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Runs `gaitlab <args>`, stdout captured, stderr through a file in the test's folder.
  Outcome run(const std::string& args) const {
    const std::string cmd = std::string(GAITLAB_BINARY) + " " + args + " 2>" + path("stderr.txt");
    Outcome r;
    FILE* pipe = ::popen(cmd.c_str(), "r");
    char buf[4096];
    std::size_t got;
    while ((got = std::fread(buf, 1, sizeof buf, pipe)) > 0) r.out.append(buf, got);
    const int status = ::pclose(pipe);
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.err = read("stderr.txt");
    return r;
  }
  nlohmann::json run_json(const std::string& args) const {
    const Outcome r = run(args + " --json");
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    if (r.code != 0) return nlohmann::json::object();
    return nlohmann::json::parse(r.out);
  }
  // Exit code 2 with a one-line message containing `what`.
  void expect_input_error(const std::string& args, const std::string& what) const {
    const Outcome r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_THAT(r.err, ::testing::HasSubstr(what)) << args;
  }

  std::filesystem::path dir_;
};

}  // namespace gaitlab::testing
