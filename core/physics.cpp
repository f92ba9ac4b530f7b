#include "core/physics.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>
#include <urdf_model/model.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>

#include "core/error.hpp"
#include "core/ground_contacts.hpp"
#include "core/physics_mujoco.hpp"
#include "core/servo_state.hpp"
#include "core/urdf_model.hpp"

namespace gaitlab {

bool PhysicsOptions::valid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(control_period > 0) || !std::isfinite(control_period))
    return fail("control_period must be > 0 s, got " + std::to_string(control_period));
  if (substeps < 1 || substeps > kMaxSubsteps)
    return fail("substeps must be in 1.." + std::to_string(kMaxSubsteps) + ", got " +
                std::to_string(substeps));
  if (solver_iterations < 1)
    return fail("solver_iterations must be >= 1, got " + std::to_string(solver_iterations));
  if (!(ground_friction >= 0))
    return fail("ground_friction must be >= 0, got " + std::to_string(ground_friction));
  if (!(servo_gain > 0)) return fail("servo_gain must be > 0, got " + std::to_string(servo_gain));
  if (!(kp > 0) || !std::isfinite(kp)) return fail("kp must be > 0, got " + std::to_string(kp));
  if (!(kd >= 0) || !std::isfinite(kd)) return fail("kd must be >= 0, got " + std::to_string(kd));
  if (servo == Servo::implicit_damping && !(kd > 0))
    return fail("the implicit_damping servo needs kd > 0");
  if (!(solver_residual >= 0) || !std::isfinite(solver_residual))
    return fail("solver_residual must be >= 0, got " + std::to_string(solver_residual));
  return true;
}

const char* servo_name(PhysicsOptions::Servo servo) {
  switch (servo) {
    case PhysicsOptions::Servo::implicit_damping:
      return "implicit_damping";
    case PhysicsOptions::Servo::implicit_pd:
      return "implicit_pd";
    case PhysicsOptions::Servo::explicit_pd:
      return "explicit_pd";
    case PhysicsOptions::Servo::motor:
      return "motor";
  }
  return "?";
}

PhysicsOptions::Servo servo_from_name(const std::string& name, const std::string& flag) {
  for (auto s : {PhysicsOptions::Servo::implicit_damping, PhysicsOptions::Servo::implicit_pd,
                 PhysicsOptions::Servo::explicit_pd, PhysicsOptions::Servo::motor})
    if (name == servo_name(s)) return s;
  throw InputError(flag + " must be implicit_damping, implicit_pd, explicit_pd or motor, got '" +
                   name + "'");
}

std::string PhysicsOptions::servo_description() const {
  char buf[160];
  if (servo == Servo::motor)
    std::snprintf(buf, sizeof buf, "motor gain=%.9g 1/s", servo_gain);
  else
    std::snprintf(buf, sizeof buf, "%s kp=%.9g kd=%.9g N m/rad, N m s/rad", servo_name(servo), kp,
                  kd);
  return buf;
}

const char* engine_name(PhysicsOptions::Engine engine) {
  return engine == PhysicsOptions::Engine::mujoco ? "mujoco" : "bullet";
}

bool engine_available(PhysicsOptions::Engine engine) {
  return engine == PhysicsOptions::Engine::bullet || mujoco_available();
}

PhysicsOptions::Engine engine_from_name(const std::string& name, const std::string& flag) {
  for (auto e : {PhysicsOptions::Engine::bullet, PhysicsOptions::Engine::mujoco}) {
    if (name != engine_name(e)) continue;
    if (!engine_available(e))
      throw InputError(flag +
                       " mujoco: this build has no MuJoCo; install libmujoco-dev (tools/setup.sh "
                       "does) and rebuild");
    return e;
  }
  throw InputError(flag + " must be bullet or mujoco, got '" + name + "'");
}

std::string PhysicsOptions::engine_description() const {
  if (engine == Engine::mujoco) return "mujoco " + mujoco_version();
  const int v = btGetVersion();
  return "bullet " + std::to_string(v / 100) + "." + std::to_string(v % 100);
}

std::string PhysicsOptions::solver_description() const {
  // MuJoCo's defaults (MJCF <option> not set): Newton, 100 iterations, tolerance 1e-8.
  if (engine == Engine::mujoco) return "Newton iterations=100 tolerance=1e-08 cone=pyramidal Euler";
  char buf[96];
  std::snprintf(buf, sizeof buf, "iterations=%d residual=%.9g (N s)^2", solver_iterations,
                solver_residual);
  return buf;
}

