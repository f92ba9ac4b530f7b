#pragma once
// `gaitlab experiment`, the render stage: summary.md, summary.csv, summary.tex and the Deb et al.
// 2002 comparison files as text, from values alone (no options, no disk).
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "core/problem.hpp"
#include "studies/experiment.hpp"
#include "studies/experiment_summary.hpp"

namespace gaitlab {

// The items with `sep` between them.
std::string join(const std::vector<std::string>& v, const std::string& sep = ",");
// "NA" for not applicable, else round-trip exact text (the CSV files' cells).
std::string field(double v);
// "%.4g", or "NA": the Markdown and LaTeX cells.
std::string brief(double v);

// The grid as the summary states it.
struct ExperimentDesign {
  std::vector<std::string> problems, optimisers;
  std::size_t seeds = 0, evaluations = 0, generations = 0, population = 0;
  std::map<std::string, OptimiserVariant> variants;
  bool deb2002 = false;  // the Deb et al. 2002 preset: its comparison sections
};

// A problem's hypervolume reference as references.csv and the summary give it.
struct ProblemReference {
  std::string problem;
  bool derived = false;              // from the runs (nadir of all final fronts + 10% of range)
  std::vector<std::string> columns;  // the indicator space's
  Vector reference;                  // empty: none (hypervolume NA)
};

// NSGA-II's hypervolume at the first generation reaching 25,000 evaluations and at the end.
struct HypervolumeAt {
  std::string problem;
  std::size_t runs = 0, evaluations = 0, final_evaluations = 0;
  Quartiles q;
  double final_median = 0;
};

std::string summary_csv(const ExperimentSummary& s);
std::string summary_tex(const ExperimentSummary& s);
// `deb2002` and `hv`: the preset's comparison sections (design.deb2002).
std::string summary_md(const ExperimentDesign& design, const ExperimentSummary& s,
                       const std::vector<ProblemReference>& references,
                       const std::vector<Deb2002Row>& deb2002,
                       const std::vector<HypervolumeAt>& hv);
std::string deb2002_comparison_csv(const std::vector<Deb2002Row>& rows);
std::string deb2002_hypervolume_csv(const std::vector<HypervolumeAt>& rows);
std::string references_csv(const std::vector<ProblemReference>& references);

}  // namespace gaitlab
