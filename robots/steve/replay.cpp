#include "robots/steve/replay.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/error.hpp"
#include "core/urdf_model.hpp"

namespace gaitlab::steve {
namespace {

constexpr const char* kB64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64(const std::vector<std::uint8_t>& bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t(bytes[i]) << 16) |
                            (i + 1 < bytes.size() ? std::uint32_t(bytes[i + 1]) << 8 : 0) |
                            (i + 2 < bytes.size() ? std::uint32_t(bytes[i + 2]) : 0);
    out += kB64[(n >> 18) & 63];
    out += kB64[(n >> 12) & 63];
    out += i + 1 < bytes.size() ? kB64[(n >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kB64[n & 63] : '=';
  }
  return out;
}

// Little-endian float32, as JavaScript's Float32Array reads it on every browser platform.
void put(std::vector<std::uint8_t>& bytes, double v) {
  const float f = static_cast<float>(v);
  std::uint32_t u;
  std::memcpy(&u, &f, 4);
  for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<std::uint8_t>(u >> (8 * k)));
}

nlohmann::ordered_json pose_json(const Eigen::Isometry3d& t) {
  const Eigen::Quaterniond q(t.linear());
  return {
      t.translation().x(), t.translation().y(), t.translation().z(), q.x(), q.y(), q.z(), q.w()};
}

}  // namespace