namespace {

btVector3 bt(const Eigen::Vector3d& v) {
  return btVector3(v.x(), v.y(), v.z());
}
btQuaternion bt(const Eigen::Quaterniond& q) {
  return btQuaternion(q.x(), q.y(), q.z(), q.w());
}
btTransform bt(const Eigen::Isometry3d& t) {
  return btTransform(bt(Eigen::Quaterniond(t.linear())), bt(Eigen::Vector3d(t.translation())));
}
Eigen::Vector3d eig(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Isometry3d eig(const btTransform& t) {
  const btQuaternion q = t.getRotation();
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::Quaterniond(q.w(), q.x(), q.y(), q.z()).toRotationMatrix();
  out.translation() = eig(t.getOrigin());
  return out;
}

constexpr int kGroundGroup = 1;
constexpr int kRobotGroup = 2;

}  // namespace

MultiBodyModel MultiBodyModel::from_urdf(const urdf::ModelInterface& urdf,
                                         const std::map<std::string, double>& mass_override) {
  MultiBodyModel model;
  auto root = urdf.getRoot();
  if (!root) throw InputError("URDF has no root link");
  for (auto& [name, mass] : mass_override) {
    if (!urdf.getLink(name)) throw InputError("mass override: URDF has no link '" + name + "'");
    if (!(mass > 0) || !std::isfinite(mass))
      throw InputError("mass override for '" + name + "' must be > 0 kg, got " +
                       std::to_string(mass));
  }
  // Depth-first, children sorted by name so the link order never depends on map internals.
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& l, int parent) {
    Link link;
    link.name = l.name;
    link.parent = parent;
    if (auto j = l.parent_joint) {
      link.joint = j->name;
      link.parent_to_joint = to_isometry(j->parent_to_joint_origin_transform);
      if (j->type == urdf::Joint::REVOLUTE || j->type == urdf::Joint::CONTINUOUS) {
        link.revolute = true;
        link.axis = Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z).normalized();
        if (!link.axis.allFinite()) throw InputError("joint '" + j->name + "' has a zero axis");
        if (j->type == urdf::Joint::CONTINUOUS || !j->limits) {
          link.lower = -M_PI * 1e3;
          link.upper = M_PI * 1e3;
        } else {
          link.lower = j->limits->lower;
          link.upper = j->limits->upper;
        }
        link.effort = j->limits ? j->limits->effort : 0.0;
        link.velocity = j->limits ? j->limits->velocity : 0.0;
        if (!(link.effort > 0) || !(link.velocity > 0))
          throw InputError("joint '" + j->name + "' needs effort and velocity limits > 0");
      } else if (j->type != urdf::Joint::FIXED) {
        throw InputError("joint '" + j->name +
                         "': only revolute, continuous and fixed joints are "
                         "supported");
      }
    }
    if (auto in = l.inertial) {
      Eigen::Matrix3d inertia;
      inertia << in->ixx, in->ixy, in->ixz, in->ixy, in->iyy, in->iyz, in->ixz, in->iyz, in->izz;
      double mass = in->mass;
      if (auto it = mass_override.find(l.name); it != mass_override.end()) {
        inertia *= it->second / mass;
        mass = it->second;
      }
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig_solver(inertia);
      Eigen::Matrix3d axes = eig_solver.eigenvectors();
      if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
      link.mass = mass;
      link.principal = eig_solver.eigenvalues();
      link.com = to_isometry(in->origin);
      link.com.linear() = link.com.linear() * axes;
    }
    for (auto& c : l.collision_array) {
      if (!c || !c->geometry) continue;
      Collision col;
      col.in_com = link.com.inverse() * to_isometry(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          auto& b = static_cast<const urdf::Box&>(*c->geometry);
          col.shape = Shape::box;
          col.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          auto& cy = static_cast<const urdf::Cylinder&>(*c->geometry);
          col.shape = Shape::cylinder;
          col.size = Eigen::Vector3d(cy.radius, cy.radius, cy.length);
          break;
        }
        case urdf::Geometry::SPHERE: {
          auto& s = static_cast<const urdf::Sphere&>(*c->geometry);
          col.shape = Shape::sphere;
          col.size = Eigen::Vector3d::Constant(s.radius);
          break;
        }
        default:
          throw InputError("link '" + l.name + "': only box, cylinder and sphere collisions");
      }
      link.collisions.push_back(col);
    }
    const int index = static_cast<int>(model.links.size());
    if (link.revolute) model.joints.push_back(index);
    model.links.push_back(link);
    std::vector<urdf::LinkSharedPtr> children = l.child_links;
    std::sort(children.begin(), children.end(),
              [](const auto& a, const auto& b) { return a->name < b->name; });
    for (auto& c : children) visit(*c, index);
  };
  visit(*root, -1);
  if (!(model.links[0].mass > 0))
    throw InputError("URDF root link '" + root->name + "' has no mass");
  for (auto& l : model.links)
    if (l.revolute && !(l.mass > 0))
      throw InputError("link '" + l.name + "' moves on a joint but has no mass");
  return model;
}

int MultiBodyModel::link_index(const std::string& name) const {
  for (std::size_t i = 0; i < links.size(); ++i)
    if (links[i].name == name) return static_cast<int>(i);
  throw InputError("model has no link '" + name + "'");
}

