#include "robots/steve/walk.hpp"

#include <toml++/toml.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>

#include "core/csv.hpp"
#include "core/error.hpp"
#include "core/paths.hpp"
#include "core/toml_guard.hpp"

namespace gaitlab::steve {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// A swing lifts the foot at least this much, so a very short swing still clears the ground.
constexpr double kMinLift = 0.01;  // m

double wrap_angle(double a) {
  return std::atan2(std::sin(a), std::cos(a));
}

int leg_of(const std::string& name, const std::string& full) {
  for (int i = 0; i < kLegCount; ++i)
    if (kLegNames[i] == name) return i;
  throw InputError("unknown leg '" + name + "' in parameter '" + full +
                   "' (valid: L1..L4, R1..R4)");
}

}  // namespace

std::vector<std::string> WalkParams::names() {
  std::vector<std::string> n{"speed", "direction", "turn_rate", "swing_duration"};
  for (auto& l : kLegNames) n.push_back("swing_duration." + l);
  for (auto& l : kLegNames) n.push_back("swing_start." + l);
  n.push_back("cycle_steps");
  for (auto& l : kLegNames) {
    n.push_back("start." + l + ".x");
    n.push_back("start." + l + ".y");
  }
  n.insert(n.end(), {"looking_distance", "walk_height", "ellipse_ratio"});
  return n;
}

namespace {
double* field(WalkParams& p, const std::string& name) {
  if (name == "speed") return &p.speed;
  if (name == "direction") return &p.direction;
  if (name == "turn_rate") return &p.turn_rate;
  if (name == "looking_distance") return &p.looking_distance;
  if (name == "walk_height") return &p.walk_height;
  if (name == "ellipse_ratio") return &p.ellipse_ratio;
  if (name == "cycle_steps") return &p.cycle_steps;
  const auto dot = name.find('.');
  if (dot != std::string::npos) {
    const std::string head = name.substr(0, dot);
    std::string rest = name.substr(dot + 1);
    if (head == "swing_duration") return &p.swing_duration[leg_of(rest, name)];
    if (head == "swing_start") return &p.swing_start[leg_of(rest, name)];
    if (head == "start") {
      const auto d2 = rest.find('.');
      if (d2 != std::string::npos) {
        const int leg = leg_of(rest.substr(0, d2), name);
        const std::string axis = rest.substr(d2 + 1);
        if (axis == "x") return &p.start[leg].x();
        if (axis == "y") return &p.start[leg].y();
      }
    }
  }
  std::string list;
  for (auto& n : WalkParams::names()) list += (list.empty() ? "" : ", ") + n;
  throw InputError("unknown walk parameter '" + name + "' (valid: " + list + ")");
}
}  // namespace

// "swing_duration" alone is the shared swing time: it sets every leg (and reads leg L1).
double WalkParams::get(const std::string& name) const {
  if (name == "swing_duration") return swing_duration[0];
  return *field(const_cast<WalkParams&>(*this), name);
}
void WalkParams::set(const std::string& name, double value) {
  if (name == "swing_duration")
    swing_duration.fill(value);
  else
    *field(*this, name) = value;
}

std::vector<std::string> WalkParams::problems() const {
  std::vector<std::string> out;
  for (auto& n : names())
    if (!std::isfinite(get(n))) out.push_back(n + " is not finite");
  // Range checks below skip non-finite values, already reported above.
  if (speed < 0) out.push_back("speed must be >= 0 m/s, got " + format_double(speed));
  if (walk_height <= 0)
    out.push_back("walk_height must be > 0 m, got " + format_double(walk_height));
  if (ellipse_ratio < 0)
    out.push_back("ellipse_ratio must be >= 0, got " + format_double(ellipse_ratio));
  if (cycle_steps < 2)
    out.push_back("cycle_steps must be >= 2 control steps, got " + format_double(cycle_steps));
  for (int i = 0; i < kLegCount; ++i) {
    if (swing_duration[i] <= 0 || swing_duration[i] >= kCycleUnits)
      out.push_back("swing_duration." + kLegNames[i] + " must be in (0, 360) cycle units, got " +
                    format_double(swing_duration[i]));
    if (swing_start[i] < 0 || swing_start[i] >= kCycleUnits)
      out.push_back("swing_start." + kLegNames[i] + " must be in [0, 360) cycle units, got " +
                    format_double(swing_start[i]));
  }
  return out;
}

bool WalkParams::valid(std::string* why) const {
  const auto p = problems();
  if (!p.empty() && why) *why = p.front();
  return p.empty();
}

std::string gait_directory() {
  return source_path("robots/steve/gaits");
}

