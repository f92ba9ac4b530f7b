#include "studies/experiment_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "core/csv.hpp"

namespace gaitlab {

ExperimentSummary summarise(const ExperimentOptions& o, const std::vector<RunRecord>& runs) {
  ExperimentSummary s;
  s.baseline = o.baseline.empty() ? o.optimisers.front() : o.baseline;
  s.p_min = min_rank_sum_p(o.seeds, o.seeds);
  for (auto& problem : o.problems) {
    std::map<std::string, std::vector<double>> used;
    for (auto& r : runs)
      if (r.problem == problem) used[r.optimiser].push_back(double(r.evaluations));
    ExperimentSummary::Budgets b{problem, {}};
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (auto& opt : o.optimisers) {
      if (used[opt].empty()) continue;
      const double m = median(used[opt]);
      lo = std::min(lo, m), hi = std::max(hi, m);
      b.medians.push_back({opt, m});
    }
    if (hi > lo) s.budgets_differ.push_back(std::move(b));
  }
  // Friedman over problems: each optimiser's median per problem and indicator.
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> medians;
  for (auto& problem : o.problems)
    for (auto& ind : indicator_names()) {
      SummaryRow row{problem, ind, {}};
      std::map<std::string, std::vector<double>> samples;
      for (auto& r : runs)
        if (r.problem == problem) {
          const double v = indicator_value(r.indicators, ind);
          if (!std::isnan(v)) samples[r.optimiser].push_back(v);
        }
      double best = std::numeric_limits<double>::quiet_NaN();
      for (auto& opt : o.optimisers) {
        SummaryCell c;
        c.optimiser = opt;
        c.values = samples[opt];
        if (!c.values.empty()) {
          c.q = quartiles(c.values);
          medians[ind][problem][opt] = c.q.median;
          const double m = c.q.median;
          if (std::isnan(best) || (larger_is_better(ind) ? m > best : m < best)) best = m;
        }
        row.cells.push_back(std::move(c));
      }
      // The row's comparisons with the baseline, then Holm over them.
      const std::vector<double>& base = samples[s.baseline];
      std::vector<SummaryCell*> compared;
      std::vector<double> family;
      for (auto& c : row.cells) {
        c.best = !c.values.empty() && c.q.median == best;
        if (c.optimiser == s.baseline || c.values.empty() || base.empty()) continue;
        c.compared = true;
        c.p = rank_sum_test(c.values, base).p;
        c.a12 = larger_is_better(ind) ? vargha_delaney_a12(c.values, base)
                                      : vargha_delaney_a12(base, c.values);
        compared.push_back(&c);
        family.push_back(c.p);
      }
      const std::vector<double> adjusted = holm_adjust(family);
      for (std::size_t k = 0; k < compared.size(); ++k) {
        SummaryCell& c = *compared[k];
        c.p_holm = adjusted[k];
        c.marker = c.p_holm < s.alpha && c.a12 > 0.5   ? '+'
                   : c.p_holm < s.alpha && c.a12 < 0.5 ? '-'
                                                       : '=';
      }
      s.rows.push_back(std::move(row));
    }
  // Friedman average ranks across problems (needs every optimiser on every problem).
  if (o.problems.size() >= 2 && o.optimisers.size() >= 2)
    for (auto& ind : indicator_names()) {
      std::vector<std::vector<double>> blocks;
      for (auto& problem : o.problems) {
        std::vector<double> row;
        for (auto& opt : o.optimisers) {
          auto it = medians[ind][problem].find(opt);
          if (it == medians[ind][problem].end()) break;
          row.push_back(it->second);
        }
        if (row.size() == o.optimisers.size()) blocks.push_back(row);
      }
      if (blocks.size() < 2) continue;
      const FriedmanResult fr = friedman_test(blocks, larger_is_better(ind));
      s.friedman.push_back({ind, blocks.size(), fr.average_rank, fr.p});
    }
  return s;
}

std::vector<Deb2002Row> compare_deb2002(const std::vector<std::string>& problems,
                                        const std::vector<RunRecord>& runs,
                                        const CsvTable& published) {
  // Deb, Pratap, Agarwal, Meyarivan 2002, Tables II (Upsilon) and III (Delta).
  std::vector<Deb2002Row> out;
  const std::size_t pc = published.column("problem");
  for (std::size_t row = 0; row < published.rows.size(); ++row) {
    const std::string problem = published.rows[row][pc];
    if (std::find(problems.begin(), problems.end(), problem) == problems.end()) continue;
    std::vector<double> ups, del;
    for (auto& r : runs)
      if (r.problem == problem && r.optimiser == "nsga2")
        ups.push_back(r.indicators.convergence), del.push_back(r.indicators.spread);
    Deb2002Row d;
    d.problem = problem;
    d.runs = ups.size();
    d.published_upsilon_mean = published.number(row, published.column("upsilon_mean"));
    d.published_upsilon_var = published.number(row, published.column("upsilon_var"));
    d.published_delta_mean = published.number(row, published.column("delta_mean"));
    d.published_delta_var = published.number(row, published.column("delta_var"));
    d.upsilon_mean = mean(ups);
    d.upsilon_var = sample_variance(ups);
    d.delta_mean = mean(del);
    d.delta_var = sample_variance(del);
    d.upsilon_ok =
        d.upsilon_mean <= d.published_upsilon_mean + 3 * std::sqrt(d.published_upsilon_var);
    d.delta_ok = d.delta_mean <= d.published_delta_mean + 3 * std::sqrt(d.published_delta_var);
    out.push_back(d);
  }
  return out;
}

}  // namespace gaitlab