std::vector<Eigen::Isometry3d> trace_link_poses(const Robot& robot, const TraceRow& row) {
  const MultiBodyModel& m = robot.body();
  // The trace's joint angles are per leg; the URDF's tree FK takes them by joint name.
  JointAngles q;
  for (int l = 0; l < kLegCount; ++l)
    for (int j = 0; j < 3; ++j) {
      const int k = robot.joint(l, j);
      q[m.links[m.joints[k]].joint] = row.q[3 * l + j];
    }
  const auto in_base = robot.kinematics().urdf().link_poses(q);
  // rpy as the rollout measures it (ZYX): R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Isometry3d base = Eigen::Translation3d(row.base) *
                                 Eigen::AngleAxisd(row.rpy.z(), Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(row.rpy.y(), Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(row.rpy.x(), Eigen::Vector3d::UnitX());
  std::vector<Eigen::Isometry3d> poses(m.links.size());
  for (std::size_t i = 0; i < m.links.size(); ++i) poses[i] = base * in_base.at(m.links[i].name);
  return poses;
}

Eigen::Vector3d centre_of_mass(const MultiBodyModel& model,
                               const std::vector<Eigen::Isometry3d>& link_poses) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (std::size_t i = 0; i < model.links.size(); ++i) {
    sum += model.links[i].mass * (link_poses[i] * model.links[i].com.translation());
    mass += model.links[i].mass;
  }
  return sum / mass;
}

std::vector<ReplayField> replay_fields(const RolloutResult& r) {
  return {{"speed_mps", r.speed_mps, "m/s"},
          {"forward_m", r.forward_m, "m"},
          {"lateral_m", r.lateral_m, "m"},
          {"slip_ratio", r.slip_ratio, ""},
          {"support_ratio", r.support_ratio, ""},
          {"leg_contact_steps", static_cast<double>(r.leg_contact_steps), "steps"},
          {"max_sector_deg", r.max_sector_deg, "deg"},
          {"rotation_deg", r.rotation_deg, "deg"},
          {"gyro_deg", r.gyro_deg, "deg"},
          {"yaw_change_deg", r.yaw_change_deg, "deg"},
          {"fitness", thesis_fitness(r.forward_m, r.lateral_m, r.rotation_deg, r.gyro_deg), ""},
          {"feasible", r.feasible ? 1.0 : 0.0, ""}};
}

bool ReplayOptions::valid(std::string* why) const {
  if (!(spacing >= 0 && spacing <= 100)) {
    if (why) *why = "spacing must be in [0, 100] m, got " + std::to_string(spacing);
    return false;
  }
  return true;
}

std::string replay_html(const Robot& robot, const std::vector<ReplayWalk>& walks,
                        const ReplayAssets& assets, const ReplayOptions& options) {
  std::string why;
  if (!options.valid(&why)) throw InputError("replay options: " + why);
  if (walks.empty()) throw InputError("replay: no walk to show");
  const MultiBodyModel& m = robot.body();
  // Bodies: the root and every link behind a revolute joint; a link behind fixed joints rides
  // on the nearest such ancestor, so its shapes are stored once in that body's frame.
  std::vector<int> body_of(m.links.size(), -1), bodies;
  std::vector<Eigen::Isometry3d> in_body(m.links.size(), Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const auto& l = m.links[i];
    if (i == 0 || l.revolute) {
      body_of[i] = static_cast<int>(bodies.size());
      bodies.push_back(static_cast<int>(i));
    } else {
      body_of[i] = body_of[l.parent];
      in_body[i] = in_body[l.parent] * l.parent_to_joint;
    }
  }
  nlohmann::ordered_json robot_json;
  robot_json["name"] = "STEVE";
  robot_json["legs"] = nlohmann::ordered_json::array();
  for (auto& name : kLegNames) robot_json["legs"].push_back(name);
  for (int b : bodies) robot_json["bodies"].push_back(m.links[b].name);
  robot_json["shapes"] = nlohmann::ordered_json::array();
  const auto& feet = robot.feet();
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const auto& l = m.links[i];
    int foot = -1, leg = -1;
    for (int k = 0; k < kLegCount; ++k) {
      if (feet[k] == l.name) foot = k;
      if (l.name.rfind(kLegNames[k] + "_", 0) == 0) leg = k;
    }
    for (auto& c : l.collisions) {
      const char* kind = c.shape == MultiBodyModel::Shape::box        ? "box"
                         : c.shape == MultiBodyModel::Shape::cylinder ? "cylinder"
                                                                      : "sphere";
      // box: full extents; cylinder: radius, radius, length along z; sphere: radius x3.
      robot_json["shapes"].push_back({{"link", l.name},
                                      {"body", body_of[i]},
                                      {"kind", kind},
                                      {"size", {c.size.x(), c.size.y(), c.size.z()}},
                                      {"pose", pose_json(in_body[i] * l.com * c.in_com)},
                                      {"leg", leg},
                                      {"foot", foot}});
    }
  }
  nlohmann::ordered_json data;
  data["format"] = "gaitlab-replay 1";
  data["units"] =
      "SI: t s, positions m (world, z up), quaternions x y z w (world <- body), speed m/s, "
      "direction rad, turn rate rad/s; fields in the unit each names";
  data["poses"] =
      "tree FK over the URDF's joints from the traced base pose and joint angles, exact to "
      "float32 rounding";
  data["spacing_m"] = options.spacing;
  data["robot"] = robot_json;
  data["walks"] = nlohmann::ordered_json::array();
  for (const ReplayWalk& w : walks) {
    const auto& trace = w.result.trace;
    if (trace.empty())
      throw InputError("replay: walk '" + w.label + "' has no trace (it ran 0 control steps" +
                       (w.result.reason.empty() ? "" : ": " + w.result.reason) + ")");
    std::vector<std::uint8_t> t, pose, com, foot, contact;
    for (const TraceRow& row : trace) {
      const auto poses = trace_link_poses(robot, row);
      put(t, row.t);
      for (int b : bodies) {
        const Eigen::Quaterniond q(poses[b].linear());
        for (double v : {poses[b].translation().x(), poses[b].translation().y(),
                         poses[b].translation().z(), q.x(), q.y(), q.z(), q.w()})
          put(pose, v);
      }
      const Eigen::Vector3d c = centre_of_mass(m, poses);
      for (int k = 0; k < 3; ++k) put(com, c[k]);
      for (int l = 0; l < kLegCount; ++l) {
        const Eigen::Vector3d f = poses[m.link_index(feet[l])].translation();
        for (int k = 0; k < 3; ++k) put(foot, f[k]);
        contact.push_back(row.contact[l] ? 1 : 0);
      }
    }
    nlohmann::ordered_json fields = nlohmann::ordered_json::array();
    for (auto& f : w.fields)
      fields.push_back({{"name", f.name}, {"value", f.value}, {"unit", f.unit}});
    data["walks"].push_back({{"label", w.label},
                             {"gait", w.params.gait},
                             {"command",
                              {{"speed", w.params.speed},
                               {"direction", w.params.direction},
                               {"turn_rate", w.params.turn_rate}}},
                             {"reason", w.result.reason},
                             {"fields", fields},
                             {"steps", trace.size()},
                             {"t", base64(t)},
                             {"pose", base64(pose)},
                             {"com", base64(com)},
                             {"feet", base64(foot)},
                             {"contact", base64(contact)}});
  }
  return replay_page(assets, data);
}

std::vector<std::uint8_t> decode_base64(const std::string& b64) {
  std::vector<std::uint8_t> bytes;
  std::uint32_t acc = 0;
  int bits = 0;
  for (char ch : b64) {
    if (ch == '=') break;
    const char* p = std::strchr(kB64, ch);
    if (!p || ch == 0) throw InputError("replay data: bad base64 character");
    acc = (acc << 6) | static_cast<std::uint32_t>(p - kB64);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<std::uint8_t>(acc >> bits));
    }
  }
  return bytes;
}

std::vector<float> decode_float32(const std::string& b64) {
  const std::vector<std::uint8_t> bytes = decode_base64(b64);
  if (bytes.size() % 4) throw InputError("replay data: float32 array of odd length");
  std::vector<float> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t u = 0;
    for (int k = 0; k < 4; ++k) u |= std::uint32_t(bytes[4 * i + k]) << (8 * k);
    std::memcpy(&out[i], &u, 4);
  }
  return out;
}

}  // namespace gaitlab::steve