int MultiBodyModel::joint_index(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (links[joints[i]].joint == name) return static_cast<int>(i);
  throw InputError("model has no revolute joint '" + name + "'");
}

double MultiBodyModel::total_mass() const {
  double m = 0;
  for (auto& l : links) m += l.mass;
  return m;
}

namespace {

// A PD servo of one joint as a soft row of Bullet's constraint solve, beside the contacts, so
// the joint's effective inertia is the whole articulated body's (feet down or not) and the row's
// impulse bound (effort x dt) is the torque clamp. With the spring taken at q + theta dt qd'
// (theta 0: at the step's start; 1: at its end, backward Euler, the stable PD of Tan, Liu and
// Turk 2011) and the damping at the step's end velocity qd', tau = kp (s - q - theta dt qd') -
// kd qd' gives an impulse lambda = dt tau that satisfies
//   qd' + lambda / (dt k) = kp (s - q) / k,   k = theta kp dt + kd,
// a velocity row with constraint force mixing 1 / (dt k) (ODE's ERP/CFM form of a
// spring-damper). theta = 1 is stable at any step but damps the body's fast modes numerically
// (the basic walk's gyro -20% at the default step against a 4x finer one); theta = 0, the
// default servo, keeps the spring explicit (stable while (kp a) dt^2 < 4 + 2 kd a dt, a the
// joint's inverse inertia: 1.5 < 10 for STEVE's knee at twice the default stiffness) and
// converges (robots/steve/README.md, "Servo integration"). The row is filled here rather than
// by btMultiBodyJointMotor, whose fill also works through a zero Jacobian for the parent side:
// one response column M^-1 J^T per servo instead of two, and a one-sided row in the solve.
class ImplicitServo : public btMultiBodyConstraint {
 public:
  ImplicitServo(btMultiBody* body, int link, double kp, double kd, double theta, double max_impulse)
      : btMultiBodyConstraint(body, nullptr, link, -1, 1, true,
                              MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR),
        kp_(kp),
        kd_(kd),
        theta_(theta) {
    m_maxAppliedImpulse = max_impulse;
    finalizeMultiDof();  // sizes m_data, where the solver writes the applied impulse back
  }
  void set_setpoint(double s) { setpoint_ = s; }
  void finalizeMultiDof() override {
    allocateJacobiansMultiDof();
    m_numDofsFinalized = m_jacSizeBoth;
  }
  int getIslandIdA() const override {  // as btMultiBodyJointMotor's: -1 without a collider
    const auto* c = m_bodyA->getLink(m_linkA).m_collider;
    if (!c) c = m_bodyA->getBaseCollider();
    return c ? c->getIslandTag() : -1;
  }
  int getIslandIdB() const override { return getIslandIdA(); }
  void debugDraw(btIDebugDraw*) override {}
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override {
    btMultiBody* body = m_bodyA;
    const int ndof = body->getNumDofs() + 6;
    const int dof = 6 + body->getLink(m_linkA).m_dofOffset;
    btMultiBodySolverConstraint& row = rows.expandNonInitializing();
    row = btMultiBodySolverConstraint();
    row.m_multiBodyA = body;
    row.m_linkA = m_linkA;
    row.m_deltaVelAindex = body->getCompanionId();
    if (row.m_deltaVelAindex < 0) {
      row.m_deltaVelAindex = data.m_deltaVelocities.size();
      body->setCompanionId(row.m_deltaVelAindex);
      data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
    }
    row.m_jacAindex = data.m_jacobians.size();
    data.m_jacobians.resize(row.m_jacAindex + ndof);
    data.m_deltaVelocitiesUnitImpulse.resize(row.m_jacAindex + ndof);
    btScalar* jac = &data.m_jacobians[row.m_jacAindex];
    std::fill(jac, jac + ndof, btScalar(0));
    jac[dof] = 1;
    btScalar* response = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
    body->calcAccelerationDeltasMultiDof(jac, response, data.scratch_r, data.scratch_v);
    const double dt = info.m_timeStep;
    const double k = kp_ * theta_ * dt + kd_;
    const double target_velocity = kp_ * (setpoint_ - body->getJointPos(m_linkA)) / k;
    const double cfm = 1.0 / (dt * k);
    // Sequential impulses on a soft row: d lambda = (v* - J v - cfm lambda) / (J M^-1 J^T + cfm).
    row.m_jacDiagABInv = 1.0 / (response[dof] + cfm);
    row.m_rhs = (target_velocity - body->getVelocityVector()[dof]) * row.m_jacDiagABInv;
    row.m_cfm = cfm * row.m_jacDiagABInv;
    row.m_lowerLimit = -m_maxAppliedImpulse;
    row.m_upperLimit = m_maxAppliedImpulse;
    row.m_appliedImpulse = 0;
    row.m_appliedPushImpulse = 0;
    row.m_rhsPenetration = 0;
    row.m_friction = 0;
    row.m_orgConstraint = this;
    row.m_orgDofIndex = 0;
    // The joint axis in world frame, for Bullet's constraint-force write-back (joint feedback).
    const btVector3 axis = quatRotate(body->getLink(m_linkA).m_cachedWorldTransform.getRotation(),
                                      body->getLink(m_linkA).m_axes[0].m_topVec);
    row.m_contactNormal1.setZero();
    row.m_contactNormal2.setZero();
    row.m_relpos1CrossNormal = axis;
    row.m_relpos2CrossNormal = -axis;
  }

