#include "studies/experiment_report.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/csv.hpp"
#include "optimisers/registry.hpp"

namespace gaitlab {

namespace {

std::string vector_text(const Vector& v) {
  std::vector<std::string> t;
  for (double x : v) t.push_back(format_double(x));
  return join(t, " ");
}

std::string tex_escape(const std::string& t) {
  std::string out;
  for (char ch : t) {
    if (ch == '_' || ch == '&' || ch == '%' || ch == '#') out += '\\';
    out += ch;
  }
  return out;
}

// The rows of one problem, in indicator order.
std::vector<const SummaryRow*> rows_of(const ExperimentSummary& s, const std::string& problem) {
  std::vector<const SummaryRow*> rows;
  for (const SummaryRow& r : s.rows)
    if (r.problem == problem) rows.push_back(&r);
  return rows;
}

std::vector<std::string> problems_of(const ExperimentSummary& s) {
  std::vector<std::string> problems;
  for (const SummaryRow& r : s.rows)
    if (problems.empty() || problems.back() != r.problem) problems.push_back(r.problem);
  return problems;
}

std::string median_iqr(const SummaryCell& c) {
  return c.values.empty() ? "NA" : brief(c.q.median) + " (" + brief(c.q.iqr()) + ")";
}

}  // namespace

std::string join(const std::vector<std::string>& v, const std::string& sep) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s.append(i ? sep : "").append(v[i]);
  return s;
}

std::string field(double v) {
  return std::isnan(v) ? "NA" : format_double(v);
}

