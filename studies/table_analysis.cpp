#include "studies/table_analysis.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "analysis/hypervolume.hpp"
#include "analysis/indicators.hpp"
#include "analysis/stats.hpp"
#include "core/pareto.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab {

namespace {

// The table's four figures of an individual in its problem's indicator space (GaitProblem:
// -speed, |lateral|, rotation, gyro), so GA and NSGA-II runs are compared on the same numbers.
Vector minimised4(const std::vector<IndicatorAxis>& axes, const Individual& ind) {
  Vector v(axes.size());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = axes[k].value(ind.eval);
  return v;
}
// The same with speed as measured (maximised).
Vector four(const std::vector<IndicatorAxis>& axes, const Individual& ind) {
  Vector v = minimised4(axes, ind);
  v[0] = -v[0];
  return v;
}
Vector minimised(const Vector& figures) {
  return {-figures[0], figures[1], figures[2], figures[3]};
}

std::size_t lower_median(const std::vector<double>& values) {
  std::vector<std::size_t> order(values.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](auto a, auto b) { return values[a] < values[b]; });
  return order[(order.size() - 1) / 2];  // lower median for even counts
}

}  // namespace

GaitMetrics::GaitMetrics(const Problem& p) {
  const auto names = p.metric_names();
  auto at = [&](const char* name) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end())
      throw std::logic_error(std::string("gait problem ") + p.name() + " has no metric " + name);
    return static_cast<std::size_t>(it - names.begin());
  };
  forward = at("forward_m");
  lateral = at("lateral_m");
  rotation = at("rotation_deg");
  gyro = at("gyro_deg");
  speed = at("speed_mps");
  fitness = at("fitness");
  slip = at("slip_ratio");
  support = at("support_ratio");
  unreachable = at("unreachable_updates");
  leg_contacts = at("leg_contact_steps");
  sector = at("max_sector_deg");
}

TableRow row_from(const std::string& outcome, const Vector& v, const GaitMetrics& m) {
  TableRow r;
  r.outcome = outcome;
  r.forward_m = v[m.forward];
  r.lateral_m = v[m.lateral];
  r.rotation_deg = v[m.rotation];
  r.gyro_deg = v[m.gyro];
  r.speed_mps = v[m.speed];
  r.fitness = v[m.fitness];
  r.slip_ratio = v[m.slip];
  r.support_ratio = v[m.support];
  r.unreachable_updates = v[m.unreachable];
  r.leg_contact_steps = v[m.leg_contacts];
  r.max_sector_deg = v[m.sector];
  r.left_sector = r.max_sector_deg > steve::kSectorHalfWidthDeg;
  r.fitness_q1 = r.fitness_q3 = r.fitness;
  r.speed_q1 = r.speed_q3 = r.speed_mps;
  r.slides = r.slip_ratio > kSlideLimit;
  return r;
}

TableRow seed_row(const std::string& outcome, const std::vector<OptimiseOutcome>& runs,
                  const std::vector<std::size_t>& over, std::size_t chosen, std::size_t first_seed,
                  const GaitMetrics& m) {
  auto metrics = [&](std::size_t i) -> const Vector& {
    return runs[i].run.population[runs[i].best].eval.metrics;
  };
  TableRow r = row_from(outcome, metrics(chosen), m);
  r.seed = first_seed + chosen;
  r.evaluations = runs[chosen].run.evaluations;
  std::vector<double> fit, speed;
  for (auto i : over) {
    fit.push_back(metrics(i)[m.fitness]);
    speed.push_back(metrics(i)[m.speed]);
  }
  const auto qf = quartiles(fit), qs = quartiles(speed);
  r.fitness_q1 = qf.q1;
  r.fitness_q3 = qf.q3;
  r.speed_q1 = qs.q1;
  r.speed_q3 = qs.q3;
  return r;
}

HonestAnalysis analyse_honest(const std::string& outcome, const std::string& gait,
                              const std::vector<OptimiseOutcome>& honest, const TableRow& untrained,
                              const std::vector<std::string>& constraints, std::size_t first_seed) {
  // The honest row: the fastest honest walk over the seeds. The question is how fast a walk can
  // go that meets the constraints, and the search is seed-bound (on the basic gait most seeds
  // stay with the preset's 40-unit swing; the fast walks swing ~110 units, a basin NSGA-II's
  // narrow integer variation seldom reaches). Every seed's speed is shown.
  HonestAnalysis h;
  const GaitMetrics m(*honest.front().problem);
  std::vector<std::size_t> ok;
  for (std::size_t i = 0; i < honest.size(); ++i) {
    h.evaluations += honest[i].run.evaluations;
    if (honest[i].has_best) ok.push_back(i);
  }
  HonestSummary& hs = h.summary;
  hs.gait = gait;
  hs.constraints = constraints;
  hs.untrained_speed = untrained.speed_mps;
  hs.target_factor = gait == "basic" ? 2.0 : 3.0;
  for (auto& run : honest) hs.seed_speeds.push_back(run.has_best ? run.best_value : NAN);
  h.row.outcome = outcome;
  if (!ok.empty()) {
    std::sort(ok.begin(), ok.end(),
              [&](auto x, auto y) { return honest[x].best_value < honest[y].best_value; });
    h.row = seed_row(outcome, honest, ok, ok.back(), first_seed, m);
    hs.speed_mps = h.row.speed_mps;
  }
  h.row.evaluations = honest.front().run.evaluations;
  h.row.feasible_seeds = ok.size();
  return h;
}

