#pragma once
// The optimiser plug-in point. An optimiser is a small value with options; it turns a problem and
// a population into the next population, one generation per call. The driver (driver/run.hpp) owns
// the budget, checkpoints and progress, so every optimiser gets resume and bit-identity for free.
#include <memory>
#include <string>
#include <vector>

#include "core/evaluator.hpp"
#include "core/problem.hpp"
#include "core/rng.hpp"

namespace gaitlab {

class Optimiser {
 public:
  virtual ~Optimiser() = default;
  virtual std::string name() const = 0;
  // InputError when this optimiser cannot run on `problem` (say, constraints it cannot honour).
  // The job calls it before it creates or writes anything, so a refused run leaves no trace.
  virtual void check(const Problem&) const {}
  // The first, evaluated population. `start` may be empty; otherwise a point to seed from.
  virtual Population initialise(const Problem& problem, const Vector& start,
                                const Evaluator& evaluator, Rng& rng) const = 0;
  // One generation. Evaluates only through `evaluator`.
  virtual Population evolve(const Problem& problem, const Population& current,
                            const Evaluator& evaluator, Rng& rng) const = 0;
  // True when the optimiser's own stopping rule is met (e.g. the thesis GA's fitness 10000).
  virtual bool done(const Problem&, const Population&) const { return false; }
};

}  // namespace gaitlab
