#pragma once
// Small helpers the benchmark problem files share (benchmarks/problems.cpp, wfg.cpp,
// constrained.cpp); not part of the public interface.
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/problem.hpp"

namespace gaitlab::bench_util {

// Names "<prefix><first + i>". Built without `"x" + std::to_string(i)`: inlined, that raises a
// false -Wrestrict in GCC 12 (core/problem.hpp's default variable_names() does so here).
inline std::vector<std::string> numbered(char prefix, std::size_t count, std::size_t first) {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < count; ++i) {
    std::string name = std::to_string(first + i);
    name.insert(name.begin(), prefix);
    names.push_back(name);
  }
  return names;
}

inline std::vector<ObjectiveInfo> dimensionless(std::size_t m) {
  std::vector<ObjectiveInfo> info;
  for (auto& name : numbered('f', m, 1)) info.push_back({name, Sense::minimise, "-"});
  return info;
}

inline void check_size(const std::string& name, const Vector& x, std::size_t n) {
  if (x.size() != n)
    throw InputError(name + ": expected " + std::to_string(n) + " decision variables, got " +
                     std::to_string(x.size()));
}

inline std::vector<double> linspace(double lo, double hi, std::size_t n) {
  std::vector<double> v;
  for (std::size_t i = 0; i < n; ++i)
    v.push_back(n == 1 ? lo : lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1));
  return v;
}

// The curve (t, phi(t)), t in [0, 1], both minimised: its non-dominated part is the set of t with
// phi(t) below phi on all of [0, t). It falls into pieces [a_j, b_j]; each b_j is a local minimum
// of phi and, for j > 0, a_j solves phi(a_j) = phi(b_{j-1}) and is itself excluded (weakly
// dominated by b_{j-1}). Found on a fine grid, then the ends are refined (problems.cpp).
struct Piece {
  double a, b;
};
std::vector<Piece> nondominated_pieces(const std::function<double(double)>& phi);
// `n` values uniformly spaced within each piece, pieces getting shares proportional to their
// length (largest remainder). The first piece is closed; later ones exclude their left end.
std::vector<double> sample_pieces(const std::vector<Piece>& pieces, std::size_t n);

}  // namespace gaitlab::bench_util