std::vector<std::string> gait_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (auto& e : std::filesystem::directory_iterator(gait_directory(), ec))
    if (e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

WalkParams load_walk_params(const std::string& path, const WalkParams* base) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw InputError("walk parameters '" + path + "': not a file (a folder?)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("walk parameters '" + path + "': cannot read (no such file?)");
  std::stringstream text;
  text << in.rdbuf();
  return parse_walk_params(text.str(), path, base);
}

WalkParams parse_walk_params(const std::string& text, const std::string& path,
                             const WalkParams* base) {
  if (const auto why = toml_unsafe_text(text); !why.empty())
    throw InputError("walk parameters '" + path + "': " + why);
  toml::table t;
  try {
    t = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << "walk parameters '" << path << "': " << e.description() << " (line "
      << e.source().begin.line << ")";
    throw InputError(m.str());
  }
  WalkParams p = base ? *base : WalkParams{};
  auto number = [&](const toml::node& n, const std::string& key) {
    if (auto v = n.value<double>()) return *v;
    throw InputError("walk parameters '" + path + "': '" + key + "' must be a number");
  };
  // Scalars; angles are in degrees in files (and at the CLI), radians inside.
  const std::map<std::string, std::pair<std::string, double>> scalars{
      {"speed", {"speed", 1.0}},
      {"direction_deg", {"direction", kDeg}},
      {"turn_rate_deg", {"turn_rate", kDeg}},
      {"looking_distance", {"looking_distance", 1.0}},
      {"walk_height", {"walk_height", 1.0}},
      {"ellipse_ratio", {"ellipse_ratio", 1.0}},
      {"cycle_steps", {"cycle_steps", 1.0}}};
  std::vector<std::string> bad;  // every bad field, reported together
  for (auto& [key, node] : t) {
    const std::string k(key.str());
    try {
      if (k == "name") {
        if (auto s = node.value<std::string>()) p.gait = *s;
        continue;
      }
      if (k == "description") continue;
      if (auto it = scalars.find(k); it != scalars.end()) {
        p.set(it->second.first, number(node, k) * it->second.second);
      } else if (k == "swing_duration" && node.is_number()) {
        p.swing_duration.fill(number(node, k));
      } else if ((k == "swing_duration" || k == "swing_start") && node.is_table()) {
        for (auto& [leg, v] : *node.as_table())
          p.set(k + "." + std::string(leg.str()), number(v, k + "." + std::string(leg.str())));
      } else if (k == "start" && node.is_table()) {
        for (auto& [leg, v] : *node.as_table()) {
          const std::string name = "start." + std::string(leg.str());
          auto* arr = v.as_array();
          if (!arr || arr->size() != 2)
            throw InputError("walk parameters '" + path + "': '" + name + "' must be [x, y] in m");
          p.set(name + ".x", number(*arr->get(0), name));
          p.set(name + ".y", number(*arr->get(1), name));
        }
      } else {
        throw InputError("walk parameters '" + path + "': unknown key '" + k +
                         "' (valid: name, description, speed, direction_deg, turn_rate_deg, "
                         "swing_duration, swing_start, cycle_steps, start, looking_distance, "
                         "walk_height, ellipse_ratio)");
      }
    } catch (const InputError& e) {
      bad.push_back(e.what());
    }
  }
  for (auto& problem : p.problems()) bad.push_back(problem);
  if (!bad.empty()) {
    std::string msg = "walk parameters '" + path + "': ";
    for (std::size_t i = 0; i < bad.size(); ++i) {
      std::string m = bad[i];
      const std::string prefix = "walk parameters '" + path + "': ";
      if (m.rfind(prefix, 0) == 0) m = m.substr(prefix.size());
      msg += (i ? "; " : "") + m;
    }
    throw InputError(msg);
  }
  return p;
}

WalkParams gait_preset(const std::string& name, const SteveModel& model) {
  const std::string path = gait_directory() + "/" + name + ".toml";
  if (!std::filesystem::exists(path)) {
    std::string list;
    for (auto& n : gait_names()) list += (list.empty() ? "" : ", ") + n;
    throw InputError("unknown gait '" + name + "' (valid: " + list + ")");
  }
  // Start coordinates default to the standing foot points, so a preset may leave them out.
  WalkParams base;
  for (int i = 0; i < kLegCount; ++i)
    base.start[i] = leg_to_body(model.leg(i), kStandingFootLeg).head<2>();
  return load_walk_params(path, &base);
}

namespace {
// A double as TOML text: format_double's shortest exact text, which for a whole number is digits
// alone and so reads back as a TOML integer. Past 2^53 such an integer need not equal a double
// (toml++ then refuses it as a number: looking_distance = -9223372036854770000), past 2^63 it
// does not parse; there it gets a ".0" and reads back as the float it is (both found by
// params_fuzz).
std::string toml_double(double v) {
  std::string t = format_double(v);
  if (std::abs(v) >= 9007199254740992.0 && t.find_first_of(".eEni") == std::string::npos) t += ".0";
  return t;
}
}  // namespace

std::string to_toml(const WalkParams& p) {
  std::ostringstream o;
  o << "# gaitlab walk parameters: SI units, angles in degrees (keys ending _deg), phases and\n"
       "# durations in cycle units (1/360 of a leg cycle of cycle_steps control steps, 5/720 s "
       "each).\n";
  // Escaped by toml++ (a name holding a quote or a newline must read back; found by params_fuzz).
  o << toml::toml_formatter(toml::table{{"name", p.gait}}, toml::format_flags::none) << "\n";
  o << "speed = " << toml_double(p.speed) << "  # m/s\n";
  o << "direction_deg = " << toml_double(p.direction / kDeg) << "\n";
  o << "turn_rate_deg = " << toml_double(p.turn_rate / kDeg) << "  # deg/s\n";
  o << "looking_distance = " << toml_double(p.looking_distance) << "  # m\n";
  o << "walk_height = " << toml_double(p.walk_height) << "  # m\n";
  o << "ellipse_ratio = " << toml_double(p.ellipse_ratio) << "\n";
  o << "cycle_steps = " << toml_double(p.cycle_steps) << "  # control steps per leg cycle\n";
  o << "\n[swing_duration]  # cycle units\n";
  for (int i = 0; i < kLegCount; ++i)
    o << kLegNames[i] << " = " << toml_double(p.swing_duration[i]) << "\n";
  o << "\n[swing_start]  # cycle units\n";
  for (int i = 0; i < kLegCount; ++i)
    o << kLegNames[i] << " = " << toml_double(p.swing_start[i]) << "\n";
  o << "\n[start]  # [x, y] in the body frame, m\n";
  for (int i = 0; i < kLegCount; ++i)
    o << kLegNames[i] << " = [" << toml_double(p.start[i].x()) << ", "
      << toml_double(p.start[i].y()) << "]\n";
  return o.str();
}

bool in_sector(const LegGeometry& leg, const Eigen::Vector3d& p_body) {
  const Eigen::Vector3d d = p_body - leg.mount;
  const double az = std::atan2(d.y(), d.x());
  return std::abs(wrap_angle(az - leg.psi)) <= kSectorHalfWidth + 1e-12;
}

namespace {

bool point_valid(const LegGeometry& leg, const Eigen::Vector3d& p_body) {
  return in_sector(leg, p_body) && leg_ik(leg, body_to_leg(leg, p_body)).has_value();
}

// Moves an invalid point onto its sector's boundary (keeping its distance from the hip), then
// along the boundary ray to the nearest radius IK reaches. Returns false when none does.
bool move_to_valid(const LegGeometry& leg, Eigen::Vector3d& p, int& moves) {
  if (point_valid(leg, p)) return true;
  ++moves;
  Eigen::Vector3d d = p - leg.mount;
  double az = std::atan2(d.y(), d.x());
  const double off = wrap_angle(az - leg.psi);
  if (std::abs(off) > kSectorHalfWidth) az = leg.psi + std::copysign(kSectorHalfWidth, off);
  const double r0 = d.head<2>().norm();
  auto at = [&](double r) {
    return Eigen::Vector3d(leg.mount.x() + r * std::cos(az), leg.mount.y() + r * std::sin(az),
                           p.z());
  };
  // Search outwards from the original radius in 1 mm steps, nearer radii first.
  for (int k = 0; k <= 300; ++k) {
    for (double r : {r0 + 1e-3 * k, r0 - 1e-3 * k}) {
      if (r <= 0) continue;
      const Eigen::Vector3d q = at(r);
      if (point_valid(leg, q)) {
        p = q;
        return true;
      }
    }
  }
  return false;
}

// Below this |turn_rate| (rad/s) a walk is straight: no turning centre.
constexpr double kStraight = 1e-12;

// Eq. (14), body-frame velocity of a ground-fixed point: the inverse of the body's planar
// motion, p' = -v - omega z x p.
Eigen::Vector3d stance_rate(const WalkParams& w, const Eigen::Vector3d& p) {
  const Eigen::Vector3d v(w.speed * std::cos(w.direction), w.speed * std::sin(w.direction), 0);
  return -v - w.turn_rate * Eigen::Vector3d(-p.y(), p.x(), 0);
}

// Where the stance motion takes a foot from `from` in `seconds`. Straight: -v t. Turning, circle:
// the arc about the turning centre (thesis and circle). Turning, twist: gaitlab's earlier closed
// form of a constant planar twist (exact rotation, then the translation rotated along): the same
// circle, computed differently, kept so that RotationPath::twist reproduces the earlier walks.
Eigen::Vector3d advance(const WalkParams& w, RotationPath path, const Eigen::Vector3d& from,
                        double seconds) {
  if (path != RotationPath::twist) {
    if (const auto centre = turning_centre(w))
      return arc_point(*centre, from, -arc_angle(w.turn_rate, seconds));
  }
  const double a = -w.turn_rate * seconds;
  const Eigen::Vector2d v(w.speed * std::cos(w.direction), w.speed * std::sin(w.direction));
  Eigen::Vector2d p = Eigen::Rotation2Dd(a) * from.head<2>();
  // Translation part: -\int_0^T R(-w (T - s)) v ds.
  Eigen::Vector2d shift;
  if (std::abs(w.turn_rate) < kStraight) {
    shift = -v * seconds;
  } else {
    const double wt = w.turn_rate;
    // \int_0^T R(-wt s) ds = [[sin(wT)/w, (cos(wT)-1)/w], [(1-cos(wT))/w, sin(wT)/w]] with sign.
    const double s = std::sin(wt * seconds) / wt, c = (1 - std::cos(wt * seconds)) / wt;
    Eigen::Matrix2d m;
    m << s, c, -c, s;
    shift = -(m * v);
  }
  return Eigen::Vector3d(p.x() + shift.x(), p.y() + shift.y(), from.z());
}

// Start, middle and stop of the stance path are inside the sector and reachable.
bool stance_path_valid(const LegGeometry& leg, const WalkParams& w, RotationPath path,
                       const Eigen::Vector3d& start, double seconds) {
  return point_valid(leg, start) && point_valid(leg, advance(w, path, start, 0.5 * seconds)) &&
         point_valid(leg, advance(w, path, start, seconds));
}

// Translations tried for a stance path, nearest first: a 2 mm grid within kMaxShift.
constexpr double kMaxShift = 0.04;  // m, as far as the start-coordinate genes reach
const std::vector<Eigen::Vector2d>& shift_offsets() {
  static const std::vector<Eigen::Vector2d> offsets = [] {
    std::vector<Eigen::Vector2d> v;
    const int n = static_cast<int>(std::lround(kMaxShift / 2e-3));
    for (int i = -n; i <= n; ++i)
      for (int j = -n; j <= n; ++j) {
        const Eigen::Vector2d o(2e-3 * i, 2e-3 * j);
        if ((i != 0 || j != 0) && o.norm() <= kMaxShift + 1e-12) v.push_back(o);
      }
    // Stable order: by length, then angle, so the choice never depends on the sort algorithm.
    std::stable_sort(v.begin(), v.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
      const double na = a.squaredNorm(), nb = b.squaredNorm();
      if (na != nb) return na < nb;
      return std::atan2(a.y(), a.x()) < std::atan2(b.y(), b.x());
    });
    return v;
  }();
  return offsets;
}

}  // namespace