 private:
  double kp_, kd_, theta_, setpoint_ = 0;
};

}  // namespace

struct World::Impl {
  btDefaultCollisionConfiguration* config = nullptr;
  std::unique_ptr<btCollisionDispatcher> dispatcher;
  std::unique_ptr<btDbvtBroadphase> broadphase;
  std::unique_ptr<btMultiBodyConstraintSolver> solver;
  std::unique_ptr<btMultiBodyDynamicsWorld> world;
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;  // index = body index
  std::vector<std::unique_ptr<btMultiBodyJointMotor>> motors;       // motor servos
  std::vector<std::unique_ptr<ImplicitServo>> servos;               // solved servos, per joint
  std::vector<std::unique_ptr<btMultiBodyJointLimitConstraint>> limits;
  std::unique_ptr<btStaticPlaneShape> ground_shape;
  std::unique_ptr<btCollisionObject> ground;
  // Bodies: 0 is the root, body b > 0 is Bullet link b - 1. Every URDF link belongs to one body
  // (its own, or with merge_fixed_links its nearest ancestor on a revolute joint, or the root).
  std::vector<int> body_of;                  // per URDF link
  std::vector<bool> alone;                   // per URDF link: the only link of its body
  std::vector<Eigen::Isometry3d> in_com;     // per URDF link: its frame in its body's COM frame
  std::vector<Eigen::Isometry3d> body_com;   // per body: COM frame (principal axes) in head frame
  std::vector<double> body_mass;             // per body: URDF mass (massless helpers count 0)
  std::vector<std::vector<int>> child_link;  // per body: URDF link of each compound child
  // touching() of a merged link: its own shapes, placed as in its body's compound.
  std::vector<std::unique_ptr<btCompoundShape>> query_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> query;  // per URDF link; null when alone
  std::vector<int> joint_link;                            // per revolute joint: Bullet link
  ServoState servo;                                       // targets, set points, torques, reversals
  GroundContacts contacts;
  double dt = 0;
  ~Impl() {
    if (world) {
      for (auto& m : motors) world->removeMultiBodyConstraint(m.get());
      for (auto& m : servos) world->removeMultiBodyConstraint(m.get());
      for (auto& l : limits) world->removeMultiBodyConstraint(l.get());
      for (auto& c : colliders)
        if (c) world->removeCollisionObject(c.get());
      if (ground) world->removeCollisionObject(ground.get());
      if (body) world->removeMultiBody(body.get());
    }
    world.reset();
    solver.reset();
    broadphase.reset();
    dispatcher.reset();
    delete config;
  }
};

namespace {

std::unique_ptr<btCollisionShape> make_shape(const MultiBodyModel::Collision& c) {
  std::unique_ptr<btCollisionShape> shape;
  switch (c.shape) {
    case MultiBodyModel::Shape::box:
      shape = std::make_unique<btBoxShape>(bt(Eigen::Vector3d(c.size / 2)));
      break;
    case MultiBodyModel::Shape::cylinder:
      shape = std::make_unique<btCylinderShapeZ>(btVector3(c.size.x(), c.size.y(), c.size.z() / 2));
      break;
    case MultiBodyModel::Shape::sphere:
      shape = std::make_unique<btSphereShape>(c.size.x());
      break;
  }
  shape->setMargin(0.001);
  return shape;
}

}  // namespace

