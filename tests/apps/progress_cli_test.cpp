// Progress of the long commands as the user sees it (core/progress.hpp): one line per step when
// stderr is a file, one updating line on a terminal (a pseudo-terminal from util-linux's
// `script`), progress inside an experiment's runs, --quiet on every long command, and the last
// line's ETA when NLopt stops before its budget.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>
#include <vector>

#include "tests/cli_fixture.hpp"

namespace gaitlab {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using testing::Outcome;
class ProgressCli : public testing::CliTest {};

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Before the fix the last line read "... ETA 123.7 s": NLopt's own tolerance ended the run at
// 450 of 100,000 evaluations, and the ETA still counted down to the budget.
TEST_F(ProgressCli, NloptStoppedByItsOwnRuleEndsWithEtaZero) {
  const Outcome r =
      run("optimise --optimiser nlopt:LN_BOBYQA --problem zdt1 --weights 1,1 "
          "--evaluations 100000 --out " +
          path("run"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("stopped by the optimiser's own stopping rule"));
  const auto lines = lines_of(r.err);
  ASSERT_GE(lines.size(), 2u) << r.err;
  EXPECT_THAT(lines.back(), HasSubstr("ETA 0.0 s")) << r.err;
  EXPECT_THAT(lines.front(), Not(HasSubstr("ETA 0.0 s")));  // a real projection before
  EXPECT_EQ(r.err.find('\r'), std::string::npos);           // a file gets plain lines
}

TEST_F(ProgressCli, QuietOnEveryLongCommand) {
  Outcome r =
      run("optimise --optimiser nsga2 --problem zdt1 --generations 3 --quiet --out " + path("run"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  EXPECT_THAT(r.out, HasSubstr("done:"));
  r =
      run("experiment --problems zdt1 --optimisers nsga2 --seeds 1 --generations 3 --quiet "
          "--out " +
          path("exp"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  // table and bench take minutes: their --quiet is checked in --help (one flag name).
  for (const char* cmd : {"optimise", "experiment", "table", "bench"}) {
    const Outcome h = run(std::string(cmd) + " --help");
    EXPECT_THAT(h.out, HasSubstr("--quiet")) << cmd;
  }
}

TEST_F(ProgressCli, ExperimentShowsProgressInsideEachRun) {
  const Outcome r =
      run("experiment --problems zdt1 --optimisers nsga2 --seeds 2 "
          "--generations 5 --threads 1 --out " +
          path("exp"));
  ASSERT_EQ(r.code, 0) << r.err;
  // Lines mode prints a run's first in-run line at once (later ones at most every 10 s).
  EXPECT_THAT(r.err, HasSubstr("run 0/2  evaluations 100  in zdt1 nsga2 seed 1: generation 0/5"));
  // Evaluations are the experiment's so far (core/progress.hpp: in total), not the last run's.
  EXPECT_THAT(r.err, HasSubstr("run 1/2  evaluations 600  zdt1 nsga2 seed 1"));
  EXPECT_THAT(r.err, HasSubstr("run 2/2  evaluations 1200  zdt1 nsga2 seed 2"));
  // On 2 threads the two runs go side by side and either may end last.
  const Outcome both =
      run("experiment --problems zdt1 --optimisers nsga2 --seeds 2 "
          "--generations 5 --threads 2 --out " +
          path("exp2"));
  ASSERT_EQ(both.code, 0) << both.err;
  EXPECT_THAT(both.err, HasSubstr("run 1/2  evaluations 600  zdt1 nsga2 seed "));
  EXPECT_THAT(both.err, HasSubstr("run 2/2  evaluations 1200  zdt1 nsga2 seed "));
}

TEST_F(ProgressCli, TerminalGetsOneUpdatingLine) {
  if (std::system("script --version >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "util-linux 'script' is not installed: no pseudo-terminal to test on";
  // script gives the command a terminal and copies what it wrote into the typescript file.
  const std::string inner = std::string(GAITLAB_BINARY) +
                            " experiment --problems zdt1 --optimisers nsga2 --seeds 2 "
                            "--generations 5 --out " +
                            path("exp") + " >/dev/null";
  const std::string cmd =
      "script -qec \"" + inner + "\" " + path("typescript") + " >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::string t = read("typescript");
  // Every in-run generation redraws the line (5 generations + the initial one, twice), and the
  // line is ended once, by the last run's report.
  const auto redraws = std::count(t.begin(), t.end(), '\r');
  EXPECT_GE(redraws, 12) << t;
  EXPECT_THAT(t, HasSubstr("in zdt1 nsga2 seed 2: generation 5/5"));
  EXPECT_THAT(t, HasSubstr("\x1b[K"));
  const std::size_t last_line = t.rfind("run 2/2");
  ASSERT_NE(last_line, std::string::npos) << t;
  // Some versions of script write a "Script started ..." line first.
  const std::size_t from = t.rfind("Script started", 0) == 0 ? t.find('\n') + 1 : 0;
  EXPECT_EQ(t.substr(from, last_line - from).find('\n'), std::string::npos)
      << "a progress line was ended before the last report:\n"
      << t;
}

}  // namespace
}  // namespace gaitlab