Eigen::Vector2d thesis_rotate(const Eigen::Vector2d& a, double theta) {
  const double r = a.norm(), bearing = std::atan2(a.x(), a.y());
  return {r * std::sin(theta + bearing), r * std::cos(theta + bearing)};
}

std::vector<Eigen::Vector2d> thesis_line_circle(const Eigen::Vector2d& point, double theta,
                                                double r) {
  const double x = point.x(), y = point.y();
  if (std::abs(std::sin(theta)) < 1e-12) {  // along +-y: x = const
    const double d = r * r - x * x;
    if (d < 0) return {};
    if (d == 0) return {{x, 0.0}};
    return {{x, std::sqrt(d)}, {x, -std::sqrt(d)}};
  }
  const double m = std::cos(theta) / std::sin(theta);  // (15)
  const double c = y - m * x;                          // (16)
  const double disc = r * r * (1 + m * m) - c * c;
  if (disc < 0) return {};
  const double root = std::sqrt(disc), den = 1 + m * m;
  auto at = [&](double sign) {
    return Eigen::Vector2d((-m * c + sign * root) / den,
                           (c + sign * m * root) / den);  // (17), (18)
  };
  if (disc == 0) return {at(1.0)};
  return {at(1.0), at(-1.0)};
}

RotationPath parse_rotation_path(const std::string& name, const std::string& flag) {
  if (name == "circle") return RotationPath::circle;
  if (name == "twist") return RotationPath::twist;
  if (name == "thesis") return RotationPath::thesis;
  throw InputError(flag + " must be thesis, circle or twist, got '" + name + "'");
}

