#pragma once
// The thesis's walk ("The Basic Walk"): every leg runs a 360-unit cycle, swing then stance.
// Stance moves the foot, relative to the body, against the commanded motion so the body moves
// along it; swing returns the foot from where it is (FK of the joint sensors) to its start point
// on a semi-ellipse (eq. 13). Rotation combines with the translation: the stance foot moves on a
// circle about the turning centre, placed by the thesis's rotation procedure (eqs. (14)-(18) and
// thesis.md lines 434-438; below, and README "Rotation path"). One WalkParams struct drives it:
// these are the hyperparameters optimisers tune.
#include <Eigen/Core>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "robots/steve/steve_model.hpp"

namespace gaitlab::steve {

inline constexpr double kCycleUnits = 360.0;

struct WalkParams {
  std::string gait = "custom";  // preset name it came from
  double speed = 0.05;          // m/s, commanded body speed
  double direction = 0.0;       // rad, CCW from body +x (0 forward, pi/2 left)
  double turn_rate = 0.0;       // rad/s, CCW about the body z axis
  // Phases and durations are in cycle units, 1/360 of a leg cycle. The cycle lasts cycle_steps
  // control steps (5/720 s each, thesis.md line 525); at the default 360 a cycle unit is one
  // step. The thesis's tripod trains its swing with swing = stance (line 661): that is a free
  // cycle_steps with swing_duration fixed at 180 (robots/steve/spaces/tripod.toml).
  std::array<double, kLegCount> swing_duration{};  // cycle units of the swing phase, per leg
  std::array<double, kLegCount> swing_start{};     // cycle unit where each leg's swing begins
  double cycle_steps = kCycleUnits;                // control steps per leg cycle
  std::array<Eigen::Vector2d, kLegCount>
      start{};                    // initial start coordinates (x, y), body frame, m
  double looking_distance = 0.0;  // m: how much further ahead than half a stride a leg first
                                  // looks for its start point (shifts the stance forward)
  double walk_height = 0.10;      // m: hip plane above the foot-sphere centre
  double ellipse_ratio = 0.5;     // eq. (13): swing lift = ratio x half the swing chord

