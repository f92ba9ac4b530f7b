// The replay page's data: link poses from a trace are Bullet's own (tree FK against
// World::link_pose), the page holds every traced step and decodes back to the trace, the page
// is deterministic, and missing three.js files are named.
#include "robots/steve/replay.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "core/error.hpp"
#include "core/paths.hpp"

namespace gaitlab::steve {
namespace {

const Robot& robot() {
  static auto r = Robot::load();
  return *r;
}

ReplayAssets small_assets() {
  std::ifstream in(source_path("robots/steve/replay_page.html"));
  std::stringstream s;
  s << in.rdbuf();
  return {s.str(), "/* three */", "/* orbit </script> */"};
}

RolloutResult traced(const std::string& gait, double seconds) {
  RolloutOptions o;
  o.seconds = seconds;
  o.trace = true;
  return run_walk(robot(), gait_preset(gait, robot().kinematics()), o);
}

TEST(Replay, TraceLinkPosesAreBulletsLinkPoses) {
  const MultiBodyModel& m = robot().body();
  World world(m, PhysicsOptions{}, robot().feet());
  // Tilted, turned and in the air, joints away from the standing pose, so every joint and
  // every base angle matters.
  std::vector<double> q = robot().standing_pose();
  for (std::size_t k = 0; k < q.size(); ++k) q[k] += 0.05 * std::sin(1.0 + 3.0 * k);
  const Eigen::Isometry3d start = Eigen::Translation3d(0.2, -0.1, 0.4) *
                                  Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(-0.15, Eigen::Vector3d::UnitY()) *
                                  Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX());
  world.reset(start, q);
  for (int i = 0; i < 10; ++i) world.step();
  const Sensors s = world.sensors();
  const Eigen::Matrix3d r = s.base_orientation.toRotationMatrix();
  TraceRow row{};
  row.base = s.base_position;
  // As the rollout traces it, yaw unwrapped by a turn: the pose must not change.
  row.rpy = {std::atan2(r(2, 1), r(2, 2)), std::asin(-r(2, 0)),
             std::atan2(r(1, 0), r(0, 0)) + 2 * M_PI};
  for (int l = 0; l < kLegCount; ++l)
    for (int j = 0; j < 3; ++j) row.q.push_back(s.q[robot().joint(l, j)]);
  const auto poses = trace_link_poses(robot(), row);
  ASSERT_EQ(poses.size(), m.links.size());
  for (std::size_t i = 0; i < m.links.size(); ++i) {
    const Eigen::Isometry3d bullet = world.link_pose(static_cast<int>(i));
    EXPECT_LT((poses[i].translation() - bullet.translation()).norm(), 1e-9) << m.links[i].name;
    EXPECT_LT((poses[i].linear() - bullet.linear()).norm(), 1e-9) << m.links[i].name;
  }
  EXPECT_LT((centre_of_mass(m, poses) - world.centre_of_mass()).norm(), 1e-9);
}

TEST(Replay, FeetInContactAreOnTheGround) {
  // What the page draws as a foot in contact is a foot sphere resting on the ground.
  const RolloutResult r = traced("tripod", 2.0);
  ASSERT_EQ(r.trace.size(), 288u);  // 2 s of 5/720 s steps
  const MultiBodyModel& m = robot().body();
  int contacts = 0, swings = 0;
  for (const TraceRow& row : r.trace) {
    const auto poses = trace_link_poses(robot(), row);
    for (int l = 0; l < kLegCount; ++l) {
      const double z = poses[m.link_index(robot().feet()[l])].translation().z();
      if (row.contact[l]) {
        ++contacts;
        EXPECT_NEAR(z, robot().foot_radius(), 2e-3) << "t " << row.t << " leg " << l;
      } else if (z > robot().foot_radius() + 0.01) {
        ++swings;
      }
    }
  }
  EXPECT_GT(contacts, 1000);
  EXPECT_GT(swings, 100);  // lifted feet are drawn lifted (142 leg-steps over 1 cm)
}

TEST(Replay, PageHoldsEveryStepAndDecodesToTheTrace) {
  std::vector<ReplayWalk> walks(2);
  walks[0].label = "basic </script> preset";
  walks[0].params = gait_preset("basic", robot().kinematics());
  walks[0].result = traced("basic", 1.0);
  walks[1].label = "tripod";
  walks[1].params = gait_preset("tripod", robot().kinematics());
  walks[1].result = traced("tripod", 0.5);
  for (auto& w : walks) w.fields = replay_fields(w.result);
  const std::string html = replay_html(robot(), walks, small_assets());
  EXPECT_EQ(html, replay_html(robot(), walks, small_assets()));  // same inputs, same bytes
  // A label or library holding "</script>" does not end its element early.
  EXPECT_THAT(html, ::testing::HasSubstr("/* orbit <\\/script> */"));
  const auto data = nlohmann::json::parse(replay_data_json(html));
  EXPECT_EQ(data["format"], "gaitlab-replay 1");
  const MultiBodyModel& m = robot().body();
  std::size_t shapes = 0;
  for (auto& l : m.links) shapes += l.collisions.size();
  ASSERT_EQ(data["robot"]["shapes"].size(), shapes);
  const std::size_t bodies = data["robot"]["bodies"].size();
  EXPECT_EQ(bodies, 1 + m.joints.size());  // the base and one per revolute joint
  ASSERT_EQ(data["walks"].size(), 2u);
  for (std::size_t w = 0; w < 2; ++w) {
    const auto& dw = data["walks"][w];
    const auto& trace = walks[w].result.trace;
    EXPECT_EQ(dw["label"], walks[w].label);
    ASSERT_EQ(dw["steps"].get<std::size_t>(), trace.size());
    const auto t = decode_float32(dw["t"]), pose = decode_float32(dw["pose"]);
    const auto com = decode_float32(dw["com"]), feet = decode_float32(dw["feet"]);
    ASSERT_EQ(t.size(), trace.size());
    ASSERT_EQ(pose.size(), trace.size() * bodies * 7);
    ASSERT_EQ(feet.size(), trace.size() * kLegCount * 3);
    const std::string contact = dw["contact"];
    for (std::size_t k = 0; k < trace.size(); ++k) {
      EXPECT_NEAR(t[k], trace[k].t, 1e-6);
      const auto poses = trace_link_poses(robot(), trace[k]);
      for (int i = 0; i < 3; ++i) {
        // float32: 1e-6 m at STEVE's scale.
        EXPECT_NEAR(pose[k * bodies * 7 + i], trace[k].base[i], 1e-6);
        EXPECT_NEAR(com[3 * k + i], centre_of_mass(m, poses)[i], 1e-6);
        const int foot = m.link_index(robot().feet()[3]);
        EXPECT_NEAR(feet[(k * kLegCount + 3) * 3 + i], poses[foot].translation()[i], 1e-6);
      }
    }
    // Contacts: one byte per leg and step, 1 = pressed.
    const auto bytes = decode_base64(contact);
    ASSERT_EQ(bytes.size(), trace.size() * kLegCount);
    for (std::size_t k = 0; k < trace.size(); ++k)
      for (int l = 0; l < kLegCount; ++l)
        EXPECT_EQ(bytes[k * kLegCount + l], trace[k].contact[l] ? 1 : 0);
  }
  EXPECT_EQ(data["walks"][0]["fields"][0]["name"], "speed_mps");
  EXPECT_DOUBLE_EQ(data["walks"][1]["fields"][0]["value"].get<double>(), walks[1].result.speed_mps);
}

TEST(Replay, WalkWithoutTraceAndMissingThreeJsAreNamed) {
  std::vector<ReplayWalk> walks(1);
  walks[0].label = "untraced";
  walks[0].result = run_walk(robot(), gait_preset("basic", robot().kinematics()), {});
  EXPECT_THROW(replay_html(robot(), walks, small_assets()), InputError);
  try {
    load_replay_assets("/nonexistent-three");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("/nonexistent-three/three.min.js"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("libjs-three"));
  }
  ReplayAssets broken = small_assets();
  broken.page = "<html></html>";
  walks[0].result = traced("basic", 0.1);
  EXPECT_THROW(replay_html(robot(), walks, broken), std::runtime_error);
}

}  // namespace
}  // namespace gaitlab::steve

namespace gaitlab::steve {
namespace {

// A label from a file name need not be UTF-8: the page is still written (nlohmann's strict
// dump threw before, a crash for `gaitlab replay --params $'\xff.toml'`), with U+FFFD shown in
// its place; markup in it stays text in the data block.
TEST(ReplayPage, TextThatIsNotUtf8OrHoldsMarkupStaysData) {
  ReplayAssets a;
  a.page = "<html><!-- THREE --><p>x</p><!-- DATA --></html>";
  a.three_js = "var THREE = {};";
  a.orbit_controls = "";
  nlohmann::ordered_json data;
  data["label"] = std::string(
      "b\xff"
      "x</script><!--");
  const std::string page = replay_page(a, data);
  const auto back = nlohmann::json::parse(replay_data_json(page));
  EXPECT_EQ(back["label"],
            "b\xef\xbf\xbd"
            "x</script><!--");
  EXPECT_EQ(page.find("</script><!--"), std::string::npos);
  // Library text that would switch a <script> into its escaped states is refused, not inlined.
  a.three_js = "var s = '<!--<script>';";
  EXPECT_THROW(replay_page(a, data), std::runtime_error);
}

}  // namespace
}  // namespace gaitlab::steve
