#include "core/physics_mujoco.hpp"

#include "core/error.hpp"
#include "core/ground_contacts.hpp"
#include "core/servo_state.hpp"

#ifdef GAITLAB_HAVE_MUJOCO
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#endif

namespace gaitlab {

#ifndef GAITLAB_HAVE_MUJOCO

bool mujoco_available() {
  return false;
}
std::string mujoco_version() {
  return "";
}

struct MujocoWorld::Impl {};

MujocoWorld::MujocoWorld(const MultiBodyModel&, const PhysicsOptions&,
                         const std::vector<std::string>&) {
  throw InputError(
      "this build has no MuJoCo: install libmujoco-dev (tools/setup.sh does) and rebuild, or use "
      "--engine bullet");
}
MujocoWorld::~MujocoWorld() = default;
void MujocoWorld::reset(const Eigen::Isometry3d&, const std::vector<double>&) {}
void MujocoWorld::set_targets(const std::vector<double>&) {}
void MujocoWorld::step_physics() {}
void MujocoWorld::read_contacts() {}
Sensors MujocoWorld::sensors() const {
  return {};
}
Eigen::Isometry3d MujocoWorld::link_pose(int) const {
  return Eigen::Isometry3d::Identity();
}
Eigen::Vector3d MujocoWorld::centre_of_mass() const {
  return Eigen::Vector3d::Zero();
}
long MujocoWorld::torque_reversals() const {
  return 0;
}
bool MujocoWorld::blown_up() const {
  return true;
}
bool MujocoWorld::body_touches_ground() const {
  return false;
}
bool MujocoWorld::touches_ground(int) const {
  return false;
}
std::vector<std::pair<int, int>> MujocoWorld::touching(const std::vector<int>&,
                                                       const std::vector<int>&) const {
  return {};
}
const std::string& MujocoWorld::mjcf() const {
  static const std::string none;
  return none;
}

#else

bool mujoco_available() {
  return true;
}
std::string mujoco_version() {
  return mj_versionString();
}

namespace {

// prefix + name by append (GCC 12 warns falsely, -Wrestrict, on "literal" + std::string).
std::string named(const char* prefix, const std::string& name) {
  std::string out(prefix);
  out.append(name);
  return out;
}

// MuJoCo reports through global hooks. A warning (e.g. a bad acceleration, after which MuJoCo
// resets the data) is counted in mjData::warning and read by blown_up(), so it is not printed; an
// error (out of memory in the arena, a bad model) becomes an exception instead of exit().
void quiet_warning(const char*) {}
[[noreturn]] void throwing_error(const char* msg) {
  throw std::runtime_error(named("MuJoCo: ", msg));
}
void install_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_warning = quiet_warning;
    mju_user_error = throwing_error;
  });
}

// Shortest text that reads back as the same double.
std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}
std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
// Names go into attribute values: escape what XML gives meaning to there.
std::string xml_attr(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}
std::string pose(const Eigen::Isometry3d& t) {
  return "pos=\"" + vec(t.translation()) + "\" quat=\"" + quat(t.linear()) + "\"";
}

bool implicit_damping(const PhysicsOptions& o) {
  return o.servo == PhysicsOptions::Servo::implicit_damping;
}