GaitAnalysis analyse_gait(const std::string& gait, const std::vector<OptimiseOutcome>& ga,
                          const std::vector<OptimiseOutcome>& nsga2,
                          const std::vector<OptimiseOutcome>& honest, const TableRow& untrained,
                          const std::vector<std::string>& constraints, std::size_t first_seed) {
  GaitAnalysis a;
  // Trained row: the thesis GA's run with the median best fitness.
  std::vector<double> best;
  for (const auto& run : ga) {
    if (!run.has_best) throw std::runtime_error("GA on " + gait + " found no feasible walk");
    best.push_back(run.best_value);
    a.evaluations += run.run.evaluations;
  }
  const GaitMetrics m(*ga.front().problem);
  std::vector<std::size_t> all(ga.size());
  std::iota(all.begin(), all.end(), 0);
  const std::size_t med = lower_median(best);
  a.trained = seed_row("trained_" + gait, ga, all, med, first_seed, m);
  a.trained_seed = first_seed + med;
  std::vector<double> speeds;
  for (const auto& run : ga) speeds.push_back(run.run.population[run.best].eval.metrics[m.speed]);
  const Interval ci = bootstrap_median_interval(speeds, 0.95, 10000, kTableBootstrapSeed);
  a.trained.speed_ci_lo = ci.lo;
  a.trained.speed_ci_hi = ci.hi;
  const std::size_t top = static_cast<std::size_t>(std::max_element(best.begin(), best.end()) -
                                                   best.begin());  // first of equals
  a.best = seed_row("best_trained_" + gait, ga, all, top, first_seed, m);
  a.best_seed = first_seed + top;

  // Past the thesis: NSGA-II on the four objectives, same rollout budget, same seeds.
  ParetoSummary& ps = a.pareto;
  ps.gait = gait;
  std::vector<double> hv_n, hv_g;
  std::vector<std::vector<Vector>> fronts;
  std::vector<Vector> refs;
  const Vector ga_row{a.trained.speed_mps, std::abs(a.trained.lateral_m), a.trained.rotation_deg,
                      a.trained.gyro_deg};
  for (std::size_t i = 0; i < nsga2.size(); ++i) {
    const auto& out = nsga2[i];
    a.evaluations += out.run.evaluations;
    ps.evaluations = out.run.evaluations;
    const Population nd = non_dominated_feasible(out.run.population, out.problem->objectives());
    const auto axes = out.problem->indicator_space(), ga_axes = ga[i].problem->indicator_space();
    std::vector<Vector> front, ga_pop;
    bool dominates = false, fitter = false;
    for (auto& ind : nd) {
      Vector f = four(axes, ind);
      dominates = dominates || (f[0] >= ga_row[0] && f[1] <= ga_row[1] && f[2] <= ga_row[2] &&
                                f[3] <= ga_row[3]);
      fitter = fitter || ind.eval.metrics[m.fitness] >= a.trained.fitness;
      // A front is a set: an individual NSGA-II kept twice (an unmutated copy) counts once.
      if (std::find(front.begin(), front.end(), f) != front.end()) continue;
      front.push_back(std::move(f));
      a.front.push_back(
          {first_seed + i, front.back(), ind.eval.metrics[m.fitness], ind.eval.metrics[m.slip]});
    }
    for (auto& ind : ga[i].run.population)
      if (ind.eval.feasible) ga_pop.push_back(four(ga_axes, ind));
    // One reference per seed for both sets: the nadir of their union + 10% of its range.
    std::vector<Vector> fmin, gmin;
    for (auto& f : front) fmin.push_back(minimised(f));
    for (auto& f : ga_pop) gmin.push_back(minimised(f));
    std::vector<Vector> all_min = fmin;
    all_min.insert(all_min.end(), gmin.begin(), gmin.end());
    const Vector ref = all_min.empty() ? Vector(4, 0.0) : nadir_reference(all_min);
    hv_n.push_back(fmin.empty() ? 0.0 : hypervolume(fmin, ref));
    hv_g.push_back(gmin.empty() ? 0.0 : hypervolume(gmin, ref));
    refs.push_back(ref);
    ps.dominating_seeds += dominates;
    ps.fitter_seeds += fitter;
    fronts.push_back(front);
  }
  ps.hv_nsga2 = quartiles(hv_n).median;
  ps.hv_ga = quartiles(hv_g).median;
  // Knee and fastest-no-worse points from the seed with the median NSGA-II hypervolume.
  const std::size_t hm = lower_median(hv_n);
  const auto& front = fronts[hm];
  ps.reference = refs[hm];
  ps.front_size = front.size();
  if (!front.empty()) {
    Vector ideal(4, INFINITY), nadir(4, -INFINITY);
    for (auto& f : front)
      for (std::size_t k = 0; k < 4; ++k) {
        const double v = minimised(f)[k];
        ideal[k] = std::min(ideal[k], v);
        nadir[k] = std::max(nadir[k], v);
      }
    double best_d = INFINITY;
    for (auto& f : front) {
      double d = 0;
      for (std::size_t k = 0; k < 4; ++k) {
        const double range = nadir[k] - ideal[k];
        const double z = range > 0 ? (minimised(f)[k] - ideal[k]) / range : 0.0;
        d += z * z;
      }
      if (d < best_d) best_d = d, ps.knee = f;
    }
    for (auto& f : front)
      if (f[2] <= ga_row[2] && f[3] <= ga_row[3] && (ps.fastest.empty() || f[0] > ps.fastest[0]))
        ps.fastest = f;
  }

  if (!honest.empty()) {
    auto h = analyse_honest("honest_" + gait, gait, honest, untrained, constraints, first_seed);
    a.honest = h.row;
    a.honest_summary = h.summary;
    a.evaluations += h.evaluations;
  }
  return a;
}

}  // namespace gaitlab