double arc_angle(double turn_rate, double seconds) {
  return turn_rate * seconds;
}

std::optional<Eigen::Vector2d> turning_centre(const WalkParams& p) {
  if (std::abs(p.turn_rate) < kStraight) return std::nullopt;
  const Eigen::Vector2d v(p.speed * std::cos(p.direction), p.speed * std::sin(p.direction));
  return Eigen::Vector2d(-v.y(), v.x()) / p.turn_rate;
}

Eigen::Vector3d arc_point(const Eigen::Vector2d& centre, const Eigen::Vector3d& from,
                          double theta) {
  const Eigen::Vector2d q = centre + Eigen::Rotation2Dd(theta) * (from.head<2>() - centre);
  return {q.x(), q.y(), from.z()};
}

std::vector<double> line_circle(const Eigen::Vector2d& a, const Eigen::Vector2d& d,
                                const Eigen::Vector2d& c, double r) {
  const Eigen::Vector2d f = a - c;
  const double b = d.dot(f);
  const double disc = b * b - (f.squaredNorm() - r * r);
  // The tolerance keeps the intersection at a point that lies on the circle by construction
  // (the planner's first radius passes through the start coordinate) against rounding.
  if (disc < -1e-12) return {};
  if (disc <= 1e-12) return {-b};
  const double root = std::sqrt(disc);
  return {-b - root, -b + root};
}