std::string brief(double v) {
  if (std::isnan(v)) return "NA";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string summary_csv(const ExperimentSummary& s) {
  std::ostringstream csv;
  csv << "# Median and quartiles (Hyndman-Fan type 7) of each indicator over the runs of each\n"
      << "# (problem, optimiser); runs: runs with a value (NA excluded); best: 1 for the best "
         "median\n"
      << "# of the (problem, indicator) (hypervolume larger, others smaller); p_value: two-sided\n"
      << "# Wilcoxon rank-sum against the baseline optimiser (NA for the baseline itself);\n"
      << "# p_holm: p_value Holm-adjusted over the (problem, indicator)'s comparisons with the\n"
      << "# baseline; a12: Vargha-Delaney A12, the probability that a run of this optimiser beats\n"
      << "# one of the baseline's on this indicator (ties count half; 0.5: no effect); marker:\n"
      << "# + better / - worse than the baseline at p_holm < 0.05, = neither. Units as runs.csv.\n"
      << "problem,indicator,optimiser,runs,median,q1,q3,iqr,best,p_value,p_holm,a12,marker,"
         "baseline\n";
  for (const SummaryRow& row : s.rows)
    for (const SummaryCell& c : row.cells) {
      csv << row.problem << "," << row.indicator << "," << c.optimiser << "," << c.values.size()
          << ","
          << (c.values.empty() ? "NA,NA,NA,NA"
                               : field(c.q.median) + "," + field(c.q.q1) + "," + field(c.q.q3) +
                                     "," + field(c.q.iqr()))
          << "," << (c.best ? 1 : 0) << "," << (c.compared ? field(c.p) : "NA") << ","
          << (c.compared ? field(c.p_holm) : "NA") << "," << (c.compared ? field(c.a12) : "NA")
          << "," << (c.compared ? std::string(1, c.marker) : "NA") << "," << s.baseline << "\n";
    }
  return csv.str();
}

std::string summary_tex(const ExperimentSummary& s) {
  std::ostringstream tex;
  tex << "% gaitlab experiment: median (IQR) per problem and indicator; $\\blacktriangle$ / "
         "$\\triangledown$: better / worse than\n"
      << "% the baseline (" << s.baseline
      << ") at Holm-adjusted p < 0.05 (Wilcoxon rank-sum), = neither. Needs amssymb.\n";
  for (const std::string& problem : problems_of(s)) {
    const auto rows = rows_of(s, problem);
    const auto& first = rows.front()->cells;
    tex << "\n\\begin{table}\n\\centering\n\\caption{" << tex_escape(problem)
        << "}\n\\begin{tabular}{l" << std::string(first.size(), 'l') << "}\n\\hline\nindicator";
    for (const SummaryCell& c : first)
      tex << " & " << tex_escape(c.optimiser) << (c.optimiser == s.baseline ? " (baseline)" : "");
    tex << " \\\\\n\\hline\n";
    for (const SummaryRow* row : rows) {
      tex << tex_escape(row->indicator);
      for (const SummaryCell& c : row->cells) {
        std::string cell = median_iqr(c);
        if (c.best) cell = "\\textbf{" + cell + "}";
        if (c.compared)
          cell += c.marker == '+'   ? " $\\blacktriangle$"
                  : c.marker == '-' ? " $\\triangledown$"
                                    : " =";
        tex << " & " << cell;
      }
      tex << " \\\\\n";
    }
    tex << "\\hline\n\\end{tabular}\n\\end{table}\n";
  }
  return tex.str();
}

std::string summary_md(const ExperimentDesign& d, const ExperimentSummary& s,
                       const std::vector<ProblemReference>& references,
                       const std::vector<Deb2002Row>& deb2002,
                       const std::vector<HypervolumeAt>& hv) {
  std::ostringstream md;
  md << "# Experiment summary\n\n"
     << "Grid: problems " << join(d.problems, ", ") << "; optimisers " << join(d.optimisers, ", ")
     << "; seeds 1.." << d.seeds << " (run k uses seed k); budget "
     << (d.evaluations ? std::to_string(d.evaluations) + " evaluations"
                       : std::to_string(d.generations) + " generations")
     << "; population " << (d.population ? std::to_string(d.population) : "optimiser default")
     << ".\n\n";
  if (!d.variants.empty()) {
    md << "Variants:";
    std::string sep = " ";
    for (const auto& [name, v] : d.variants) {
      md << sep << "`" << name << "` = " << v.optimiser << " with "
         << (v.settings.empty() ? "its defaults" : settings_text(v.settings));
      sep = "; ";
    }
    md << " (other settings at their defaults: `gaitlab info --settings`).\n\n";
  }
  md << "Cells: median (IQR) over the runs of the final fronts; **bold**: best median of the row "
        "(hypervolume: largest; the others: smallest); ▲ / ▽: better / worse than the baseline `"
     << s.baseline
     << "` at Holm-adjusted p < 0.05 (two-sided Wilcoxon rank-sum, Holm over the row's "
        "comparisons with the baseline), = neither; A: Vargha-Delaney A12, the probability that a "
        "run beats one of the baseline's (0.5 no effect; |A - 0.5| >= 0.21 large). Indicators in "
        "the minimised indicator space (studies/experiment.hpp); single-objective optimisers (ga, "
        "nlopt) optimise objective 0 (benchmarks) or fitness (gaits) and are measured on all "
        "objectives. NA: not applicable. The same tables in LaTeX: `summary.tex`.\n";
  // What the design can and cannot show, said before any table.
  if (d.optimisers.size() > 1 && s.p_min >= s.alpha)
    md << "\n**No comparison can be significant:** with " << d.seeds
       << " runs per optimiser the smallest p the rank-sum test can give is " << brief(s.p_min)
       << " (complete separation), not below " << s.alpha
       << "; every marker is =. At least 4 runs each are needed (p >= 0.029), more for several "
          "comparisons after Holm's correction.\n";
  for (const auto& b : s.budgets_differ) {
    std::string spread;
    for (const auto& [opt, m] : b.medians)
      spread += (spread.empty() ? "" : ", ") + opt + " " + brief(m);
    md << "\n**Budgets differ on " << b.problem << "** (median evaluations per run: " << spread
       << "): an optimiser's generation size sets where it stops; compare at equal "
          "evaluations (`--evaluations`) to rule this out.\n";
  }
  for (const ProblemReference& pr : references) {
    md << "\n## " << pr.problem << "\n\nHypervolume reference ("
       << (pr.derived ? "derived: nadir of all final fronts + 10% of range" : "default_reference")
       << ", " << join(pr.columns, ", ")
       << "): " << (pr.reference.empty() ? "NA" : vector_text(pr.reference)) << "\n\n";
    md << "| indicator |";
    for (auto& opt : d.optimisers)
      md << " " << opt << (opt == s.baseline ? " (baseline)" : "") << " |";
    md << "\n|---|";
    for (std::size_t j = 0; j < d.optimisers.size(); ++j) md << "---|";
    md << "\n";
    for (const SummaryRow* row : rows_of(s, pr.problem)) {
      md << "| " << row->indicator << " |";
      for (const SummaryCell& c : row->cells) {
        std::string cell = median_iqr(c);
        if (c.best) cell = "**" + cell + "**";
        if (c.compared) {
          cell += c.marker == '+' ? " ▲" : c.marker == '-' ? " ▽" : " =";
          cell += " p=" + brief(c.p) + " A=" + brief(c.a12);
        }
        md << " " << cell << " |";
      }
      md << "\n";
    }
  }
  if (d.problems.size() >= 2 && d.optimisers.size() >= 2) {
    md << "\n## Average ranks across problems (Friedman)\n\n"
       << "Rank 1 = best median on a problem (mid-ranks for ties), averaged over the "
       << d.problems.size()
       << " problems; p: Friedman's test (chi-square with the ties correction) that all "
          "optimisers rank alike. Few problems make it weak.\n\n| indicator |";
    for (auto& opt : d.optimisers) md << " " << opt << " |";
    md << " p |\n|---|";
    for (std::size_t j = 0; j <= d.optimisers.size(); ++j) md << "---|";
    md << "\n";
    for (const FriedmanRow& f : s.friedman) {
      md << "| " << f.indicator << " (" << f.problems << " problems) |";
      for (double r : f.average_rank) md << " " << brief(r) << " |";
      md << " " << brief(f.p) << " |\n";
    }
  }
  if (d.deb2002) {
    md << "\n## Deb et al. 2002, Tables II and III\n\n"
       << "NSGA-II (real-coded), population 100, 250 generations, seeds 1..10; mean and sample "
          "variance over the runs. Published values from `data/reference/deb2002.csv`. ok: our "
          "mean <= published mean + 3 sqrt(published variance).\n\n"
       << "| problem | Υ mean | Υ var | published Υ mean | published Υ var | Υ ok | Δ mean | "
          "Δ var | published Δ mean | published Δ var | Δ ok |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const Deb2002Row& r : deb2002)
      md << "| " << r.problem << " | " << brief(r.upsilon_mean) << " | " << brief(r.upsilon_var)
         << " | " << brief(r.published_upsilon_mean) << " | " << brief(r.published_upsilon_var)
         << " | " << (r.upsilon_ok ? "yes" : "NO") << " | " << brief(r.delta_mean) << " | "
         << brief(r.delta_var) << " | " << brief(r.published_delta_mean) << " | "
         << brief(r.published_delta_var) << " | " << (r.delta_ok ? "yes" : "NO") << " |\n";
    md << "\n## NSGA-II hypervolume at 25,000 evaluations\n\n"
       << "Reference point 1.1 in every objective; median (IQR) over seeds 1..10 at the first "
          "generation reaching 25,000 evaluations, and the median at the end of the run. "
          "Acceptance: ZDT1 >= 0.868.\n\n"
       << "| problem | evaluations | median HV (IQR) | final evaluations | final median HV |\n"
       << "|---|---|---|---|---|\n";
    for (const HypervolumeAt& h : hv)
      md << "| " << h.problem << " | " << h.evaluations << " | " << brief(h.q.median) << " ("
         << brief(h.q.iqr()) << ") | " << h.final_evaluations << " | " << brief(h.final_median)
         << " |\n";
  }
  return md.str();
}

std::string deb2002_comparison_csv(const std::vector<Deb2002Row>& rows) {
  std::ostringstream cmp;
  cmp << "# Deb, Pratap, Agarwal, Meyarivan 2002 (IEEE TEC 6(2)) Tables II/III against this\n"
      << "# reproduction: real-coded NSGA-II, population 100, 250 generations, SBX eta 20, PM "
         "eta\n"
      << "# 20, p_c 0.9, p_m 1/n, seeds 1..10; 500 true-front points. Means and sample "
         "variances\n"
      << "# (n - 1) over the runs' final fronts; dimensionless. *_ok: 1 when our mean is no "
         "worse\n"
      << "# than the published mean + 3 published standard deviations (sqrt(var)).\n"
      << "problem,runs,upsilon_mean,upsilon_var,published_upsilon_mean,published_upsilon_var,"
         "upsilon_ok,delta_mean,delta_var,published_delta_mean,published_delta_var,delta_ok\n";
  for (const Deb2002Row& r : rows)
    cmp << r.problem << "," << r.runs << "," << field(r.upsilon_mean) << "," << field(r.upsilon_var)
        << "," << field(r.published_upsilon_mean) << "," << field(r.published_upsilon_var) << ","
        << r.upsilon_ok << "," << field(r.delta_mean) << "," << field(r.delta_var) << ","
        << field(r.published_delta_mean) << "," << field(r.published_delta_var) << "," << r.delta_ok
        << "\n";
  return cmp.str();
}

std::string deb2002_hypervolume_csv(const std::vector<HypervolumeAt>& rows) {
  std::ostringstream hv;
  hv << "# NSGA-II hypervolume (default reference: 1.1 per objective) over seeds 1..10, at the\n"
     << "# first generation reaching 25000 evaluations and at the final generation; "
        "dimensionless.\n"
     << "problem,runs,evaluations,median,q1,q3,final_evaluations,final_median\n";
  for (const HypervolumeAt& h : rows)
    hv << h.problem << "," << h.runs << "," << h.evaluations << "," << field(h.q.median) << ","
       << field(h.q.q1) << "," << field(h.q.q3) << "," << h.final_evaluations << ","
       << field(h.final_median) << "\n";
  return hv.str();
}

std::string references_csv(const std::vector<ProblemReference>& references) {
  std::ostringstream refs;
  refs << "# Hypervolume reference point per problem, minimised indicator space.\n"
       << "# source: default_reference (benchmark) or derived (nadir of the union of all final\n"
       << "# fronts of the problem + 10% of their range); point: space-separated coordinates.\n"
       << "problem,source,objectives,point\n";
  for (const ProblemReference& pr : references)
    refs << pr.problem << "," << (pr.derived ? "derived" : "default_reference") << ","
         << join(pr.columns, " ") << ","
         << (pr.reference.empty() ? "NA" : vector_text(pr.reference)) << "\n";
  return refs.str();
}

}  // namespace gaitlab