World::World(const MultiBodyModel& model, const PhysicsOptions& options,
             const std::vector<std::string>& contact_links)
    : model_(model), options_(options) {
  std::string why;
  if (!options.valid(&why)) throw InputError("physics options: " + why);
  if (options.engine == PhysicsOptions::Engine::mujoco) {
    mujoco_ = std::make_unique<MujocoWorld>(model, options, contact_links);
    return;
  }
  impl_ = std::make_unique<Impl>();
  auto& s = *impl_;
  s.dt = options.control_period / options.substeps;
  // Small pools: a world per rollout is built in ~0.1 ms instead of ~12 ms with the 4096 default.
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 64;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
  s.config = new btDefaultCollisionConfiguration(info);
  s.dispatcher = std::make_unique<btCollisionDispatcher>(s.config);
  s.broadphase = std::make_unique<btDbvtBroadphase>();
  s.solver = std::make_unique<btMultiBodyConstraintSolver>();
  s.world = std::make_unique<btMultiBodyDynamicsWorld>(s.dispatcher.get(), s.broadphase.get(),
                                                       s.solver.get(), s.config);
  s.world->setGravity(btVector3(0, 0, -options.gravity));
  s.world->getSolverInfo().m_numIterations = options.solver_iterations;
  s.world->getSolverInfo().m_leastSquaresResidualThreshold = options.solver_residual;

  const auto& links = model.links;
  const std::size_t nl = links.size();
  // Group the URDF links into bodies; `in_head` is a link's frame in its body's first link.
  std::vector<int> head;  // per body: its first URDF link
  std::vector<Eigen::Isometry3d> in_head(nl, Eigen::Isometry3d::Identity());
  s.body_of.assign(nl, 0);
  s.alone.assign(nl, true);
  for (std::size_t i = 0; i < nl; ++i) {
    const auto& l = links[i];
    if (i == 0 || l.revolute || !options.merge_fixed_links) {
      s.body_of[i] = static_cast<int>(head.size());
      head.push_back(static_cast<int>(i));
      continue;
    }
    s.body_of[i] = s.body_of[l.parent];
    in_head[i] = in_head[l.parent] * l.parent_to_joint;
    s.alone[i] = false;
    s.alone[head[s.body_of[i]]] = false;
  }
  const int nb = static_cast<int>(head.size());
  // Mass properties per body. A body of one link keeps that link's exactly (so merging nothing
  // builds bit for bit the world of one Bullet link per URDF link).
  s.body_com.assign(nb, Eigen::Isometry3d::Identity());
  s.body_mass.assign(nb, 0.0);
  std::vector<double> bullet_mass(nb, 0.0);
  std::vector<Eigen::Vector3d> principal(nb, Eigen::Vector3d::Zero());
  for (int b = 0; b < nb; ++b) {
    const int h = head[b];
    if (s.alone[h]) {
      const auto& l = links[h];
      s.body_mass[b] = l.mass;
      s.body_com[b] = l.com;
      bullet_mass[b] = l.mass > 0 ? l.mass : 1e-6;  // massless fixed helpers (e.g. sensor frames)
      principal[b] = l.mass > 0 ? l.principal : Eigen::Vector3d::Constant(1e-12);
      continue;
    }
    double m = 0;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < nl; ++i)
      if (s.body_of[i] == b) {
        m += links[i].mass;
        c += links[i].mass * (in_head[i] * links[i].com).translation();
      }
    if (!(m > 0)) throw InputError("link '" + links[h].name + "' and its fixed links have no mass");
    c /= m;
    // Inertia about the joint body's COM: each link's principal inertia rotated into the head
    // frame, plus the parallel-axis term.
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < nl; ++i)
      if (s.body_of[i] == b) {
        const Eigen::Isometry3d com = in_head[i] * links[i].com;
        const Eigen::Vector3d d = com.translation() - c;
        inertia +=
            com.linear() * links[i].principal.asDiagonal() * com.linear().transpose() +
            links[i].mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig_solver(inertia);
    Eigen::Matrix3d axes = eig_solver.eigenvectors();
    if (axes.determinant() < 0) axes.col(2) = -axes.col(2);
    s.body_mass[b] = m;
    bullet_mass[b] = m;
    principal[b] = eig_solver.eigenvalues();
    s.body_com[b].linear() = axes;
    s.body_com[b].translation() = c;
  }
  s.in_com.resize(nl);
  for (std::size_t i = 0; i < nl; ++i)
    s.in_com[i] =
        s.alone[i] ? links[i].com.inverse() : s.body_com[s.body_of[i]].inverse() * in_head[i];

  s.body = std::make_unique<btMultiBody>(nb - 1, bullet_mass[0], bt(principal[0]), false, false);
  s.body->setHasSelfCollision(options.self_collision);
  s.body->setLinearDamping(0);
  s.body->setAngularDamping(0);
  for (int b = 1; b < nb; ++b) {
    const auto& l = links[head[b]];
    const int pb = s.body_of[l.parent];
    // Bullet wants every frame at the link's COM with principal axes (URDF2Bullet's convention).
    const Eigen::Isometry3d in_parent =
        s.alone[l.parent]
            ? Eigen::Isometry3d(s.body_com[pb].inverse() * l.parent_to_joint)
            : Eigen::Isometry3d(s.body_com[pb].inverse() * in_head[l.parent] * l.parent_to_joint);
    const Eigen::Isometry3d child_com_inv = s.body_com[b].inverse();
    const Eigen::Quaterniond rot(
        Eigen::Matrix3d(child_com_inv.linear() * in_parent.linear().transpose()));
    const Eigen::Vector3d pivot_in_parent = in_parent.translation();
    const Eigen::Vector3d pivot_to_com = -child_com_inv.translation();
    if (l.revolute) {
      s.body->setupRevolute(b - 1, bullet_mass[b], bt(principal[b]), pb - 1, bt(rot),
                            bt(Eigen::Vector3d(child_com_inv.linear() * l.axis)),
                            bt(pivot_in_parent), bt(pivot_to_com), true);
    } else {
      s.body->setupFixed(b - 1, bullet_mass[b], bt(principal[b]), pb - 1, bt(rot),
                         bt(pivot_in_parent), bt(pivot_to_com), true);
    }
  }
  s.body->finalizeMultiDof();
  s.world->addMultiBody(s.body.get());
  for (int j : model.joints) s.joint_link.push_back(s.body_of[j] - 1);

  s.contacts.init(model, contact_links);

  // One compound per body, its children in URDF link order; child_link maps a contact's child
  // index back to the URDF link.
  const int mask = kGroundGroup | (options.self_collision ? kRobotGroup : 0);
  std::vector<std::unique_ptr<btCompoundShape>> compounds(nb);
  s.child_link.assign(nb, {});
  s.query.resize(nl);
  for (std::size_t i = 0; i < nl; ++i) {
    const auto& l = links[i];
    const int b = s.body_of[i];
    std::unique_ptr<btCompoundShape> own;
    if (!s.alone[i] && !l.collisions.empty()) own = std::make_unique<btCompoundShape>();
    for (auto& c : l.collisions) {
      if (!compounds[b]) compounds[b] = std::make_unique<btCompoundShape>();
      const btTransform t =
          bt(s.alone[i] ? c.in_com : Eigen::Isometry3d(s.in_com[i] * l.com * c.in_com));
      auto shape = make_shape(c);
      compounds[b]->addChildShape(t, shape.get());
      s.child_link[b].push_back(static_cast<int>(i));
      if (own) own->addChildShape(t, shape.get());
      s.shapes.push_back(std::move(shape));
    }
    if (own) {
      s.query[i] = std::make_unique<btCollisionObject>();
      s.query[i]->setCollisionShape(own.get());
      s.query_shapes.push_back(std::move(own));
    }
  }
  s.colliders.resize(nb);
  for (int b = 0; b < nb; ++b) {
    if (!compounds[b]) continue;
    auto collider = std::make_unique<btMultiBodyLinkCollider>(s.body.get(), b - 1);
    // A body of one shape placed exactly at its COM frame (STEVE's coxa and femur boxes) takes
    // the shape itself: a compound of one child costs a compound algorithm per ground pair
    // every step for the same contacts. Any other body keeps its compound.
    const bool bare = compounds[b]->getNumChildShapes() == 1 &&
                      compounds[b]->getChildTransform(0) == btTransform::getIdentity();
    collider->setCollisionShape(bare ? compounds[b]->getChildShape(0) : compounds[b].get());
    collider->setFriction(options.ground_friction);
    collider->setRestitution(0);
    collider->setUserIndex(b);
    s.shapes.push_back(std::move(compounds[b]));
    s.world->addCollisionObject(collider.get(), kRobotGroup, mask);
    if (b == 0)
      s.body->setBaseCollider(collider.get());
    else
      s.body->getLink(b - 1).m_collider = collider.get();
    s.colliders[b] = std::move(collider);
  }

  s.ground_shape = std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0);
  s.ground = std::make_unique<btCollisionObject>();
  s.ground->setCollisionShape(s.ground_shape.get());
  s.ground->setFriction(options.ground_friction);
  s.ground->setRestitution(0);
  s.ground->setUserIndex(-1);
  s.world->addCollisionObject(s.ground.get(), kGroundGroup, kRobotGroup);

  for (std::size_t k = 0; k < model.joints.size(); ++k) {
    const auto& l = links[model.joints[k]];
    const int bl = s.joint_link[k];
    if (options.servo == PhysicsOptions::Servo::explicit_pd) continue;
    if (options.solved_servo()) {
      const double theta = options.servo == PhysicsOptions::Servo::implicit_pd ? 1.0 : 0.0;
      auto servo = std::make_unique<ImplicitServo>(s.body.get(), bl, options.kp, options.kd, theta,
                                                   l.effort * s.dt);
      s.world->addMultiBodyConstraint(servo.get());
      s.servos.push_back(std::move(servo));
      continue;
    }
    auto motor = std::make_unique<btMultiBodyJointMotor>(s.body.get(), bl, 0.0, l.effort * s.dt);
    s.world->addMultiBodyConstraint(motor.get());
    s.motors.push_back(std::move(motor));
    if (l.upper - l.lower < 1e3) {
      auto limit =
          std::make_unique<btMultiBodyJointLimitConstraint>(s.body.get(), bl, l.lower, l.upper);
      s.world->addMultiBodyConstraint(limit.get());
      s.limits.push_back(std::move(limit));
    }
  }
  reset(Eigen::Isometry3d::Identity(), std::vector<double>(model.joints.size(), 0.0));
}

