#include "core/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

#include "core/error.hpp"

namespace gaitlab {
namespace {

std::ptrdiff_t newlines(const std::string& s) {
  return std::count(s.begin(), s.end(), '\n');
}

// A clock the test moves by hand.
struct FakeClock {
  double now = 100.0;
  std::function<double()> fn() {
    return [this] { return now; };
  }
};

TEST(Progress, LineFormatAndEtaFromMeanStepTime) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions o;
  o.total = 10;
  o.out = &out;
  o.clock = clock.fn();
  Progress p(o);
  EXPECT_LT(p.eta(0), 0.0);  // nothing reported yet
  clock.now = 102.0;         // initial population took 2 s: one step
  EXPECT_EQ(p.report(0, 8, "best f 1"),
            "generation 0/10  evaluations 8  best f 1  elapsed 2.0 s  ETA 20.0 s");
  clock.now = 106.0;  // mean 3 s per step, 9 steps left
  EXPECT_EQ(p.report(1, 16, "best f 0.5"),
            "generation 1/10  evaluations 16  best f 0.5  elapsed 6.0 s  ETA 27.0 s");
  clock.now = 109.5;  // 3 reports, 9.5 s: mean 19/6 s, 8 left -> 25.333...
  p.report(2, 24);
  EXPECT_NEAR(p.eta(2), 9.5 / 3.0 * 8.0, 1e-12);
  EXPECT_EQ(out.str(),
            "generation 0/10  evaluations 8  best f 1  elapsed 2.0 s  ETA 20.0 s\n"
            "generation 1/10  evaluations 16  best f 0.5  elapsed 6.0 s  ETA 27.0 s\n"
            "generation 2/10  evaluations 24  elapsed 9.5 s  ETA 25.3 s\n");
}

TEST(Progress, ResumedJobCountsOnlyThisSessionsSteps) {
  FakeClock clock;
  ProgressOptions o;
  o.total = 10;
  o.start = 4;  // resumed at generation 4
  o.quiet = true;
  o.clock = clock.fn();
  Progress p(o);
  clock.now = 103.0;
  EXPECT_EQ(p.report(5, 48, ""), "generation 5/10  evaluations 48  elapsed 3.0 s  ETA 15.0 s");
  clock.now = 104.0;  // asked between reports: 4 s over one report, 4 steps left
  EXPECT_DOUBLE_EQ(p.eta(6), 16.0);
  EXPECT_EQ(p.reports(), 1u);
}

TEST(Progress, LastStepHasZeroEtaAndLabelIsConfigurable) {
  FakeClock clock;
  ProgressOptions o;
  o.total = 3;
  o.label = "sample";
  o.quiet = true;
  o.clock = clock.fn();
  Progress p(o);
  clock.now = 112.3;
  EXPECT_EQ(p.report(3, 7), "sample 3/3  evaluations 7  elapsed 12.3 s  ETA 0.0 s");
}

TEST(Progress, QuietPrintsNothing) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions o;
  o.total = 2;
  o.quiet = true;
  o.out = &out;
  o.clock = clock.fn();
  Progress p(o);
  EXPECT_FALSE(p.report(1, 1).empty());
  EXPECT_TRUE(out.str().empty());
}

// The nlopt run's last line said "ETA 22.8 s": NLopt stopped by its own tolerance before the
// budget the ETA counts down to. The last report of a job has ETA 0 wherever it stops.
TEST(Progress, LastReportBeforeTotalHasZeroEta) {
  FakeClock clock;
  ProgressOptions o;
  o.total = 100;
  o.label = "evaluation";
  o.steps_per_report_vary = true;
  o.quiet = true;
  o.clock = clock.fn();
  Progress p(o);
  clock.now = 101.0;
  EXPECT_EQ(p.report(10, 10), "evaluation 10/100  evaluations 10  elapsed 1.0 s  ETA 9.0 s");
  clock.now = 102.0;
  EXPECT_EQ(p.report(20, 20, "", true),
            "evaluation 20/100  evaluations 20  elapsed 2.0 s  ETA 0.0 s");
}

TEST(Progress, OverwriteModeRedrawsOneLineAndEndsIt) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions o;
  o.total = 3;
  o.out = &out;
  o.clock = clock.fn();
  o.mode = ProgressMode::overwrite;
  o.width = 200;
  {
    Progress p(o);
    EXPECT_TRUE(p.overwrites());
    clock.now = 101.0;
    p.report(0, 4);
    clock.now = 102.0;
    p.report(1, 8);
    EXPECT_EQ(out.str(),
              "\rgeneration 0/3  evaluations 4  elapsed 1.0 s  ETA 3.0 s\x1b[K"
              "\rgeneration 1/3  evaluations 8  elapsed 2.0 s  ETA 2.0 s\x1b[K");
  }  // destroyed with a line pending: it is ended, so later output starts on its own line
  EXPECT_EQ(out.str().back(), '\n');
  EXPECT_EQ(newlines(out.str()), 1);

  std::ostringstream out2;
  o.out = &out2;
  Progress p(o);
  p.report(3, 12, "", true);  // the last report ends the line itself
  EXPECT_EQ(out2.str().back(), '\n');
  p.finish();  // nothing pending: no second newline
  EXPECT_EQ(newlines(out2.str()), 1);
}

