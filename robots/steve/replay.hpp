#pragma once
// The replay page (`gaitlab replay`): one self-contained HTML file that plays walks of STEVE in
// 3-D in a browser, offline. This module owns the page and its data format:
//   - the page: robots/steve/replay_page.html (markup, style, the player's JavaScript), with
//     three.js (Debian's libjs-three, r111: three.min.js and OrbitControls.js) inlined at its
//     "<!-- THREE -->" line and the data at its "<!-- DATA -->" line;
//   - the walks' data as JSON in <script type="application/json" id="gaitlab-replay-data">:
//     "robot": the bodies (base_link and every link behind a revolute joint) and the shapes
//       drawn on them: the URDF's box / cylinder / sphere collision geometry (what Bullet
//       simulates; STEVE's visuals are the same shapes), each with its pose in its body's frame;
//     "walks": per walk its label, gait, command (speed m/s, direction rad, turn rate rad/s),
//       fields (name, value, unit: the walk's figures, as `gaitlab walk --json` names them), and
//       per control step, as little-endian float32 in base64: "t" (s), "pose" (per body x y z m
//       and quaternion x y z w, world <- body), "com" (x y z m), "feet" (per leg x y z m, the
//       foot link's origin); "contact" one byte per leg and step (1 = foot button pressed).
// The poses are the URDF's tree forward kinematics (core/urdf_model's link_poses) from the
// traced base pose (position, roll-pitch-yaw) and the measured joint angles: the same chain of
// transforms Bullet holds, so exact to float32 rounding (<1e-6 m at STEVE's scale;
// tests/robots/replay_test.cpp checks them against Bullet's World::link_pose to 1e-9 m).
// The page starts at the first traced step (t = one control period): the trace holds no row
// for the start pose.
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "robots/steve/replay_page.hpp"
#include "robots/steve/robot.hpp"
#include "robots/steve/rollout.hpp"
#include "robots/steve/walk.hpp"

namespace gaitlab::steve {

// World pose of every link frame (index as in robot.body().links) at a trace row.
std::vector<Eigen::Isometry3d> trace_link_poses(const Robot& robot, const TraceRow& row);
// Centre of mass (world, m) of the model at those link poses.
Eigen::Vector3d centre_of_mass(const MultiBodyModel& model,
                               const std::vector<Eigen::Isometry3d>& link_poses);

struct ReplayField {
  std::string name;  // as `gaitlab walk --json` names it
  double value = 0;
  std::string unit;  // "m/s", "deg", "" (a ratio or a count)
};

struct ReplayWalk {
  std::string label;                // shown in the page, e.g. "trained_tripod"
  WalkParams params;                // the walk's command
  RolloutResult result;             // run with RolloutOptions::trace
  std::vector<ReplayField> fields;  // shown beside the walk, in this order
};

// The figures shown beside a walk (speed, slip, support, leg contacts, sector, rotation, gyro,
// forward, lateral, fitness, feasible).
std::vector<ReplayField> replay_fields(const RolloutResult& r);

struct ReplayOptions {
  double spacing = 0.6;  // m between walks drawn side by side (display only; data stay world)
  bool valid(std::string* why) const;
};

// The page. Every walk needs a trace; InputError otherwise. Same inputs, same bytes.
std::string replay_html(const Robot& robot, const std::vector<ReplayWalk>& walks,
                        const ReplayAssets& assets, const ReplayOptions& options = {});

// For readers of a page (tests): base64 decoding (replay_data_json: robots/steve/replay_page.hpp).
std::vector<std::uint8_t> decode_base64(const std::string& base64);
std::vector<float> decode_float32(const std::string& base64);

}  // namespace gaitlab::steve