// The model as MJCF. Bodies are named by URDF link (b:<link>), joints by URDF joint (j:<joint>),
// geoms by link index and collision index (g<link>_<k>), so the world finds everything by name.
std::string write_mjcf(const MultiBodyModel& model, const PhysicsOptions& o) {
  std::ostringstream x;
  const double dt = o.control_period / o.substeps;
  // Euler with the servo's damping as joint damping, which MuJoCo's Euler integrator takes
  // implicitly (at the step's end velocity), the spring explicitly: the implicit_damping law.
  x << "<mujoco model=\"gaitlab\">\n"
    << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" fusestatic=\""
    << (o.merge_fixed_links ? "true" : "false") << "\"/>\n"
    << "  <option timestep=\"" << num(dt) << "\" gravity=\"0 0 " << num(-o.gravity)
    << "\" integrator=\"Euler\"/>\n"
    << "  <size njmax=\"500\" nconmax=\"200\"/>\n"
    // Contacts: robot geoms meet the ground only (self_collision: each other too). A contact
    // within 1 mm is reported (the foot buttons, as Bullet's contact threshold) but acts only
    // once the shapes touch: margin - gap = 0.
    << "  <default>\n    <geom contype=\"1\" conaffinity=\"" << (o.self_collision ? 1 : 0)
    << "\" condim=\"3\" friction=\"" << num(o.ground_friction)
    << " 0 0\" margin=\"0.001\" gap=\"0.001\"/>\n  </default>\n"
    << "  <worldbody>\n"
    << "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"0\" "
       "conaffinity=\"1\"/>\n";
  std::vector<std::vector<int>> children(model.links.size());
  for (std::size_t i = 1; i < model.links.size(); ++i) children[model.links[i].parent].push_back(i);
  const double damping = implicit_damping(o) ? o.kd : 0.0;
  std::function<void(int, int)> body = [&](int i, int depth) {
    const auto& l = model.links[i];
    const std::string pad(2 * depth + 4, ' ');
    x << pad << "<body name=\"b:" << xml_attr(l.name) << "\" "
      << pose(i == 0 ? Eigen::Isometry3d::Identity() : l.parent_to_joint) << ">\n";
    if (i == 0)
      x << pad << "  <freejoint name=\"root\"/>\n";
    else if (l.revolute)
      // No joint limit: the servo clamps its set point to the limits, as in the Bullet world.
      x << pad << "  <joint name=\"j:" << xml_attr(l.joint) << "\" type=\"hinge\" axis=\""
        << vec(l.axis) << "\" limited=\"false\" damping=\"" << num(damping) << "\"/>\n";
    if (l.mass > 0)
      x << pad << "  <inertial " << pose(l.com) << " mass=\"" << num(l.mass) << "\" diaginertia=\""
        << vec(l.principal) << "\"/>\n";
    for (std::size_t k = 0; k < l.collisions.size(); ++k) {
      const auto& c = l.collisions[k];
      const Eigen::Isometry3d at = l.com * c.in_com;
      x << pad << "  <geom name=\"g" << i << "_" << k << "\" " << pose(at) << " ";
      switch (c.shape) {
        case MultiBodyModel::Shape::box:
          x << "type=\"box\" size=\"" << vec(c.size / 2) << "\"";
          break;
        case MultiBodyModel::Shape::cylinder:
          x << "type=\"cylinder\" size=\"" << num(c.size.x()) << " " << num(c.size.z() / 2) << "\"";
          break;
        case MultiBodyModel::Shape::sphere:
          x << "type=\"sphere\" size=\"" << num(c.size.x()) << "\"";
          break;
      }
      x << "/>\n";
    }
    for (int c : children[i]) body(c, depth + 1);
    x << pad << "</body>\n";
  };
  body(0, 0);
  x << "  </worldbody>\n  <actuator>\n";
  for (int j : model.joints)
    x << "    <motor joint=\"j:" << xml_attr(model.links[j].joint) << "\"/>\n";
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

// One compiled model per MJCF text, shared read-only (mj_step takes it const).
std::shared_ptr<const mjModel> compiled(const std::string& mjcf) {
  static std::mutex mutex;
  static std::map<std::string, std::shared_ptr<const mjModel>> cache;
  std::lock_guard<std::mutex> lock(mutex);
  if (auto it = cache.find(mjcf); it != cache.end()) return it->second;
  // A virtual file: mj_loadXML of 2.2.2 reads no strings, and no temporary file is written.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const char* name = "gaitlab.xml";
  if (mj_makeEmptyFileVFS(&vfs, name, static_cast<int>(mjcf.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot make the model's virtual file");
  std::memcpy(vfs.filedata[vfs.nfile - 1], mjcf.data(), mjcf.size());
  char err[1000] = "";
  mjModel* m = mj_loadXML(name, &vfs, err, sizeof err);
  mj_deleteVFS(&vfs);
  if (!m) throw InputError(named("MuJoCo cannot compile the robot model: ", err));
  std::shared_ptr<const mjModel> shared(
      m, [](const mjModel* p) { mj_deleteModel(const_cast<mjModel*>(p)); });
  cache.emplace(mjcf, shared);
  return shared;
}

// mjData kept for reuse by this thread, per model: a rollout's World then resets one
// (mj_resetData, as reset() does anyway) instead of allocating and clearing a fresh arena
// (0.7 ms, and page faults that two threads take in turn). Models are never freed (the cache
// above), so a model pointer names one model for the process's life.
struct DataPool {
  std::vector<std::pair<const mjModel*, mjData*>> free;
  ~DataPool() {
    for (auto& [m, d] : free) mj_deleteData(d);
  }
  mjData* take(const mjModel* m) {
    for (std::size_t k = 0; k < free.size(); ++k)
      if (free[k].first == m) {
        mjData* d = free[k].second;
        free.erase(free.begin() + static_cast<std::ptrdiff_t>(k));
        return d;
      }
    return mj_makeData(m);
  }
  void give(const mjModel* m, mjData* d) {
    if (free.size() < 4) {
      free.emplace_back(m, d);
    } else {
      mj_deleteData(d);
    }
  }
};
DataPool& data_pool() {
  thread_local DataPool pool;
  return pool;
}

}  // namespace

struct MujocoWorld::Impl {
  const MultiBodyModel* model = nullptr;
  PhysicsOptions options;
  std::string mjcf;
  std::shared_ptr<const mjModel> m;
  mjData* d = nullptr;
  double dt = 0;
  int ground_geom = -1;
  int root_qpos = 0, root_dof = 0;
  std::vector<int> qpos, dof;  // per revolute joint
  std::vector<int> body_of;    // per URDF link: its MuJoCo body (fused links: the parent's)
  std::vector<Eigen::Isometry3d> in_body;    // per URDF link: its frame in that body's frame
  std::vector<int> geom_link;                // per geom: URDF link, -1 for the ground
  std::vector<std::vector<int>> link_geoms;  // per URDF link
  ServoState servo;                          // targets, set points, torques, reversals
  GroundContacts contacts;
  mutable bool kinematics_fresh = false;

  ~Impl() {
    if (d) data_pool().give(m.get(), d);
  }
  // xpos, xquat, xipos and geom_xpos of the current qpos (mj_step leaves them at the step's
  // start); recomputing them does not change the next step.
  void kinematics() const {
    if (kinematics_fresh) return;
    mj_kinematics(m.get(), d);
    kinematics_fresh = true;
  }
};

MujocoWorld::MujocoWorld(const MultiBodyModel& model, const PhysicsOptions& options,
                         const std::vector<std::string>& contact_links)
    : impl_(std::make_unique<Impl>()) {
  if (options.servo != PhysicsOptions::Servo::implicit_damping &&
      options.servo != PhysicsOptions::Servo::explicit_pd)
    throw InputError(std::string("--servo ") + servo_name(options.servo) +
                     " is Bullet's; on MuJoCo use implicit_damping or explicit_pd");
  install_handlers();
  auto& s = *impl_;
  s.model = &model;
  s.options = options;
  s.dt = options.control_period / options.substeps;
  s.mjcf = write_mjcf(model, options);
  s.m = compiled(s.mjcf);
  const mjModel* m = s.m.get();
  s.d = data_pool().take(m);
  if (!s.d) throw std::runtime_error("MuJoCo: mj_makeData failed");
  const int root_joint = mj_name2id(m, mjOBJ_JOINT, "root");
  s.root_qpos = m->jnt_qposadr[root_joint];
  s.root_dof = m->jnt_dofadr[root_joint];
  for (int j : model.joints) {
    const int id = mj_name2id(m, mjOBJ_JOINT, named("j:", model.links[j].joint).c_str());
    s.qpos.push_back(m->jnt_qposadr[id]);
    s.dof.push_back(m->jnt_dofadr[id]);
  }
  const std::size_t nl = model.links.size();
  s.body_of.assign(nl, 0);
  s.in_body.assign(nl, Eigen::Isometry3d::Identity());
  for (std::size_t i = 0; i < nl; ++i) {
    const int b = mj_name2id(m, mjOBJ_BODY, named("b:", model.links[i].name).c_str());
    if (b >= 0) {
      s.body_of[i] = b;
      continue;
    }
    // Fused into its parent by fusestatic (merge_fixed_links).
    const int p = model.links[i].parent;
    s.body_of[i] = s.body_of[p];
    s.in_body[i] = s.in_body[p] * model.links[i].parent_to_joint;
  }
  s.ground_geom = mj_name2id(m, mjOBJ_GEOM, "ground");
  s.geom_link.assign(m->ngeom, -1);
  s.link_geoms.assign(nl, {});
  for (std::size_t i = 0; i < nl; ++i)
    for (std::size_t k = 0; k < model.links[i].collisions.size(); ++k) {
      const std::string name = named("g", std::to_string(i)).append("_").append(std::to_string(k));
      const int g = mj_name2id(m, mjOBJ_GEOM, name.c_str());
      s.geom_link[g] = static_cast<int>(i);
      s.link_geoms[i].push_back(g);
    }
  s.contacts.init(model, contact_links);
  reset(Eigen::Isometry3d::Identity(), std::vector<double>(model.joints.size(), 0.0));
}

MujocoWorld::~MujocoWorld() = default;

const std::string& MujocoWorld::mjcf() const {
  return impl_->mjcf;
}

void MujocoWorld::reset(const Eigen::Isometry3d& base_pose, const std::vector<double>& q) {
  auto& s = *impl_;
  const mjModel* m = s.m.get();
  mj_resetData(m, s.d);
  const Eigen::Vector3d t = base_pose.translation();
  const Eigen::Quaterniond r(base_pose.linear());
  double* root = s.d->qpos + s.root_qpos;
  for (int k = 0; k < 3; ++k) root[k] = t[k];
  root[3] = r.w();
  root[4] = r.x();
  root[5] = r.y();
  root[6] = r.z();
  for (std::size_t k = 0; k < q.size(); ++k) s.d->qpos[s.qpos[k]] = q[k];
  mj_forward(m, s.d);
  s.kinematics_fresh = true;
  s.servo.reset(q);
  s.contacts.clear();
}

void MujocoWorld::set_targets(const std::vector<double>& q_target) {
  impl_->servo.targets = q_target;
}

void MujocoWorld::step_physics() {
  auto& s = *impl_;
  const mjModel* m = s.m.get();
  const auto& model = *s.model;
  const bool implicit = implicit_damping(s.options);
  s.servo.begin_step();
  for (std::size_t k = 0; k < model.joints.size(); ++k) {
    const auto& l = model.links[model.joints[k]];
    s.servo.slew(k, l, s.dt);
    const double q = s.d->qpos[s.qpos[k]];
    const double qd = s.d->qvel[s.dof[k]];
    // tau = kp (s - q) - kd qd', clamped at the effort. implicit_damping: the joint damping
    // subtracts kd qd' at the step's end velocity, so the motor adds back kd qd of the step's
    // start to the law clamped there. Unsaturated, the total is the law exactly; saturated, it is
    // the effort plus kd (qd - qd'): the drive clamped and the motor's back-EMF damping beside it,
    // a DC motor's torque-speed line, where Bullet's solved row clamps the total. The presets
    // never saturate; the trained walks of results/thesis do in 0.6-2% of joint samples, and
    // there reach 1.07-1.25 N m (robots/steve/README.md, "Two engines"). explicit_pd clamps the
    // total on both engines. A prediction of qd' from the last step's change was tried and made
    // it worse (2.95 N m on the trained tripod).
    const double law = s.servo.pd(k, l, q, qd, s.options);
    s.d->ctrl[k] = implicit ? law + s.options.kd * qd : law;
  }
  mj_step(m, s.d);
  s.kinematics_fresh = false;
  for (std::size_t k = 0; k < model.joints.size(); ++k)
    s.servo.torque[k] = implicit ? s.d->ctrl[k] - s.options.kd * s.d->qvel[s.dof[k]] : s.d->ctrl[k];
  s.servo.count_reversals(model);
}

void MujocoWorld::read_contacts() {
  auto& s = *impl_;
  // The contacts of the last physics step (found at its start, as Bullet's manifolds are).
  s.contacts.clear();
  for (int c = 0; c < s.d->ncon; ++c) {
    const mjContact& con = s.d->contact[c];
    const int a = con.geom1, b = con.geom2;
    if (a != s.ground_geom && b != s.ground_geom) continue;  // robot-robot (self-collision)
    const int link = s.geom_link[a == s.ground_geom ? b : a];
    if (link >= 0) s.contacts.touch(link);
  }
}

Eigen::Isometry3d MujocoWorld::link_pose(int link) const {
  auto& s = *impl_;
  s.kinematics();
  const int b = s.body_of.at(link);
  const double* p = s.d->xpos + 3 * b;
  const double* q = s.d->xquat + 4 * b;
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  t.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return t * s.in_body[link];
}

Eigen::Vector3d MujocoWorld::centre_of_mass() const {
  auto& s = *impl_;
  s.kinematics();
  const mjModel* m = s.m.get();
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (int b = 1; b < m->nbody; ++b) {
    const double* p = s.d->xipos + 3 * b;
    sum += m->body_mass[b] * Eigen::Vector3d(p[0], p[1], p[2]);
    mass += m->body_mass[b];
  }
  return sum / mass;
}

Sensors MujocoWorld::sensors() const {
  auto& s = *impl_;
  Sensors out;
  const double* root = s.d->qpos + s.root_qpos;
  out.base_position = Eigen::Vector3d(root[0], root[1], root[2]);
  out.base_orientation = Eigen::Quaterniond(root[3], root[4], root[5], root[6]).normalized();
  // A free joint's velocity: linear of the body frame's origin in world axes, angular in the
  // body's own axes, which is what the gyro (fixed to base_link) reads.
  const double* v = s.d->qvel + s.root_dof;
  out.base_velocity = Eigen::Vector3d(v[0], v[1], v[2]);
  out.gyro = Eigen::Vector3d(v[3], v[4], v[5]);
  const std::size_t nj = s.qpos.size();
  out.q.resize(nj);
  out.qd.resize(nj);
  out.tau.resize(nj);
  for (std::size_t k = 0; k < nj; ++k) {
    out.q[k] = s.d->qpos[s.qpos[k]];
    out.qd[k] = s.d->qvel[s.dof[k]];
    out.tau[k] = s.servo.torque[k];
  }
  out.contact = s.contacts.buttons();
  return out;
}

long MujocoWorld::torque_reversals() const {
  return impl_->servo.reversals;
}

bool MujocoWorld::blown_up() const {
  auto& s = *impl_;
  // MuJoCo repairs a bad state itself (a reset after a bad position, velocity or acceleration;
  // a bad control set to 0) and counts it: any of them makes the rollout a failure.
  for (int w : {mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC, mjWARN_BADCTRL})
    if (s.d->warning[w].number > 0) return true;
  const mjModel* m = s.m.get();
  for (int i = 0; i < m->nq; ++i)
    if (!std::isfinite(s.d->qpos[i])) return true;
  const double* v = s.d->qvel + s.root_dof;
  if (!(Eigen::Vector3d(v[0], v[1], v[2]).norm() < s.options.max_speed)) return true;
  if (!(Eigen::Vector3d(v[3], v[4], v[5]).norm() < 10 * s.options.max_speed)) return true;
  for (int k : s.dof)
    if (!(std::abs(s.d->qvel[k]) <= 10 * s.options.max_speed)) return true;
  return false;
}

bool MujocoWorld::body_touches_ground() const {
  return impl_->contacts.body();
}

bool MujocoWorld::touches_ground(int link) const {
  return impl_->contacts.touches(link);
}

std::vector<std::pair<int, int>> MujocoWorld::touching(const std::vector<int>& links,
                                                       const std::vector<int>& group) const {
  auto& s = *impl_;
  if (group.size() != links.size()) throw InputError("World::touching: one group per link");
  s.kinematics();
  const mjModel* m = s.m.get();
  const int n = static_cast<int>(s.link_geoms.size());
  // MuJoCo's own narrowphase for the pair, at margin 0: touching or interpenetrating. A query
  // only, as in Bullet: no contact is added to the step.
  auto geoms_touch = [&](int g1, int g2) {
    const Eigen::Map<const Eigen::Vector3d> p1(s.d->geom_xpos + 3 * g1),
        p2(s.d->geom_xpos + 3 * g2);
    if ((p1 - p2).norm() > m->geom_rbound[g1] + m->geom_rbound[g2]) return false;
    if (m->geom_type[g1] > m->geom_type[g2]) std::swap(g1, g2);
    const mjfCollision f = mjCOLLISIONFUNC[m->geom_type[g1]][m->geom_type[g2]];
    if (!f) return false;
    mjContact con[mjMAXCONPAIR];
    const int found = f(m, s.d, con, g1, g2, 0);
    for (int c = 0; c < found; ++c)
      if (con[c].dist <= 0) return true;
    return false;
  };
  std::vector<std::pair<int, int>> out;
  for (std::size_t k = 0; k < links.size(); ++k)
    for (std::size_t j = k + 1; j < links.size(); ++j) {
      if (group[k] == group[j] || links[k] < 0 || links[k] >= n || links[j] < 0 || links[j] >= n)
        continue;
      bool hit = false;
      for (int g1 : s.link_geoms[links[k]])
        for (int g2 : s.link_geoms[links[j]]) hit = hit || geoms_touch(g1, g2);
      if (hit) out.emplace_back(static_cast<int>(k), static_cast<int>(j));
    }
  return out;
}

#endif

}  // namespace gaitlab