  // Every tunable value by gene name: speed, direction, turn_rate, swing_duration.<leg>,
  // swing_start.<leg>, cycle_steps, start.<leg>.x, start.<leg>.y, looking_distance,
  // walk_height, ellipse_ratio. Unknown names are an InputError listing the valid ones.
  double get(const std::string& name) const;
  void set(const std::string& name, double value);
  static std::vector<std::string> names();
  // Validity: finite values; durations in (0, 360); cycle_steps >= 2; speed >= 0; height > 0;
  // ratio >= 0.
  // problems() lists every violation, one line each; valid() reports the first.
  std::vector<std::string> problems() const;
  bool valid(std::string* why) const;
  // Seconds of one cycle unit at control period `unit_time` (s per control step).
  double cycle_unit_time(double unit_time) const { return unit_time * (cycle_steps / kCycleUnits); }
};

// Loads a gait file (robots/steve/gaits/<name>.toml format). `base` supplies values the file
// leaves out, so a params file (e.g. an optimiser's best.toml) may hold any subset. Unknown keys,
// bad types and out-of-range values are InputErrors naming the key.
WalkParams load_walk_params(const std::string& path, const WalkParams* base = nullptr);
// The same rules on TOML text already in memory; `what` names it in errors.
WalkParams parse_walk_params(const std::string& text, const std::string& what,
                             const WalkParams* base = nullptr);
// Preset by name ("basic", "tripod"), read from robots/steve/gaits/.
WalkParams gait_preset(const std::string& name, const SteveModel& model);
std::vector<std::string> gait_names();
std::string gait_directory();
// TOML text of every value (angles stored in degrees with _deg keys, as the files are).
std::string to_toml(const WalkParams& p);

// The thesis's two rotation equations as printed (thesis.md, the thesis's text), in its own
// convention: points (x, y) with bearings measured from +y towards +x, so a positive angle turns
// clockwise seen from above.
//
// Eq. (14) [line 414]: the point A turned by theta about the origin, keeping its radius:
// B = r (sin(theta + atan2(x, y)), cos(theta + atan2(x, y))), r = |A|.
Eigen::Vector2d thesis_rotate(const Eigen::Vector2d& a, double theta);
// Eqs. (15)-(18) [lines 421-431]: where the line through `point` at bearing theta meets the
// circle of radius r about the origin. With m = cos(theta) / sin(theta) (15), c = y - m x (16),
// x^2 + (m x + c)^2 = r^2 gives
//   x = (-m c +- sqrt(r^2 (1 + m^2) - c^2)) / (1 + m^2)          (17, corrected)
//   y = m x + c = (c +- m sqrt(r^2 (1 + m^2) - c^2)) / (1 + m^2)  (18, corrected)
// The printed roots have -m^2 where 1 + m^2 belongs (in the root and the denominator) and lack
// y's factor m; as printed they do not lie on the circle. A line along +-y (sin theta = 0) has no
// slope: there x is the point's and y = +-sqrt(r^2 - x^2). Returns 0, 1 or 2 points, the "+"
// root first.
std::vector<Eigen::Vector2d> thesis_line_circle(const Eigen::Vector2d& point, double theta,
                                                double r);

// gaitlab's planner, in its own convention (body frame: x forward, y left, angles CCW > 0).
//
// The arc a stance foot turns in t seconds [line 436]: theta = omega t.
double arc_angle(double turn_rate, double seconds);
// The circle the foot travels on: the turning centre C = (-v_y, v_x) / omega is the body
// point the commanded motion (v, omega) leaves at rest, and a ground-fixed foot at p0 is, after a
// body turn theta, at C + R(-theta) (p0 - C). arc_point rotates `from` by `theta` (CCW > 0) about
// `centre`, keeping z. Straight walks (omega = 0) have no centre: turning_centre is empty.
std::optional<Eigen::Vector2d> turning_centre(const WalkParams& p);
Eigen::Vector3d arc_point(const Eigen::Vector2d& centre, const Eigen::Vector3d& from, double theta);
// Eqs. (15)-(18) in parametric form (any direction, any centre): the points a + s d (d a unit
// vector) with |a + s d - c| = r, i.e. s^2 + 2 s d.(a - c) + |a - c|^2 - r^2 = 0. Returns the s
// values in ascending order: two, one (tangent, within 1e-12 m^2), or none.
std::vector<double> line_circle(const Eigen::Vector2d& a, const Eigen::Vector2d& d,
                                const Eigen::Vector2d& c, double r);
// The radius-growing search [line 438]: tries r0, r0 + step, ..., r0 + steps x step and returns the
// first radius for which `valid` holds (none: empty). Radii are computed as r0 + k step, not
// summed, so the k-th try is exact.
std::optional<double> grow_radius(double r0, double step, int steps,
                                  const std::function<bool(double)>& valid);
// The planner's use of them (plan_leg), RotationPath::thesis (the procedure of lines 434-438):
// the search line is the middle line of the leg's sector, through its mount along psi; the
// stance arc is centred where it meets the foot's circle about C, on the leg's side of the mount
// (the root whose bearing lies in the sector; of two such, the one nearer the start coordinate:
// the text does not say), starting at r0 = |start coordinate - C| (the text gives no first
// radius); it spans theta = omega x stance time and its ends lie half of it either way (plus the
// looking distance as arc length, ahead). While start, middle or stop is invalid, the radius grows
// by kRadiusStep up to kRadiusReach; failing that, the straight-walk fallbacks below (shift, early
// lift-off) apply. RotationPath::circle is the same but for the search line, which runs through
// the start coordinate (gaitlab's earlier reading and default, before the text was at hand).
inline constexpr double kRadiusStep = 0.002;  // m
inline constexpr double kRadiusReach = 0.04;  // m, as far as the whole-path shift reaches

// How plan_leg places a turning leg's stance: thesis and circle as above; twist: gaitlab's first
// planner, kept for comparison (README): the start point half a stride ahead along the tangent
// at the start coordinate, no radius search. All move the stance foot on the same circle (a
// constant body twist is a rotation about C); straight walks are identical in all three.
enum class RotationPath { circle, twist, thesis };
// "circle", "twist", "thesis"; InputError naming `flag` and the valid names otherwise.
RotationPath parse_rotation_path(const std::string& name, const std::string& flag);

struct LegPlan {
  Eigen::Vector3d start;  // start point (body frame), where stance begins
  Eigen::Vector3d stop;   // stop point, where stance ends
  // stop minus where the stance motion alone would end from start: spread linearly over the
  // stance when the search moved a point
  Eigen::Vector3d correction = Eigen::Vector3d::Zero();
  // translation of the whole stance path that made it valid at full stride (zero if none was
  // needed or none within 4 cm works; then the thesis's point moves apply)
  Eigen::Vector3d shift = Eigen::Vector3d::Zero();
  // cycle units of stance: 360 - swing, or fewer when the leg lifts off early because its
  // stance path leaves the valid region (its swing then lasts longer)
  double stance_units = 0;
  bool valid = true;  // both points reachable and inside the hip-yaw sector
  int moves = 0;      // how often the search moved a point along the sector boundary
  // Turning walks, RotationPath::circle: the stance circle's radius about the turning centre
  // (m; 0 when straight or twist) and how many kRadiusStep steps the radius search grew it (-1: no
  // radius up to kRadiusReach gave a valid arc, the fallbacks were used).
  double path_radius = 0;
  int radius_steps = 0;
};

// Thesis Figure 9: start/stop point search. Checks both points with IK and with the hip-yaw
// sector (+-22.5 deg about the leg's sector centre). Past the thesis, so that every stance foot
// keeps the commanded rate (a slower foot slides): an invalid stance path is first translated
// whole, by the smallest offset within 4 cm that makes start, middle and stop valid. Failing
// that, the start point moves onto the sector boundary and along it (radially) as in the thesis,
// and the stance ends where the path leaves the valid region: the leg lifts off early. Only when
// no stance unit is valid does the thesis's moved stop point (with `correction`) remain.
LegPlan plan_leg(const LegGeometry& leg, const WalkParams& p, int leg_index, double unit_time,
                 RotationPath path = RotationPath::thesis);
// Hip-yaw sector half-width: 8 legs share 360 degrees.
inline constexpr double kSectorHalfWidth = 3.14159265358979323846 / 8.0;
// The same in degrees, for the figures (max_sector_deg) and their flags.
inline constexpr double kSectorHalfWidthDeg = 22.5;
static_assert(kSectorHalfWidth * (180.0 / 3.14159265358979323846) == kSectorHalfWidthDeg);
bool in_sector(const LegGeometry& leg, const Eigen::Vector3d& p_body);

// Leg-overlap check of the planned stance paths (gaitlab's, before the thesis's text was at hand;
// overlapping_now below is the thesis's per-step check). Seen from above,
// hip yaw turns the whole leg in one vertical plane, so a leg whose foot is at p covers a
// rectangle on the ray from its mount towards p: from the mount (the coxa starts on the yaw
// axis) to the farther of the knee and the foot sphere's rim, kLegHalfWidth either side. A leg's
// swept region is the union of these rectangles along its planned stance path, sampled at most
// 5 mm of foot travel apart (consecutive rectangles then overlap, as 5 mm < 2 x kLegHalfWidth).
// Two legs overlap when any rectangle of one intersects any of the other's (time-independent,
// as the sectors are: the legs' task spaces must not overlap). Returns the overlapping leg
// pairs (a < b), in order. With every path inside its sector no same-side pair can overlap
// (neighbouring mounts 0.075 m apart give >= 0.053 m between sector edges > 2 x 0.02 m), so this
// is a second, independent guard for paths the sector search could not make valid.
inline constexpr double kLegHalfWidth = 0.02;  // m: half the coxa's 0.04 m, the widest link
inline constexpr double kFootRadiusM = 0.015;  // m: the foot sphere (steve.urdf)
std::vector<std::pair<int, int>> overlapping_legs(const SteveModel& model, const WalkParams& p,
                                                  const std::array<LegPlan, kLegCount>& plans,
                                                  double unit_time,
                                                  RotationPath path = RotationPath::thesis);

// Thesis eq. (12) and its overlap check (thesis.md lines 278-300), at one instant: each leg is a
// rectangle seen from above, its inner short edge at the leg's mount, lined up with the leg, of
// length L = sqrt(x^2 + y^2) of the foot in the leg frame (eq. 12; here to the farther of the
// knee and the foot sphere's rim, as overlapping_legs measures it) and width 2 kLegHalfWidth (the
// widest link). Two legs overlap when their rectangles intersect (separating axes). The thesis
// proposes this check but did not build it; its pseudocode compares axis-aligned corners, and
// its conditions (A1.x > B2.x or ... gives Overlap = 1) mark boxes that are apart, not ones that
// meet, so it is restated here rather than copied. `feet` are body-frame foot points; returns
// the overlapping pairs (a < b).
std::vector<std::pair<int, int>> overlapping_now(
    const SteveModel& model, const std::array<Eigen::Vector3d, kLegCount>& feet);

class WalkController {
 public:
  // `plans`, when given, replace plan_leg's (what-if runs and tests of the overlap measures);
  // the overlap check still runs on them.
  WalkController(const SteveModel& model, const WalkParams& params, double unit_time,
                 const std::array<LegPlan, kLegCount>* plans = nullptr,
                 RotationPath path = RotationPath::thesis);
  // Joint angles (per leg: hip yaw, hip pitch, knee) of the initial pose: every foot where its
  // planned cycle puts it at unit 0. InputError when that point is unreachable.
  std::array<Eigen::Vector3d, kLegCount> initial_angles() const;
  // One control step (one cycle unit). `measured` are the joint sensors; `target` is updated
  // per leg, except where IK fails: that leg keeps its previous target (the thesis's
  // "404 -> pass"), counted in unreachable_updates().
  void step(const std::array<Eigen::Vector3d, kLegCount>& measured,
            std::array<Eigen::Vector3d, kLegCount>& target);
  int unreachable_updates() const { return unreachable_; }
  const std::array<bool, kLegCount>& stance() const { return stance_; }
  const std::array<LegPlan, kLegCount>& plans() const { return plans_; }
  // overlapping_legs() of the plans; every leg named here has plans()[i].valid == false.
  const std::vector<std::pair<int, int>>& overlaps() const { return overlaps_; }
  // Eq. (12) at every control step (overlapping_now of the commanded feet, swing and stance):
  // the pairs at the last step, and the steps so far with any pair.
  const std::vector<std::pair<int, int>>& overlaps_now() const { return overlaps_now_; }
  int overlap_steps() const { return overlap_steps_; }
  // Commanded foot point of each leg at the last step (body frame).
  const std::array<Eigen::Vector3d, kLegCount>& foot_targets() const { return foot_; }

 private:
  // Whether `leg` is in stance `phase` cycle units after its swing start.
  bool in_stance(int leg, double phase) const;
  const SteveModel& model_;
  WalkParams p_;
  double unit_time_;
  RotationPath path_;
  long unit_ = 0;
  int unreachable_ = 0;
  std::array<LegPlan, kLegCount> plans_;
  std::vector<std::pair<int, int>> overlaps_;
  std::vector<std::pair<int, int>> overlaps_now_;
  int overlap_steps_ = 0;
  std::array<bool, kLegCount> stance_{};
  std::array<Eigen::Vector3d, kLegCount> foot_;     // current commanded foot point
  std::array<Eigen::Vector3d, kLegCount> liftoff_;  // measured foot point at swing start
  std::array<Eigen::Vector3d, kLegCount> raw_;      // stance point before the end correction
  std::array<double, kLegCount> stance_elapsed_{};  // cycle units into the stance
  std::array<bool, kLegCount> planned_{};           // this stance began at the plan's start
};

}  // namespace gaitlab::steve
