#include "core/reference_directions.hpp"

#include <cstdint>
#include <string>

#include "core/error.hpp"

namespace gaitlab {

std::size_t das_dennis_count(std::size_t m, std::size_t p) {
  // C(m - 1 + p, p) as a running product: each step stays an integer.
  std::uint64_t c = 1;
  for (std::size_t i = 1; i <= p; ++i) {
    const std::uint64_t num = m - 1 + i;
    if (c > UINT64_MAX / num) return SIZE_MAX;
    c = c * num / i;
  }
  return c > SIZE_MAX ? SIZE_MAX : static_cast<std::size_t>(c);
}

std::vector<Vector> das_dennis(std::size_t m, std::size_t p) {
  if (m < 1) throw InputError("reference directions: need at least 1 objective");
  if (p < 1) throw InputError("reference directions: divisions must be >= 1");
  std::vector<Vector> out;
  out.reserve(das_dennis_count(m, p));
  // Compositions of p into m parts, recursively on the leading parts, smallest first.
  std::vector<std::size_t> parts(m, 0);
  auto fill = [&](auto&& self, std::size_t i, std::size_t left) -> void {
    if (i + 1 == m) {
      parts[i] = left;
      Vector w(m);
      for (std::size_t k = 0; k < m; ++k) w[k] = double(parts[k]) / double(p);
      out.push_back(std::move(w));
      return;
    }
    for (std::size_t v = 0; v <= left; ++v) {
      parts[i] = v;
      self(self, i + 1, left - v);
    }
  };
  fill(fill, 0, p);
  return out;
}

std::vector<Vector> two_layer_directions(std::size_t m, std::size_t p_outer, std::size_t p_inner) {
  std::vector<Vector> out = das_dennis(m, p_outer);
  if (p_inner == 0) return out;
  for (Vector w : das_dennis(m, p_inner)) {
    for (double& v : w) v = (1.0 / double(m) + v) / 2.0;
    out.push_back(std::move(w));
  }
  return out;
}

std::vector<Vector> default_directions(std::size_t m) {
  if (m < 2)
    throw InputError("reference directions need at least 2 objectives, got " + std::to_string(m));
  if (m == 2) return das_dennis(2, 99);
  if (m == 3) return das_dennis(3, 12);
  if (m == 4) return das_dennis(4, 8);
  if (m == 5) return das_dennis(5, 6);
  if (m <= 10) return two_layer_directions(m, 3, 2);
  return two_layer_directions(m, 2, 1);
}

}  // namespace gaitlab