World::~World() = default;

void World::reset(const Eigen::Isometry3d& base_pose, const std::vector<double>& q) {
  if (q.size() != model_.joints.size())
    throw InputError("reset: expected " + std::to_string(model_.joints.size()) + " joint angles");
  time_ = 0;
  if (mujoco_) return mujoco_->reset(base_pose, q);
  auto& s = *impl_;
  s.body->setBaseWorldTransform(bt(base_pose * s.body_com[0]));
  s.body->setBaseVel(btVector3(0, 0, 0));
  s.body->setBaseOmega(btVector3(0, 0, 0));
  for (std::size_t k = 0; k < q.size(); ++k) {
    s.body->setJointPos(s.joint_link[k], q[k]);
    s.body->setJointVel(s.joint_link[k], 0);
  }
  s.servo.reset(q);
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  s.body->forwardKinematics(scratch_q, scratch_m);
  s.body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);
}

void World::set_targets(const std::vector<double>& q_target) {
  if (q_target.size() != model_.joints.size())
    throw InputError("set_targets: expected " + std::to_string(model_.joints.size()) + " angles");
  if (mujoco_) return mujoco_->set_targets(q_target);
  impl_->servo.targets = q_target;
}

void World::step_physics() {
  if (mujoco_) {
    mujoco_->step_physics();
  } else {
    auto& s = *impl_;
    s.servo.begin_step();
    step_servos_and_physics();
    s.servo.count_reversals(model_);
  }
  time_ += options_.control_period / options_.substeps;
}