std::optional<double> grow_radius(double r0, double step, int steps,
                                  const std::function<bool(double)>& valid) {
  for (int k = 0; k <= steps; ++k)
    if (const double r = r0 + k * step; valid(r)) return r;
  return std::nullopt;
}

LegPlan plan_leg(const LegGeometry& leg, const WalkParams& p, int i, double unit_time,
                 RotationPath path) {
  LegPlan plan;
  const double cycle_unit = p.cycle_unit_time(unit_time);
  const double stance_s = (kCycleUnits - p.swing_duration[i]) * cycle_unit;
  const Eigen::Vector3d c(p.start[i].x(), p.start[i].y(), -p.walk_height);
  const auto centre = turning_centre(p);
  bool fits = false;
  if (centre && path != RotationPath::twist) {
    // The rotation procedure (walk.hpp): the arc of angle theta about C, centred where the leg's
    // search line meets the circle of radius r, grown from the start coordinate's own radius
    // until start, middle and stop are valid. The search line runs along psi through the mount
    // (thesis) or through the start coordinate (circle).
    const Eigen::Vector2d C = *centre;
    const double theta = arc_angle(p.turn_rate, stance_s);
    const Eigen::Vector2d line(std::cos(leg.psi), std::sin(leg.psi));
    const double r0 = (c.head<2>() - C).norm();
    // The arc's start for a search line through `through` and radius r (thesis: only a root on
    // the leg's side of the mount, whose bearing lies in its sector).
    auto arc_start = [&](const Eigen::Vector2d& through, bool thesis,
                         double r) -> std::optional<Eigen::Vector3d> {
      std::vector<double> s = line_circle(through, line, C, r);
      if (thesis) std::erase_if(s, [](double v) { return v <= 0.0; });
      if (s.empty()) return std::nullopt;
      // The intersection nearest the start coordinate: the one that moves on as r grows.
      double at = std::abs(s.front()) <= std::abs(s.back()) ? s.front() : s.back();
      if (thesis) {
        const Eigen::Vector2d from_start = through - c.head<2>();
        auto gap = [&](double v) { return (from_start + v * line).norm(); };
        at = gap(s.front()) <= gap(s.back()) ? s.front() : s.back();
      }
      const Eigen::Vector3d mid(through.x() + at * line.x(), through.y() + at * line.y(), c.z());
      // Half the arc ahead of the middle (against the stance motion), plus the looking distance
      // as arc length; a foot on the centre itself stays put.
      const double ahead = r > 1e-9 ? std::copysign(p.looking_distance / r, p.turn_rate) : 0.0;
      return arc_point(C, mid, 0.5 * theta + ahead);
    };
    const bool thesis = path == RotationPath::thesis;
    const Eigen::Vector2d through = thesis ? Eigen::Vector2d(leg.mount.head<2>()) : c.head<2>();
    const int steps = static_cast<int>(std::lround(kRadiusReach / kRadiusStep));
    const auto r = grow_radius(r0, kRadiusStep, steps, [&](double radius) {
      const auto s = arc_start(through, thesis, radius);
      return s && stance_path_valid(leg, p, path, *s, stance_s);
    });
    fits = r.has_value();
    // r0's circle passes through the start coordinate, so the line through it meets it: the
    // fallback when no radius worked (or, thesis, the sector's middle line misses r0's circle).
    const auto found = fits ? arc_start(through, thesis, *r) : std::optional<Eigen::Vector3d>();
    plan.start = found ? *found : arc_start(c.head<2>(), false, r0).value();
    plan.radius_steps = fits ? static_cast<int>(std::lround((*r - r0) / kRadiusStep)) : -1;
  } else {
    // The leg looks for its start point half a stride ahead of its start coordinate (against
    // the stance motion), so the stance straddles the start coordinate whatever the speed, plus
    // the looking distance, which shifts the whole stance forward (> 0) or back (< 0).
    const Eigen::Vector3d rate = -stance_rate(p, c);
    const Eigen::Vector3d ahead = rate.norm() > 1e-12 ? Eigen::Vector3d(rate.normalized()) : rate;
    plan.start = c + (0.5 * rate.norm() * stance_s + p.looking_distance) * ahead;
    fits = stance_path_valid(leg, p, path, plan.start, stance_s);
  }
  plan.stop = advance(p, path, plan.start, stance_s);
  // Past the thesis: before moving single points (which shortens this leg's stride, so its foot
  // moves slower than the others' and the feet slide), try translating the whole stance path by
  // the smallest offset that makes it valid. Every stance foot then keeps the commanded rate.
  if (!fits) {
    // Offsets mirror for right-side legs, so a symmetric gait stays symmetric.
    const double side = leg.mount.y() < 0 ? -1.0 : 1.0;
    for (const Eigen::Vector2d& o : shift_offsets()) {
      const Eigen::Vector3d s = plan.start + Eigen::Vector3d(o.x(), side * o.y(), 0);
      if (stance_path_valid(leg, p, path, s, stance_s)) {
        plan.shift = s - plan.start;
        plan.start = s;
        plan.stop = advance(p, path, s, stance_s);
        fits = true;
        break;
      }
    }
  }
  plan.stance_units = kCycleUnits - p.swing_duration[i];
  if (!fits) {
    // Thesis Figure 9: an invalid start point moves onto the sector boundary and along it.
    const bool ok_start = move_to_valid(leg, plan.start, plan.moves);
    // Past the thesis: the stance then runs at the commanded rate for as long as the path stays
    // valid and the leg lifts off early (a longer swing), instead of the thesis's moved stop
    // point, which makes this foot slower than the others, so the feet slide.
    int units = static_cast<int>(std::floor(plan.stance_units));
    while (ok_start && units >= 1 &&
           !stance_path_valid(leg, p, path, plan.start, units * cycle_unit))
      --units;
    if (ok_start && units >= 1) {
      plan.stance_units = units;
      plan.stop = advance(p, path, plan.start, units * cycle_unit);
    } else {
      plan.stop = advance(p, path, plan.start, stance_s);
      const bool ok_stop = move_to_valid(leg, plan.stop, plan.moves);
      plan.valid = ok_start && ok_stop;
      plan.correction = plan.stop - advance(p, path, plan.start, stance_s);
    }
  }
  if (centre && path != RotationPath::twist)
    plan.path_radius = (plan.start.head<2>() - *centre).norm();
  return plan;
}