TEST(Progress, OverwriteModeCutsTheLineToTheTerminalWidth) {
  std::ostringstream out;
  ProgressOptions o;
  o.total = 3;
  o.out = &out;
  o.mode = ProgressMode::overwrite;
  o.width = 20;
  Progress p(o);
  const std::string line = p.report(1, 1, "a long summary that does not fit");
  EXPECT_GT(line.size(), 20u);  // the returned line is whole
  EXPECT_EQ(out.str(), "\r" + line.substr(0, 19) + "\x1b[K");
}

TEST(Progress, AStreamGetsOneLinePerReport) {
  std::ostringstream out;
  ProgressOptions o;
  o.total = 2;
  o.out = &out;  // automatic mode: only stderr on a terminal is overwritten
  Progress p(o);
  EXPECT_FALSE(p.overwrites());
  p.report(1, 1);
  p.report(2, 2);
  EXPECT_EQ(newlines(out.str()), 2);
  EXPECT_EQ(out.str().find('\r'), std::string::npos);
}

// Rate-limited reports: a line per min_interval_s at most (first and last always), the summary
// built for printed lines only, and every report a step for the ETA.
TEST(Progress, RateLimitedReportsBuildOnlyThePrintedSummaries) {
  std::ostringstream out;
  double now = 0;
  ProgressOptions o;
  o.total = 10;
  o.out = &out;
  o.clock = [&] { return now; };
  o.min_interval_s = 1.0;
  Progress p(o);
  int built = 0;
  auto summary = [&] { return "s" + std::to_string(++built); };
  std::vector<std::string> printed;
  for (std::size_t step = 1; step <= 10; ++step) {
    now = 0.4 * static_cast<double>(step);  // 0.4 s a step: every third step is a second on
    const std::string line = p.report(step, step, summary, step == 10);
    if (!line.empty()) printed.push_back(line);
  }
  ASSERT_EQ(printed.size(), 4u);  // steps 1 (first), 4, 7 and 10 (last)
  EXPECT_EQ(built, 4);
  EXPECT_EQ(newlines(out.str()), 4);
  EXPECT_EQ(printed[1].rfind("generation 4/10 ", 0), 0u) << printed[1];
  // Step 4 at 1.6 s after 4 reports: 0.4 s a step, 6 left.
  EXPECT_NE(printed[1].find("ETA 2.4 s"), std::string::npos) << printed[1];
  EXPECT_EQ(p.reports(), 10u);
  o.min_interval_s = -1;
  EXPECT_THROW(validate(o), InputError);
}

TEST(Progress, PartialReportsCountTheirFractionAndAreRateLimitedInLines) {
  FakeClock clock;
  std::ostringstream out;
  ProgressOptions o;
  o.label = "run";
  o.total = 4;
  o.out = &out;
  o.clock = clock.fn();
  o.partial_interval_s = 10.0;
  Progress p(o);
  clock.now = 110.0;  // half of run 1 in 10 s: 3.5 runs left at 20 s per run
  EXPECT_EQ(p.report_partial(0, 0.5, 50, "in zdt1"),
            "run 0/4  evaluations 50  in zdt1  elapsed 10.0 s  ETA 70.0 s");
  EXPECT_EQ(p.reports(), 0u);
  clock.now = 115.0;  // 5 s after the last printed partial line: computed, not printed
  EXPECT_EQ(p.report_partial(0, 0.75, 75), "run 0/4  evaluations 75  elapsed 15.0 s  ETA 65.0 s");
  clock.now = 120.0;
  p.report(1, 100);   // a whole step is always printed
  clock.now = 130.0;  // 1.5 runs in 30 s: 2.5 left
  EXPECT_EQ(p.report_partial(1, 0.5, 50), "run 1/4  evaluations 50  elapsed 30.0 s  ETA 50.0 s");
  // A fraction past 1 counts as the whole step.
  EXPECT_EQ(p.report_partial(1, 7.0, 50), "run 1/4  evaluations 50  elapsed 30.0 s  ETA 30.0 s");
  EXPECT_EQ(out.str(),
            "run 0/4  evaluations 50  in zdt1  elapsed 10.0 s  ETA 70.0 s\n"
            "run 1/4  evaluations 100  elapsed 20.0 s  ETA 60.0 s\n"
            "run 1/4  evaluations 50  elapsed 30.0 s  ETA 50.0 s\n");
}

TEST(Progress, EvaluationsFieldCanBeLeftOut) {
  FakeClock clock;
  ProgressOptions o;
  o.label = "stage";
  o.total = 2;
  o.quiet = true;
  o.clock = clock.fn();
  o.show_evaluations = false;
  Progress p(o);
  clock.now = 101.0;
  EXPECT_EQ(p.report(1, 0, "world build"), "stage 1/2  world build  elapsed 1.0 s  ETA 1.0 s");
}

TEST(Progress, ValidationNamesTheField) {
  ProgressOptions o;
  o.total = 0;
  try {
    validate(o);
    FAIL() << "total 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("total"), std::string::npos) << e.what();
  }
  o.total = 3;
  o.start = 4;
  try {
    validate(o);
    FAIL() << "start > total accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("start"), std::string::npos) << e.what();
  }
  o.start = 3;
  EXPECT_NO_THROW(validate(o));
  o.partial_interval_s = -1;
  try {
    validate(o);
    FAIL() << "partial_interval_s < 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("partial_interval_s"), std::string::npos) << e.what();
  }
  EXPECT_THROW(Progress{ProgressOptions{}}, InputError);
}

}  // namespace
}  // namespace gaitlab