long World::torque_reversals() const {
  if (mujoco_) return mujoco_->torque_reversals();
  return impl_->servo.reversals;
}

void World::step_servos_and_physics() {
  auto& s = *impl_;
  if (options_.servo != PhysicsOptions::Servo::motor) {
    const bool implicit = options_.solved_servo();
    for (std::size_t k = 0; k < model_.joints.size(); ++k) {
      const int link = s.joint_link[k];
      const auto& l = model_.links[model_.joints[k]];
      const double setpoint = s.servo.slew(k, l, s.dt);
      if (implicit) {
        s.servos[k]->set_setpoint(setpoint);
        continue;
      }
      const double tau =
          s.servo.pd(k, l, s.body->getJointPos(link), s.body->getJointVel(link), options_);
      s.servo.torque[k] = tau;
      s.body->addJointTorque(link, tau);
    }
    s.world->stepSimulation(s.dt, 0, s.dt);
    if (implicit)
      for (std::size_t k = 0; k < s.servos.size(); ++k)
        s.servo.torque[k] = s.servos[k]->getAppliedImpulse(0) / s.dt;
    return;
  }
  for (std::size_t k = 0; k < s.motors.size(); ++k) {
    const auto& l = model_.links[model_.joints[k]];
    const double q = s.body->getJointPos(s.joint_link[k]);
    const double target = std::clamp(s.servo.targets[k], l.lower, l.upper);
    const double v = std::clamp(options_.servo_gain * (target - q), -l.velocity, l.velocity);
    s.motors[k]->setVelocityTarget(v, 1.0);
  }
  s.world->stepSimulation(s.dt, 0, s.dt);
  for (std::size_t k = 0; k < s.motors.size(); ++k)
    s.servo.torque[k] = s.motors[k]->getAppliedImpulse(0) / s.dt;
}

void World::step() {
  for (int k = 0; k < options_.substeps; ++k) step_physics();
  if (mujoco_) return mujoco_->read_contacts();
  auto& s = *impl_;
  // Contact buttons and body contact are read from the last physics step's manifolds.
  s.contacts.clear();
  const int manifolds = s.dispatcher->getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* pm = s.dispatcher->getManifoldByIndexInternal(m);
    bool touching = false;
    for (int c = 0; c < pm->getNumContacts(); ++c)
      if (pm->getContactPoint(c).getDistance() <= 1e-3) touching = true;
    if (!touching) continue;
    const int a = pm->getBody0()->getUserIndex();
    const int b = pm->getBody1()->getUserIndex();
    if (a != -1 && b != -1) continue;  // robot-robot (self-collision)
    const int body = a == -1 ? b : a;
    if (body < 0 || body >= static_cast<int>(s.child_link.size())) continue;
    // A compound's child algorithm has its own manifold: all its points name the same child.
    const int child = a == -1 ? pm->getContactPoint(0).m_index1 : pm->getContactPoint(0).m_index0;
    const auto& children = s.child_link[body];
    const int link = children.size() == 1                                      ? children[0]
                     : child >= 0 && child < static_cast<int>(children.size()) ? children[child]
                                                                               : -1;
    if (link >= 0) s.contacts.touch(link);
  }
}