namespace {

// One leg's top-view footprint: a rectangle from `from` along unit `dir`, `length` long,
// kLegHalfWidth either side of the axis.
struct Footprint {
  Eigen::Vector2d from, dir;
  double length;
};

// Separating-axis test of two such rectangles: they intersect unless one of their four edge
// normals separates their projections.
bool intersect(const Footprint& a, const Footprint& b) {
  auto corners = [](const Footprint& f) {
    const Eigen::Vector2d n(-f.dir.y(), f.dir.x());
    const Eigen::Vector2d e = f.from + f.length * f.dir;
    return std::array<Eigen::Vector2d, 4>{f.from + kLegHalfWidth * n, f.from - kLegHalfWidth * n,
                                          e + kLegHalfWidth * n, e - kLegHalfWidth * n};
  };
  const auto ca = corners(a), cb = corners(b);
  for (const Eigen::Vector2d& axis : {a.dir, Eigen::Vector2d(-a.dir.y(), a.dir.x()), b.dir,
                                      Eigen::Vector2d(-b.dir.y(), b.dir.x())}) {
    double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
    for (auto& c : ca) amin = std::min(amin, c.dot(axis)), amax = std::max(amax, c.dot(axis));
    for (auto& c : cb) bmin = std::min(bmin, c.dot(axis)), bmax = std::max(bmax, c.dot(axis));
    if (amax < bmin || bmax < amin) return false;
  }
  return true;
}

// A leg's footprint with its foot at `foot` (body frame): from the mount towards the foot, to
// the farther of the foot sphere's rim and the knee; none for a foot on the yaw axis.
std::optional<Footprint> footprint(const LegGeometry& leg, const Eigen::Vector3d& foot) {
  const Eigen::Vector2d d = (foot - leg.mount).head<2>();
  const double r = d.norm();
  if (r < 1e-9) return std::nullopt;
  double reach = r + kFootRadiusM;
  // The knee may stand out beyond the foot (tibia slanting inwards): L1 + L2 cos(hip pitch).
  if (auto q = leg_ik(leg, body_to_leg(leg, foot)))
    reach = std::max(reach, leg.coxa + leg.femur * std::cos((*q)[kHipPitch]));
  return Footprint{leg.mount.head<2>(), d / r, reach};
}

// Footprints along a leg's planned stance path (as WalkController::step runs it: the stance
// motion from the start point plus the linearly spread correction).
std::vector<Footprint> swept_footprints(const LegGeometry& leg, const WalkParams& p,
                                        RotationPath path, const LegPlan& plan, double unit_time) {
  const double seconds = plan.stance_units * p.cycle_unit_time(unit_time);
  const double travel = (stance_rate(p, plan.start).norm() * seconds) + plan.correction.norm();
  const int n = std::max(1, static_cast<int>(std::ceil(travel / 5e-3)));
  std::vector<Footprint> out;
  for (int k = 0; k <= n; ++k) {
    const double f = static_cast<double>(k) / n;
    const Eigen::Vector3d foot = advance(p, path, plan.start, f * seconds) + f * plan.correction;
    if (auto f = footprint(leg, foot)) out.push_back(*f);
  }
  return out;
}

}  // namespace

