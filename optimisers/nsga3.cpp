#include "optimisers/nsga3.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.hpp"
#include "core/reference_directions.hpp"
#include "optimisers/operators.hpp"

namespace gaitlab {

bool Nsga3Options::valid(std::string* why) const {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (population != 0 && (population < 4 || population % 2 != 0))
    return fail("nsga3: population must be 0 (from the reference points) or even and >= 4, got " +
                std::to_string(population));
  if (divisions == 0 && inner_divisions != 0)
    return fail("nsga3: inner_divisions needs divisions (got divisions 0, inner_divisions " +
                std::to_string(inner_divisions) + ")");
  if (const std::string e = variation_error("nsga3", eta_c, p_c, eta_m, p_m); !e.empty())
    return fail(e);
  return true;
}

Nsga3::Nsga3(Nsga3Options options) : options_(std::move(options)) {
  std::string why;
  if (!options_.valid(&why)) throw InputError(why);
}

std::vector<Vector> Nsga3::reference_points(std::size_t m) const {
  if (m < 2)
    throw InputError("nsga3 needs at least 2 objectives, the problem has " + std::to_string(m));
  if (options_.divisions > 0) {
    constexpr std::size_t kLimit = 100000;
    const std::size_t h = das_dennis_count(m, options_.divisions);
    if (h > kLimit ||
        (options_.inner_divisions && das_dennis_count(m, options_.inner_divisions) > kLimit))
      throw InputError("nsga3: " + std::to_string(m) + " objectives with divisions " +
                       std::to_string(options_.divisions) + " give more than " +
                       std::to_string(kLimit) + " reference points");
    return two_layer_directions(m, options_.divisions, options_.inner_divisions);
  }
  if (options_.population == 0) return default_directions(m);
  // A population given without divisions: the largest lattice with at most that many points, so
  // every member can hold a niche (as MOEA/D sizes its weights).
  if (das_dennis_count(m, 1) > options_.population)
    throw InputError("nsga3: population " + std::to_string(options_.population) + " is below the " +
                     std::to_string(m) +
                     " reference points of the smallest lattice; give divisions");
  std::size_t p = 1;
  while (das_dennis_count(m, p + 1) <= options_.population) ++p;
  return das_dennis(m, p);
}

std::size_t Nsga3::population_for(std::size_t m) const {
  if (options_.population) return options_.population;
  const std::size_t h = reference_points(m).size();
  return std::max<std::size_t>(4, (h + 3) / 4 * 4);
}

Population Nsga3::initialise(const Problem& problem, const Vector& start,
                             const Evaluator& evaluator, Rng& rng) const {
  return evaluate_points(
      problem, evaluator,
      start_and_uniform(problem, start, population_for(problem.objectives().size()), rng, "nsga3"));
}

namespace {

// Part II's tournament: feasibility, then violation, then a coin.
std::size_t feasibility_tournament(const Population& pop, Rng& rng) {
  const std::size_t a = rng.below(pop.size()), b = rng.below(pop.size());
  const Evaluation &ea = pop[a].eval, &eb = pop[b].eval;
  if (ea.feasible != eb.feasible) return ea.feasible ? a : b;
  if (!ea.feasible && ea.violation != eb.violation) return ea.violation < eb.violation ? a : b;
  return rng.uniform() < 0.5 ? a : b;
}

// Perpendicular distance from point p to the line through the origin along w.
double perpendicular_distance(const Vector& p, const Vector& w, double w_norm2) {
  double dot = 0;
  for (std::size_t i = 0; i < p.size(); ++i) dot += p[i] * w[i];
  const double t = dot / w_norm2;
  double d2 = 0;
  for (std::size_t i = 0; i < p.size(); ++i) d2 += (p[i] - t * w[i]) * (p[i] - t * w[i]);
  return std::sqrt(d2);
}

}  // namespace

std::vector<std::size_t> nsga3_select(const std::vector<Fitness>& f,
                                      const std::vector<Vector>& references, std::size_t n,
                                      Rng& rng) {
  if (n > f.size()) throw std::logic_error("nsga3_select: n exceeds the candidates");
  const std::vector<Front> fronts = non_dominated_sort(f);
  std::vector<std::size_t> chosen;
  chosen.reserve(n);
  std::size_t l = 0;  // the front that does not fit
  for (; l < fronts.size() && chosen.size() + fronts[l].size() <= n; ++l)
    chosen.insert(chosen.end(), fronts[l].begin(), fronts[l].end());
  if (chosen.size() == n) return chosen;
  const Front& last = fronts[l];
  const std::size_t k = n - chosen.size();
  if (!f[last.front()].feasible) {  // equal violation, no usable objectives (see header)
    chosen.insert(chosen.end(), last.begin(), last.begin() + static_cast<std::ptrdiff_t>(k));
    return chosen;
  }

  // S_t = chosen + last; its feasible members carry the normalisation.
  std::vector<std::size_t> s = chosen;
  s.insert(s.end(), last.begin(), last.end());
  std::vector<std::size_t> feasible;
  for (std::size_t i : s)
    if (f[i].feasible) feasible.push_back(i);
  const std::size_t m = f[last.front()].f.size();
  if (references.empty() || references.front().size() != m)
    throw std::logic_error("nsga3_select: reference points of the wrong dimension");

  Vector ideal(m, std::numeric_limits<double>::infinity());
  for (std::size_t i : feasible)
    for (std::size_t j = 0; j < m; ++j) ideal[j] = std::min(ideal[j], f[i].f[j]);
  auto translated = [&](std::size_t i, std::size_t j) { return f[i].f[j] - ideal[j]; };

  // Extreme points: argmin over S_t of max_j f'_j / w_j, w = e_axis with 1e-6 elsewhere.
  Eigen::MatrixXd z(m, m);
  for (std::size_t axis = 0; axis < m; ++axis) {
    double best = std::numeric_limits<double>::infinity();
    std::size_t arg = feasible.front();
    for (std::size_t i : feasible) {
      double asf = -std::numeric_limits<double>::infinity();
      for (std::size_t j = 0; j < m; ++j)
        asf = std::max(asf, translated(i, j) / (j == axis ? 1.0 : 1e-6));
      if (asf < best) best = asf, arg = i;
    }
    for (std::size_t j = 0; j < m; ++j) z(long(axis), long(j)) = translated(arg, j);
  }
  Vector intercept(m, 0.0);
  bool degenerate = true;
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(z);
  if (lu.rank() == long(m)) {
    const Eigen::VectorXd a = lu.solve(Eigen::VectorXd::Ones(long(m)));
    degenerate = false;
    for (std::size_t j = 0; j < m; ++j) {
      intercept[j] = 1.0 / a(long(j));
      if (!std::isfinite(intercept[j]) || intercept[j] <= 1e-6) degenerate = true;
    }
  }
  if (degenerate) {
    // The nadir of S_t's first front, then of S_t, then 1.
    auto worst = [&](const std::vector<std::size_t>& members, std::size_t j) {
      double w = 0;
      for (std::size_t i : members)
        if (f[i].feasible) w = std::max(w, translated(i, j));
      return w;
    };
    for (std::size_t j = 0; j < m; ++j) {
      intercept[j] = worst(fronts[0], j);
      if (intercept[j] <= 1e-6) intercept[j] = worst(s, j);
      if (intercept[j] <= 1e-6) intercept[j] = 1.0;
    }
  }

  // Association of every member of S_t with its nearest reference line.
  std::vector<double> norm2(references.size());
  for (std::size_t r = 0; r < references.size(); ++r)
    for (double v : references[r]) norm2[r] += v * v;
  auto associate = [&](std::size_t i, std::size_t* ref, double* dist) {
    Vector p(m);
    for (std::size_t j = 0; j < m; ++j) p[j] = translated(i, j) / intercept[j];
    *dist = std::numeric_limits<double>::infinity();
    for (std::size_t r = 0; r < references.size(); ++r) {
      const double d = perpendicular_distance(p, references[r], norm2[r]);
      if (d < *dist) *dist = d, *ref = r;
    }
  };
  std::vector<std::size_t> niche(references.size(), 0);
  for (std::size_t i : chosen) {
    if (!f[i].feasible) continue;  // cannot be: feasible fronts come first
    std::size_t r = 0;
    double d = 0;
    associate(i, &r, &d);
    ++niche[r];
  }
  // F_l's members by reference point, each with its distance.
  std::vector<std::vector<std::pair<double, std::size_t>>> members(references.size());
  for (std::size_t i : last) {
    std::size_t r = 0;
    double d = 0;
    associate(i, &r, &d);
    members[r].push_back({d, i});
  }

  std::vector<bool> open(references.size(), true);
  while (chosen.size() < n) {
    std::size_t least = SIZE_MAX;
    for (std::size_t r = 0; r < references.size(); ++r)
      if (open[r]) least = std::min(least, niche[r]);
    std::vector<std::size_t> candidates;
    for (std::size_t r = 0; r < references.size(); ++r)
      if (open[r] && niche[r] == least) candidates.push_back(r);
    const std::size_t r = candidates[rng.below(candidates.size())];
    auto& pool = members[r];
    if (pool.empty()) {
      open[r] = false;
      continue;
    }
    std::size_t pick = 0;
    if (niche[r] == 0) {
      for (std::size_t q = 1; q < pool.size(); ++q)
        if (pool[q].first < pool[pick].first) pick = q;  // ties: the earlier (lower index)
    } else {
      pick = rng.below(pool.size());
    }
    chosen.push_back(pool[pick].second);
    pool.erase(pool.begin() + static_cast<std::ptrdiff_t>(pick));
    ++niche[r];
  }
  return chosen;
}

Population Nsga3::evolve(const Problem& problem, const Population& current,
                         const Evaluator& evaluator, Rng& rng) const {
  const std::vector<ObjectiveInfo> info = problem.objectives();
  const std::size_t n = population_for(info.size());
  if (current.size() != n)
    throw InputError("nsga3: population has " + std::to_string(current.size()) +
                     " individuals, this problem's is " + std::to_string(n));
  const std::vector<Vector> references = reference_points(info.size());
  const Vector lo = problem.lower(), hi = problem.upper();
  const std::vector<bool> integer = problem.integer();
  const double p_m = options_.p_m > 0.0 ? options_.p_m : 1.0 / double(problem.dimension());

  // The generation that reaches the evaluation budget breeds only what is left of it.
  const std::size_t n_offspring = std::min(n, evaluator.remaining());
  std::vector<Vector> offspring;
  offspring.reserve(n_offspring);
  while (offspring.size() < n_offspring) {
    const std::size_t a = feasibility_tournament(current, rng);
    const std::size_t b = feasibility_tournament(current, rng);
    auto [c1, c2] = sbx_children(current[a].x, current[b].x, lo, hi, integer, options_.eta_c,
                                 options_.p_c, options_.eta_m, p_m, rng);
    offspring.push_back(std::move(c1));
    if (offspring.size() < n_offspring) offspring.push_back(std::move(c2));
  }

  Population combined = parents_and_children(problem, evaluator, current, std::move(offspring));
  const std::vector<std::size_t> keep =
      nsga3_select(fitness_of(combined, info), references, n, rng);
  Population next;
  next.reserve(n);
  for (std::size_t i : keep) next.push_back(std::move(combined[i]));
  return next;
}

}  // namespace gaitlab