Eigen::Isometry3d World::link_pose(int link) const {
  if (mujoco_) return mujoco_->link_pose(link);
  auto& s = *impl_;
  btTransform com;
  const int b = s.body_of.at(link);
  if (b == 0) {
    com = s.body->getBaseWorldTransform();
  } else {
    com.setOrigin(s.body->localPosToWorld(b - 1, btVector3(0, 0, 0)));
    btMatrix3x3 r = s.body->localFrameToWorld(b - 1, btMatrix3x3::getIdentity());
    com.setBasis(r);
  }
  return eig(com) * s.in_com[link];
}

Eigen::Vector3d World::centre_of_mass() const {
  if (mujoco_) return mujoco_->centre_of_mass();
  auto& s = *impl_;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  double mass = 0;
  for (std::size_t i = 0; i < s.body_mass.size(); ++i) {
    const double m = s.body_mass[i];
    const btVector3 p = i == 0
                            ? s.body->getBasePos()
                            : s.body->localPosToWorld(static_cast<int>(i) - 1, btVector3(0, 0, 0));
    sum += m * eig(p);
    mass += m;
  }
  return sum / mass;
}

Sensors World::sensors() const {
  if (mujoco_) return mujoco_->sensors();
  auto& s = *impl_;
  Sensors out;
  const Eigen::Isometry3d base = link_pose(0);
  out.base_position = base.translation();
  out.base_orientation = Eigen::Quaterniond(base.linear());
  out.base_velocity = eig(s.body->getBaseVel());
  // The IMU is rigidly fixed to base_link, so its angular velocity is the body's, in body axes.
  out.gyro = base.linear().transpose() * eig(s.body->getBaseOmega());
  const std::size_t nj = model_.joints.size();
  out.q.resize(nj);
  out.qd.resize(nj);
  out.tau.resize(nj);
  for (std::size_t k = 0; k < nj; ++k) {
    out.q[k] = s.body->getJointPos(s.joint_link[k]);
    out.qd[k] = s.body->getJointVel(s.joint_link[k]);
    out.tau[k] = s.servo.torque[k];
  }
  out.contact = s.contacts.buttons();
  return out;
}

bool World::blown_up() const {
  if (mujoco_) return mujoco_->blown_up();
  auto& s = *impl_;
  const btVector3 p = s.body->getBasePos();
  const btVector3 v = s.body->getBaseVel();
  if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) return true;
  if (!(v.length() < options_.max_speed)) return true;
  if (!(s.body->getBaseOmega().length() < 10 * options_.max_speed)) return true;
  for (int j : s.joint_link) {
    const double qd = s.body->getJointVel(j);
    if (!std::isfinite(qd) || std::abs(qd) > 10 * options_.max_speed) return true;
    if (!std::isfinite(s.body->getJointPos(j))) return true;
  }
  return false;
}

bool World::body_touches_ground() const {
  if (mujoco_) return mujoco_->body_touches_ground();
  return impl_->contacts.body();
}

std::vector<std::pair<int, int>> World::touching(const std::vector<int>& links,
                                                 const std::vector<int>& group) const {
  if (mujoco_) return mujoco_->touching(links, group);
  auto& s = *impl_;
  if (group.size() != links.size()) throw InputError("World::touching: one group per link");
  const int n = static_cast<int>(s.body_of.size());
  std::vector<btCollisionObject*> obj(links.size(), nullptr);
  std::vector<btVector3> lo(links.size()), hi(links.size());
  for (std::size_t k = 0; k < links.size(); ++k) {
    if (links[k] < 0 || links[k] >= n) continue;
    const auto& collider = s.colliders[s.body_of[links[k]]];
    if (s.alone[links[k]]) {
      obj[k] = collider.get();
    } else if (s.query[links[k]]) {
      // A merged link: only its own shapes, where its body's collider has them.
      obj[k] = s.query[links[k]].get();
      obj[k]->setWorldTransform(collider->getWorldTransform());
    }
    if (!obj[k]) continue;
    obj[k]->getCollisionShape()->getAabb(obj[k]->getWorldTransform(), lo[k], hi[k]);
  }
  // A contact point at distance <= 0: the shapes touch (Bullet keeps its margins inside the box
  // and cylinder extents, so distance 0 is the URDF surfaces meeting).
  struct Touch : btCollisionWorld::ContactResultCallback {
    bool hit = false;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (cp.getDistance() <= 0) hit = true;
      return 0;
    }
  };
  std::vector<std::pair<int, int>> out;
  for (std::size_t k = 0; k < links.size(); ++k)
    for (std::size_t m = k + 1; m < links.size(); ++m) {
      if (!obj[k] || !obj[m] || group[k] == group[m]) continue;
      if (!TestAabbAgainstAabb2(lo[k], hi[k], lo[m], hi[m])) continue;
      Touch touch;
      s.world->contactPairTest(obj[k], obj[m], touch);
      if (touch.hit) out.emplace_back(static_cast<int>(k), static_cast<int>(m));
    }
  return out;
}

bool World::touches_ground(int link) const {
  if (mujoco_) return mujoco_->touches_ground(link);
  return impl_->contacts.touches(link);
}

}  // namespace gaitlab