std::vector<std::pair<int, int>> overlapping_now(
    const SteveModel& model, const std::array<Eigen::Vector3d, kLegCount>& feet) {
  std::array<std::optional<Footprint>, kLegCount> f;
  for (int i = 0; i < kLegCount; ++i) f[i] = footprint(model.leg(i), feet[i]);
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < kLegCount; ++a)
    for (int b = a + 1; b < kLegCount; ++b)
      if (f[a] && f[b] && intersect(*f[a], *f[b])) out.emplace_back(a, b);
  return out;
}

std::vector<std::pair<int, int>> overlapping_legs(const SteveModel& model, const WalkParams& p,
                                                  const std::array<LegPlan, kLegCount>& plans,
                                                  double unit_time, RotationPath path) {
  std::array<std::vector<Footprint>, kLegCount> swept;
  std::array<Eigen::AlignedBox2d, kLegCount> box;
  for (int i = 0; i < kLegCount; ++i) {
    swept[i] = swept_footprints(model.leg(i), p, path, plans[i], unit_time);
    for (auto& f : swept[i]) {
      box[i].extend(f.from);
      box[i].extend(f.from + f.length * f.dir);
    }
    box[i] = Eigen::AlignedBox2d(box[i].min().array() - kLegHalfWidth,
                                 box[i].max().array() + kLegHalfWidth);
  }
  std::vector<std::pair<int, int>> out;
  for (int a = 0; a < kLegCount; ++a)
    for (int b = a + 1; b < kLegCount; ++b) {
      if (!box[a].intersects(box[b])) continue;
      bool hit = false;
      for (std::size_t i = 0; i < swept[a].size() && !hit; ++i)
        for (std::size_t j = 0; j < swept[b].size() && !hit; ++j)
          hit = intersect(swept[a][i], swept[b][j]);
      if (hit) out.emplace_back(a, b);
    }
  return out;
}

WalkController::WalkController(const SteveModel& model, const WalkParams& params, double unit_time,
                               const std::array<LegPlan, kLegCount>* plans, RotationPath path)
    : model_(model), p_(params), unit_time_(unit_time), path_(path) {
  std::string why;
  if (!params.valid(&why)) throw InputError("walk parameters: " + why);
  for (int i = 0; i < kLegCount; ++i) {
    plans_[i] = plans ? (*plans)[i] : plan_leg(model.leg(i), p_, i, unit_time, path_);
    // The walk starts mid-cycle, as if it had always been walking: a leg in stance at unit 0
    // stands where its planned stance puts it at that phase, a leg in swing at its stop point
    // (it lifts off from there at the first step).
    const double phase = std::fmod(kCycleUnits - p_.swing_start[i], kCycleUnits);
    const double stance_units = plans_[i].stance_units;
    stance_[i] = true;
    planned_[i] = true;
    if (!in_stance(i, phase)) {
      raw_[i] = plans_[i].stop;
      foot_[i] = plans_[i].stop;
      stance_elapsed_[i] = stance_units;
    } else {
      stance_elapsed_[i] = phase - p_.swing_duration[i];
      raw_[i] =
          advance(p_, path_, plans_[i].start, stance_elapsed_[i] * p_.cycle_unit_time(unit_time));
      foot_[i] = raw_[i] + plans_[i].correction * (stance_elapsed_[i] / stance_units);
    }
    liftoff_[i] = foot_[i];
  }
  // A planned path whose footprint overlaps a neighbour's is invalid (the eq. (12) check).
  overlaps_ = overlapping_legs(model, p_, plans_, unit_time, path_);
  for (auto [a, b] : overlaps_) plans_[a].valid = plans_[b].valid = false;
}

bool WalkController::in_stance(int leg, double phase) const {
  const double begin = p_.swing_duration[leg];
  return phase >= begin && phase < begin + plans_[leg].stance_units;
}

