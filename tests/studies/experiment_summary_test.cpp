// The experiment's analyse and render stages on made-up run records (no runs, no files).
#include "studies/experiment_summary.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <limits>
#include <set>
#include <sstream>

#include "studies/experiment_report.hpp"

namespace gaitlab {
namespace {

using ::testing::HasSubstr;

std::vector<RunRecord> records() {
  std::vector<RunRecord> runs;
  for (const char* opt : {"base", "worse", "same"})
    for (std::size_t k = 1; k <= 5; ++k) {
      RunRecord r;
      r.problem = "zdt1";
      r.optimiser = opt;
      r.seed = k;
      r.evaluations = std::string(opt) == "same" ? 90 : 100;
      const double hv = std::string(opt) == "worse" ? 0.1 * double(k) : 0.8 + 0.01 * double(k);
      r.indicators.hypervolume = std::string(opt) == "same" ? 0.8 + 0.01 * double(6 - k) : hv;
      r.indicators.igd = 0.5;
      r.indicators.spread = std::numeric_limits<double>::quiet_NaN();  // NA: not applicable
      runs.push_back(r);
    }
  return runs;
}

ExperimentOptions grid() {
  ExperimentOptions o;
  o.problems = {"zdt1"};
  o.optimisers = {"base", "worse", "same"};
  o.seeds = 5;
  o.generations = 10;
  return o;
}

const SummaryCell& cell(const ExperimentSummary& s, const std::string& indicator,
                        const std::string& opt) {
  for (const SummaryRow& r : s.rows)
    if (r.indicator == indicator)
      for (const SummaryCell& c : r.cells)
        if (c.optimiser == opt) return c;
  throw std::logic_error("no cell");
}

TEST(ExperimentSummary, MarkersHolmAndTheBestMedian) {
  const ExperimentSummary s = summarise(grid(), records());
  EXPECT_EQ(s.baseline, "base");
  const SummaryCell& worse = cell(s, "hypervolume", "worse");
  EXPECT_TRUE(worse.compared);
  EXPECT_NEAR(worse.p, 2.0 / 252.0, 1e-12);       // complete separation of 5 and 5: 2 / C(10, 5)
  EXPECT_NEAR(worse.p_holm, 2 * worse.p, 1e-12);  // the smaller of the row's two p values
  EXPECT_DOUBLE_EQ(worse.a12, 0.0);
  EXPECT_EQ(worse.marker, '-');
  const SummaryCell& same = cell(s, "hypervolume", "same");
  EXPECT_EQ(same.marker, '=');  // the same values in another order
  EXPECT_DOUBLE_EQ(same.a12, 0.5);
  const SummaryCell& base = cell(s, "hypervolume", "base");
  EXPECT_FALSE(base.compared);
  EXPECT_TRUE(base.best && same.best);  // equal medians share the bold
  EXPECT_FALSE(worse.best);
  // igd ties everywhere: no winner, no marker but =.
  EXPECT_EQ(cell(s, "igd", "worse").marker, '=');
  // spread has no values (NaN): no comparison.
  EXPECT_FALSE(cell(s, "spread", "worse").compared);
  ASSERT_EQ(s.budgets_differ.size(), 1u);
  EXPECT_EQ(s.budgets_differ[0].problem, "zdt1");
}

TEST(ExperimentReport, RendersWhatTheSummarySays) {
  const ExperimentOptions o = grid();
  const ExperimentSummary s = summarise(o, records());
  ExperimentDesign d;
  d.problems = o.problems;
  d.optimisers = o.optimisers;
  d.seeds = o.seeds;
  d.generations = o.generations;
  const std::string md = summary_md(d, s, {{"zdt1", false, {"f1", "f2"}, {1.1, 1.1}}}, {}, {});
  EXPECT_THAT(md, HasSubstr("| indicator | base (baseline) | worse | same |"));
  EXPECT_THAT(md, HasSubstr(" ▽ p=0.007937 A=0"));
  EXPECT_THAT(md, HasSubstr("**Budgets differ on zdt1** (median evaluations per run: base 100, "
                            "worse 100, same 90)"));
  EXPECT_THAT(md, HasSubstr("Hypervolume reference (default_reference, f1, f2): 1.1 1.1"));
  EXPECT_THAT(md, ::testing::Not(HasSubstr("Deb et al. 2002")));
  // summary.csv: one row per (problem, indicator, optimiser), each column named once.
  std::istringstream csv(summary_csv(s));
  std::string line, header;
  std::size_t rows = 0;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) {
      header = line;
      continue;
    }
    ++rows;
  }
  std::set<std::string> names;
  std::istringstream h(header);
  for (std::string n; std::getline(h, n, ',');) EXPECT_TRUE(names.insert(n).second) << n;
  EXPECT_EQ(rows, indicator_names().size() * 3);
  EXPECT_THAT(summary_tex(s), HasSubstr("$\\triangledown$"));
}

}  // namespace
}  // namespace gaitlab
