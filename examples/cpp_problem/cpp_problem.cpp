// A user-defined problem in one file, searched by gaitlab's NSGA-II through the installed library
// (find_package(gaitlab), CMakeLists.txt beside this file).
//
// The problem is Schaffer's first, widened to three variables: minimise
//   f1 = x0^2 + x1^2 + x2^2,   f2 = (x0 - 2)^2 + x1^2 + x2^2,   x in [-5, 5]^3.
// Its Pareto front is x0 in [0, 2], x1 = x2 = 0, i.e. f2 = (2 - sqrt(f1))^2, so the front's
// hypervolume against the reference (4.4, 4.4) is known exactly: 4.4^2 - (integral of
// (2 - sqrt(u))^2 over [0, 4]) = 19.36 - 8/3. The program prints how much of it NSGA-II covers.
//
// Usage: cpp_problem [THREADS]   (default 1; the output is bit-identical for any thread count)
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "analysis/indicators.hpp"  // nondominated, hypervolume
#include "core/evaluator.hpp"       // Evaluator: batches, threads
#include "core/problem.hpp"         // Problem: the interface a user problem implements
#include "core/rng.hpp"
#include "optimisers/nsga2.hpp"

namespace {

// Everything a problem must say: its name, box, objectives with senses and units, and a
// thread-safe evaluate (const, no shared mutable state: the Evaluator calls it from many threads).
class Schaffer3 : public gaitlab::Problem {
 public:
  std::string name() const override { return "schaffer3"; }
  std::size_t dimension() const override { return 3; }
  gaitlab::Vector lower() const override { return {-5.0, -5.0, -5.0}; }
  gaitlab::Vector upper() const override { return {5.0, 5.0, 5.0}; }
  std::vector<gaitlab::ObjectiveInfo> objectives() const override {
    return {{"f1", gaitlab::Sense::minimise, "1"}, {"f2", gaitlab::Sense::minimise, "1"}};
  }
  gaitlab::Evaluation evaluate(const gaitlab::Vector& x) const override {
    const double rest = x[1] * x[1] + x[2] * x[2];
    gaitlab::Evaluation e;
    e.objectives = {x[0] * x[0] + rest, (x[0] - 2.0) * (x[0] - 2.0) + rest};
    return e;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const unsigned threads = argc > 1 ? static_cast<unsigned>(std::atoi(argv[1])) : 1;
  if (threads == 0) {
    std::fprintf(stderr, "cpp_problem: THREADS must be a whole number >= 1\n");
    return 2;
  }
  const std::size_t population = 40, generations = 60;
  const std::uint64_t seed = 1;

  const Schaffer3 problem;
  gaitlab::Nsga2Options options;
  options.population = population;
  const gaitlab::Nsga2 nsga2(options);
  gaitlab::Evaluator evaluator(threads);
  gaitlab::Rng rng(seed);

  // What gaitlab's run driver (driver/run.hpp) does, minus its run folder and checkpoints.
  gaitlab::Population current = nsga2.initialise(problem, {}, evaluator, rng);
  for (std::size_t g = 0; g < generations; ++g)
    current = nsga2.evolve(problem, current, evaluator, rng);

  std::vector<gaitlab::Vector> points;
  for (const auto& individual : current)
    if (individual.eval.feasible)
      points.push_back(gaitlab::minimised(individual.eval, problem.objectives()));
  const std::vector<gaitlab::Vector> front = gaitlab::nondominated(points);
  const gaitlab::Vector reference{4.4, 4.4};
  const double hv = gaitlab::hypervolume(front, reference);
  const double true_hv = 4.4 * 4.4 - 8.0 / 3.0;

  std::printf("problem %s, nsga2 population %zu, %zu generations, seed %llu, threads %u\n",
              problem.name().c_str(), population, generations,
              static_cast<unsigned long long>(seed), threads);
  std::printf("evaluations %zu\n", evaluator.count());
  std::printf("front_size %zu\n", front.size());
  std::printf("hypervolume %.17g\n", hv);
  std::printf("true_front_hypervolume %.17g\n", true_hv);
  std::printf("covered %.6f\n", hv / true_hv);
  return 0;
}