std::array<Eigen::Vector3d, kLegCount> WalkController::initial_angles() const {
  std::array<Eigen::Vector3d, kLegCount> q;
  for (int i = 0; i < kLegCount; ++i) {
    const auto& leg = model_.leg(i);
    // A huge speed or stride overflows the stride plan to NaN; say so, not "(nan, nan) m".
    if (!foot_[i].allFinite())
      throw InputError("walk parameters give leg " + leg.name +
                       " no finite initial foot point (speed " + format_double(p_.speed) +
                       " m/s, walk height " + format_double(p_.walk_height) + " m)");
    auto a = leg_ik(leg, body_to_leg(leg, foot_[i]));
    if (!a)
      throw InputError("initial foot point of leg " + leg.name + " (" +
                       format_double(foot_[i].x()) + ", " + format_double(foot_[i].y()) +
                       ") m is out of reach at walk height " + format_double(p_.walk_height) +
                       " m");
    q[i] = *a;
  }
  return q;
}

void WalkController::step(const std::array<Eigen::Vector3d, kLegCount>& measured,
                          std::array<Eigen::Vector3d, kLegCount>& target) {
  // Cycle units per control step: 1 at the default 360-step cycle.
  const double per_step = kCycleUnits / p_.cycle_steps;
  const double u = std::fmod(static_cast<double>(unit_) * per_step, kCycleUnits);
  for (int i = 0; i < kLegCount; ++i) {
    const auto& leg = model_.leg(i);
    const LegPlan& plan = plans_[i];
    const double swing = p_.swing_duration[i];
    // Cycle units since this leg's swing began, in [0, 360).
    const double phase = std::fmod(u - p_.swing_start[i] + kCycleUnits, kCycleUnits);
    std::optional<Eigen::Vector3d> q;  // joint targets of this step's foot point, if reachable
    if (!in_stance(i, phase)) {
      if (stance_[i]) {
        // Lift-off: the swing starts where the foot really is (FK of the joint sensors).
        liftoff_[i] = foot_body(leg, measured[i]);
        stance_[i] = false;
      }
      // Semi-ellipse from lift-off to the start point, eq. (13): horizontal progress
      // (1 - cos(pi s))/2, lift b sin(pi s) with b = ratio x half the chord.
      // A leg that lifted off early swings from then on: its swing spans the rest of the cycle.
      const double swung =
          std::fmod(phase - swing - plan.stance_units + 2 * kCycleUnits, kCycleUnits);
      const double s = std::min(1.0, (swung + per_step) / (kCycleUnits - plan.stance_units));
      const Eigen::Vector3d chord = plan.start - liftoff_[i];
      const double lift = std::max(kMinLift, p_.ellipse_ratio * 0.5 * chord.head<2>().norm());
      foot_[i] = liftoff_[i] + chord * (0.5 * (1 - std::cos(kPi * s)));
      // Past the thesis: where the full lift is out of reach (a long stride lifted high, the leg
      // near full extension), lift less, in quarter steps of (lift - kMinLift), the lowest try
      // one step above kMinLift, rather than freeze the leg mid-swing.
      const Eigen::Vector3d ground = foot_[i];
      for (double h = lift; h >= kMinLift * (1 - 1e-9); h -= 0.25 * (lift - kMinLift) + 1e-9) {
        foot_[i].z() = ground.z() + h * std::sin(kPi * s);
        q = leg_ik(leg, body_to_leg(leg, foot_[i]));
        if (q || lift <= kMinLift) break;
      }
      raw_[i] = plan.start;
      stance_elapsed_[i] = 0;
    } else {
      if (!stance_[i]) {
        stance_[i] = true;
        planned_[i] = true;
        stance_elapsed_[i] = 0;
        raw_[i] = plan.start;
      }
      // Stance: the foot moves, relative to the body, against the commanded motion. A plan
      // whose stop point was moved gets the difference spread linearly over the stance.
      const double stance_units = plan.stance_units;
      stance_elapsed_[i] += per_step;
      raw_[i] = advance(p_, path_, raw_[i], unit_time_);
      if (planned_[i] && plan.moves > 0 && stance_elapsed_[i] <= stance_units) {
        foot_[i] = raw_[i] + plan.correction * (stance_elapsed_[i] / stance_units);
      } else {
        foot_[i] = raw_[i];
      }
      foot_[i].z() = -p_.walk_height;
      q = leg_ik(leg, body_to_leg(leg, foot_[i]));
    }
    if (q)
      target[i] = *q;
    else
      ++unreachable_;  // the thesis's "404 -> pass": keep the previous target
  }
  overlaps_now_ = overlapping_now(model_, foot_);  // eq. (12), every movement step
  overlap_steps_ += !overlaps_now_.empty();
  ++unit_;
}

}  // namespace gaitlab::steve
