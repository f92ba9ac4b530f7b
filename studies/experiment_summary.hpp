#pragma once
// `gaitlab experiment`, the analyse stage: the statistics of summary.md, summary.csv and
// summary.tex as values, from the runs' records alone (no files): per problem and indicator the
// quartiles over the runs, the best median, the rank-sum p against the baseline, Holm over the
// row, A12 and the marker; Friedman ranks across problems; and the design's limits (the smallest
// p the seeds allow, budgets that differ). studies/experiment_report.hpp renders them.
#include <cstddef>
#include <string>
#include <vector>

#include "analysis/stats.hpp"
#include "core/csv.hpp"
#include "studies/experiment.hpp"

namespace gaitlab {

// One optimiser in one (problem, indicator) row.
struct SummaryCell {
  std::string optimiser;
  std::vector<double> values;  // the runs' values (NA runs left out)
  Quartiles q;                 // over `values` when not empty
  bool best = false;           // the row's best median
  bool compared = false;       // against the baseline (not the baseline, both sides have values)
  double p = 0, p_holm = 0, a12 = 0;
  char marker = '=';  // '+' better / '-' worse at p_holm < alpha, '=' neither (when compared)
};

struct SummaryRow {
  std::string problem, indicator;
  std::vector<SummaryCell> cells;  // grid order of the optimisers
};

struct FriedmanRow {
  std::string indicator;
  std::size_t problems = 0;  // problems where every optimiser has a median
  std::vector<double> average_rank;
  double p = 0;
};

struct ExperimentSummary {
  std::string baseline;
  double alpha = 0.05;  // the markers' significance level
  double p_min = 0;     // the smallest p the rank-sum test can give with these seeds
  // Problems whose optimisers stopped at different median evaluations per run: the problem and
  // each optimiser's median (those with runs), in grid order.
  struct Budgets {
    std::string problem;
    std::vector<std::pair<std::string, double>> medians;
  };
  std::vector<Budgets> budgets_differ;
  std::vector<SummaryRow> rows;       // problem-major, indicator_names() order
  std::vector<FriedmanRow> friedman;  // with >= 2 problems and optimisers
};

// The baseline is o.baseline, else the first optimiser.
ExperimentSummary summarise(const ExperimentOptions& o, const std::vector<RunRecord>& runs);

// Deb et al. 2002's Tables II and III against this reproduction, one row per problem of both.
struct Deb2002Row {
  std::string problem;
  std::size_t runs = 0;
  double upsilon_mean = 0, upsilon_var = 0, published_upsilon_mean = 0, published_upsilon_var = 0;
  double delta_mean = 0, delta_var = 0, published_delta_mean = 0, published_delta_var = 0;
  bool upsilon_ok = false, delta_ok = false;  // mean <= published mean + 3 sqrt(published var)
};
// `published`: data/reference/deb2002.csv's rows; the runs' nsga2 records.
std::vector<Deb2002Row> compare_deb2002(const std::vector<std::string>& problems,
                                        const std::vector<RunRecord>& runs,
                                        const CsvTable& published);

}  // namespace gaitlab
