// gaitlab optimise's help comes from the registry: every optimiser is listed as
// optimiser_list_text() lists it, and each option names the optimisers that take it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "optimisers/registry.hpp"
#include "tests/cli_fixture.hpp"

namespace gaitlab {
namespace {

class CmdOptimise : public testing::CliTest {};

TEST_F(CmdOptimise, HelpListsTheRegistry) {
  const auto h = run("optimise --help");
  ASSERT_EQ(h.code, 0) << h.err;
  // CLI11 wraps long help lines: compare with whitespace runs as one space.
  auto squeeze = [](const std::string& s) {
    std::string out;
    for (char c : s)
      if (!(c == ' ' || c == '\n') || (out.empty() || out.back() != ' '))
        out += (c == '\n' ? ' ' : c);
    return out;
  };
  EXPECT_THAT(squeeze(h.out), ::testing::HasSubstr(optimiser_list_text()));
  EXPECT_THAT(squeeze(h.out),
              ::testing::HasSubstr("Population size of " + optimisers_taking("population")));
  const auto e = run("experiment --help");
  EXPECT_THAT(squeeze(e.out), ::testing::HasSubstr(optimiser_list_text()));
}

}  // namespace
}  // namespace gaitlab
