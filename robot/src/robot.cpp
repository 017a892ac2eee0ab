#include "duet/robot/robot.h"

#include <algorithm>

#include <Eigen/Cholesky>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <stdexcept>

#include "duet/constants.h"
#include "duet/input_error.h"
#include "duet/multibody/joint_servo.h"
#include "duet/multibody/kinematics.h"

#ifndef DUET_SOURCE_MODEL_DIR
#define DUET_SOURCE_MODEL_DIR ""
#endif
#ifndef DUET_INSTALL_MODEL_DIR
#define DUET_INSTALL_MODEL_DIR ""
#endif

namespace duet::robot {

MassModel parseMassModel(const std::string& name) {
  if (name == "paper") return MassModel::Paper;
  if (name == "urdf") return MassModel::Urdf;
  throw InputError("--mass-model: '" + name + "' is not one of paper, urdf");
}

std::string defaultRobotUrdf() {
  if (const char* dir = std::getenv("DUET_MODEL_DIR"); dir && *dir)
    return std::string(dir) + "/reemc.urdf";
  for (const std::string dir : {DUET_SOURCE_MODEL_DIR, DUET_INSTALL_MODEL_DIR}) {
    const std::string path = dir + "/reemc.urdf";
    if (!dir.empty() && std::ifstream(path).good()) return path;
  }
  return std::string(DUET_INSTALL_MODEL_DIR) + "/reemc.urdf";
}

const std::array<const char*, 30>& ReemcNames::joints() {
  static const std::array<const char*, 30> names = {
      "leg_left_1_joint",  "leg_left_2_joint",  "leg_left_3_joint",  "leg_left_4_joint",
      "leg_left_5_joint",  "leg_left_6_joint",  "leg_right_1_joint", "leg_right_2_joint",
      "leg_right_3_joint", "leg_right_4_joint", "leg_right_5_joint", "leg_right_6_joint",
      "torso_1_joint",     "torso_2_joint",     "head_1_joint",      "head_2_joint",
      "arm_left_1_joint",  "arm_left_2_joint",  "arm_left_3_joint",  "arm_left_4_joint",
      "arm_left_5_joint",  "arm_left_6_joint",  "arm_left_7_joint",  "arm_right_1_joint",
      "arm_right_2_joint", "arm_right_3_joint", "arm_right_4_joint", "arm_right_5_joint",
      "arm_right_6_joint", "arm_right_7_joint"};
  return names;
}

std::shared_ptr<const RobotModel> RobotModel::load(const std::string& path, MassModel mass) {
  auto m = std::make_shared<RobotModel>();
  m->urdf_ = multibody::UrdfModel::loadFile(path);
  m->mass_model_ = mass;
  auto require = [&](const std::string& link) {
    if (!m->urdf_.hasLink(link))
      throw InputError(path + ": not a REEM-C model, link '" + link + "' is missing");
  };
  for (const char* l : {ReemcNames::base, ReemcNames::imu}) require(l);
  for (int side = 0; side < 2; ++side)
    for (const char* l : {ReemcNames::sole[side], ReemcNames::wrist_ft[side], ReemcNames::hand[side]})
      require(l);
  if (mass == MassModel::Urdf) require(ReemcNames::payload);
  for (const char* j : ReemcNames::joints()) {
    bool found = false;
    for (const auto& uj : m->urdf_.joints()) found |= uj.name == j && uj.kind != multibody::JointKind::Fixed;
    if (!found) throw InputError(path + ": not a REEM-C model, joint '" + std::string(j) + "' is missing");
  }
  return m;
}

multibody::BuildOptions RobotModel::buildOptions() const {
  multibody::BuildOptions o;
  if (mass_model_ == MassModel::Urdf) o.excluded_links.insert(ReemcNames::payload);
  for (const char* j : ReemcNames::head_joints) o.locked_joints.insert(j);
  return o;
}


Robot::Robot(std::shared_ptr<const RobotModel> model, SimTK::SimbodyMatterSubsystem& matter,
             bool weld_base, const SimTK::Transform& X_GB, ServoParams servo)
    : model_(std::move(model)),
      matter_(matter),
      servo_(servo),
      weld_base_(weld_base),
      R_GF_(X_GB.R()),
      commands_(std::make_shared<Commands>()) {
  multibody::BuildOptions options = model_->buildOptions();
  options.weld_root = weld_base;
  options.X_GR = X_GB;
  built_ = multibody::buildMultibody(model_->urdf(), matter, options);
  const int n = model_->numJoints();
  commands_->q.assign(n, 0.0);
  commands_->qdot.assign(n, 0.0);
  // The servos read the command vectors through aliases of the shared buffer.
  std::shared_ptr<const std::vector<double>> q_c(commands_, &commands_->q);
  std::shared_ptr<const std::vector<double>> qdot_c(commands_, &commands_->qdot);
  for (int i = 0; i < n; ++i) {
    const JointMobilizer& j = built_.joint(ReemcNames::joints()[i]);
    joint_bodies_.push_back(j.body);
    lower_.push_back(j.lower);
    upper_.push_back(j.upper);
    if (j.locked) continue;  // welded: no servo, reads 0
    multibody::addJointServo(matter, j.body, q_c, qdot_c, i, servo);
  }
  for (const auto& [name, link] : built_.links)
    if (std::find(bodies_.begin(), bodies_.end(), link.body) == bodies_.end()) bodies_.push_back(link.body);
  std::sort(bodies_.begin(), bodies_.end());
  const LinkFrame& imu = built_.link(ReemcNames::imu);
  imu_ = multibody::ImuSensor{imu.body, imu.X_BL};
  for (int side = 0; side < 2; ++side) {
    ankle_[side] = makeForceTorque(ReemcNames::ankle_joint[side], ReemcNames::sole[side]);
    wrist_[side] = makeForceTorque(ReemcNames::wrist_joint[side], ReemcNames::wrist_ft[side]);
  }
}

SimTK::Vec3 Robot::calcCenterOfMass(const SimTK::State& s) const {
  return multibody::calcMassCenter(s, massPoints(s));
}

SimTK::Vec3 Robot::calcCenterOfMassVelocity(const SimTK::State& s) const {
  return multibody::calcMassCenterVelocity(s, massPoints(s));
}

const std::vector<multibody::BodyMassPoint>& Robot::massPoints(const SimTK::State& s) const {
  if (mass_points_.empty()) mass_points_ = multibody::findBodyMassPoints(matter_, s, bodies_);
  return mass_points_;
}

multibody::ForceTorqueSensor Robot::makeForceTorque(const char* joint, const char* frame) const {
  const LinkFrame& f = built_.link(frame);
  if (f.body != built_.joint(joint).body)
    throw InputError(model_->urdf().sourceName() + ": sensor frame '" + std::string(frame) +
                     "' is not rigidly attached to the child of joint '" + joint + "'");
  return multibody::ForceTorqueSensor{f.body, f.X_BL, multibody::findSubtree(matter_, f.body)};
}

int Robot::jointIndex(const std::string& name) const {
  const auto& names = ReemcNames::joints();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (name == names[i]) return int(i);
  throw InputError("unknown joint '" + name + "'");
}

const SimTK::MobilizedBody& Robot::body(const std::string& link) const {
  return matter_.getMobilizedBody(built_.link(link).body);
}

SimTK::Transform Robot::findLinkTransformInGround(const SimTK::State& s,
                                                  const std::string& link) const {
  const LinkFrame& f = built_.link(link);
  return matter_.getMobilizedBody(f.body).getBodyTransform(s) * f.X_BL;
}

const std::vector<Robot::Slot>& Robot::jointSlots(const SimTK::State& s) const {
  if (joint_slots_.empty())  // fixed once the Model stage is realized
    for (auto b : joint_bodies_) {
      if (!b.isValid()) {
        joint_slots_.push_back(Slot{-1, -1});
        continue;
      }
      const auto& mobod = matter_.getMobilizedBody(b);
      joint_slots_.push_back(Slot{mobod.getFirstQIndex(s), mobod.getFirstUIndex(s)});
    }
  return joint_slots_;
}

std::vector<double> Robot::getJointPositions(const SimTK::State& s) const {
  std::vector<double> q;
  q.reserve(joint_bodies_.size());
  const double* all = s.getQ().getContiguousScalarData();
  for (const Slot& slot : jointSlots(s)) q.push_back(slot.q < 0 ? 0.0 : all[slot.q]);
  return q;
}

void Robot::setJointPositions(SimTK::State& s, const std::vector<double>& q) const {
  if (q.size() != joint_bodies_.size()) throw std::invalid_argument("setJointPositions: size");
  for (std::size_t i = 0; i < q.size(); ++i) {
    if (!joint_bodies_[i].isValid()) continue;  // locked at 0
    const auto& mobod = matter_.getMobilizedBody(joint_bodies_[i]);
    mobod.setOneQ(s, 0, q[i]);
    mobod.setOneU(s, 0, 0.0);
  }
}

void Robot::setCommands(SimTK::State& s, const std::vector<double>& q_c,
                        const std::vector<double>& qdot_c) const {
  if (q_c.size() != joint_bodies_.size() || (!qdot_c.empty() && qdot_c.size() != q_c.size()))
    throw std::invalid_argument("Robot::setCommands: expected " +
                                std::to_string(joint_bodies_.size()) + " joints");
  for (std::size_t i = 0; i < q_c.size(); ++i) {
    commands_->q[i] = SimTK::clamp(lower_[i], q_c[i], upper_[i]);
    commands_->qdot[i] = qdot_c.empty() ? 0.0 : qdot_c[i];
  }
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

RobotSensors Robot::readSensors(const SimTK::State& s,
                                const SimTK::Vector_<SimTK::SpatialVec>& A_GB) const {
  RobotSensors r;
  r.t = s.getTime();
  r.q = getJointPositions(s);
  r.qdot.reserve(joint_bodies_.size());
  const double* u = s.getU().getContiguousScalarData();
  for (const Slot& slot : jointSlots(s)) r.qdot.push_back(slot.u < 0 ? 0.0 : u[slot.u]);
  const SimTK::Vec3 g_G(0, 0, -kGravity);
  r.imu = multibody::readImu(matter_, s, imu_, A_GB, g_G);
  const auto& applied = system().getRigidBodyForces(s, SimTK::Stage::Dynamics);
  for (int side = 0; side < 2; ++side) {
    r.ankle[side] = multibody::readForceTorque(matter_, s, ankle_[side], applied, A_GB, g_G);
    r.wrist[side] = multibody::readForceTorque(matter_, s, wrist_[side], applied, A_GB, g_G);
  }
  return r;
}

const SimTK::MultibodySystem& Robot::system() const {
  return SimTK::MultibodySystem::downcast(matter_.getSystem());
}

bool Robot::isAloneInSystem(const SimTK::State& s) const {
  if (!alone_) {  // the topology is fixed: count once, not on every evaluation
    int n = weld_base_ ? 0 : 6;
    for (const Slot& slot : jointSlots(s)) n += slot.u >= 0;
    alone_ = n == s.getNU() && matter_.getNumBodies() == int(bodies_.size()) + 1;  // + Ground
  }
  return *alone_;
}

void Robot::fillServoAccelerations(const SimTK::State& s, SimTK::Vector& udot) const {
  const int nu = s.getNU();
  if (udot.size() != nu) udot.resize(nu);
  double* ud = udot.updContiguousScalarData();
  for (int i = 0; i < nu; ++i) ud[i] = 0;
  const double* q = s.getQ().getContiguousScalarData();
  const double* u = s.getU().getContiguousScalarData();
  const std::vector<Slot>& slots = jointSlots(s);
  for (std::size_t i = 0; i < slots.size(); ++i)
    if (slots[i].u >= 0)
      ud[slots[i].u] = multibody::servoAcceleration(servo_, commands_->q[i], commands_->qdot[i], q[slots[i].q],
                                         u[slots[i].u]);
}

const std::vector<Robot::BodyMass>& Robot::bodyMasses(const SimTK::State& s) const {
  if (body_mass_.empty())
    for (SimTK::MobilizedBodyIndex b : bodies_) {
      const SimTK::MobilizedBody& body = matter_.getMobilizedBody(b);
      const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
      body_mass_.push_back(
          BodyMass{b, &body, mp.getMass(), mp.getMassCenter(), mp.calcCentralInertia().toMat33()});
    }
  return body_mass_;
}

void Robot::calcAccelerations(const SimTK::State& s, const SimTK::Vector& mobilityForces,
                              const SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector& udot,
                              SimTK::Vector_<SimTK::SpatialVec>& A_GB) const {
  using SimTK::Mat33;
  using SimTK::SpatialVec;
  using SimTK::Vec3;
  fillServoAccelerations(s, udot);
  // Body accelerations A0 with the joints' accelerations and the base's at zero.
  matter_.calcBodyAccelerationFromUDot(s, udot, A_GB);
  if (weld_base_) return;
  const std::vector<BodyMass>& body_mass = bodyMasses(s);
  // The base's acceleration D (about its origin O, Ground) adds the rigid field
  // [D_alpha; D_a + D_alpha x (p_B - p_O)] to every body. Newton-Euler for the whole robot about O:
  // sum of the bodies' momentum rates = sum of the applied forces, so
  //   M_O D = sum (applied - momentum rate at A0), M_O the robot's spatial inertia about O.
  const SimTK::MobilizedBody& root = matter_.getMobilizedBody(built_.root);
  const Vec3 p_GO = root.getBodyTransform(s).p();
  // Plain arithmetic below: Debian's Simbody keeps its element-access checks (no NDEBUG), so its
  // small-matrix products and Vector indexing are not inlined.
  double m = 0, mc[3] = {0, 0, 0}, I_O[3][3] = {}, res[6] = {0, 0, 0, 0, 0, 0};
  const SpatialVec* A0 = &static_cast<const SimTK::Vector_<SpatialVec>&>(A_GB)[0];
  const SpatialVec* F_B = &bodyForces[0];
  origins_.resize(body_mass.size());
  for (std::size_t k = 0; k < body_mass.size(); ++k) {
    const BodyMass& b = body_mass[k];
    const SimTK::Transform& X_GB = b.body->getBodyTransform(s);
    const double* R = &X_GB.R().asMat33()(0, 0);  // column-major: R(i, j) = R[i + 3 j]
    const Vec3 w_ = b.body->getBodyVelocity(s)[0];
    const double* wv = &w_[0];
    const double* al = &A0[b.index][0][0];
    const double* a = &A0[b.index][1][0];
    const double* I_B = &b.I_C_B(0, 0);
    double r[3], o[3], c[3], RI[3][3], I_C[3][3];
    for (int i = 0; i < 3; ++i) {
      r[i] = R[i] * b.p_BC[0] + R[i + 3] * b.p_BC[1] + R[i + 6] * b.p_BC[2];  // mass centre from origin
      o[i] = X_GB.p()[i] - p_GO[i];                                          // origin from O
      c[i] = o[i] + r[i];                                                    // mass centre from O
    }
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        RI[i][j] = R[i] * I_B[3 * j] + R[i + 3] * I_B[1 + 3 * j] + R[i + 6] * I_B[2 + 3 * j];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) I_C[i][j] = RI[i][0] * R[j] + RI[i][1] * R[j + 3] + RI[i][2] * R[j + 6];
    auto cross = [](const double* x, const double* y, double* z) {
      z[0] = x[1] * y[2] - x[2] * y[1];
      z[1] = x[2] * y[0] - x[0] * y[2];
      z[2] = x[0] * y[1] - x[1] * y[0];
    };
    double wr[3], wwr[3], ar[3], f[3], Iw[3], wIw[3], torque[3], cf[3], oF[3];
    cross(wv, r, wr);
    cross(wv, wr, wwr);
    cross(al, r, ar);
    for (int i = 0; i < 3; ++i) f[i] = b.m * (a[i] + ar[i] + wwr[i]);  // m a_C
    for (int i = 0; i < 3; ++i) Iw[i] = I_C[i][0] * wv[0] + I_C[i][1] * wv[1] + I_C[i][2] * wv[2];
    cross(wv, Iw, wIw);
    for (int i = 0; i < 3; ++i)
      torque[i] = I_C[i][0] * al[0] + I_C[i][1] * al[1] + I_C[i][2] * al[2] + wIw[i];
    cross(c, f, cf);
    const double* Ft = &F_B[b.index][0][0];  // applied at the body origin
    const double* Ff = &F_B[b.index][1][0];
    cross(o, Ff, oF);
    const double cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
    for (int i = 0; i < 3; ++i) {
      res[i] += Ft[i] + oF[i] - (torque[i] + cf[i]);
      res[3 + i] += Ff[i] - f[i];
      mc[i] += b.m * c[i];
      for (int j = 0; j < 3; ++j) I_O[i][j] += I_C[i][j] + b.m * ((i == j ? cc : 0.0) - c[i] * c[j]);
    }
    origins_[k] = Vec3(o[0], o[1], o[2]);
    m += b.m;
  }
  const SpatialVec residual(Vec3(res[0], res[1], res[2]), Vec3(res[3], res[4], res[5]));
  const Mat33 I_O_mat(I_O[0][0], I_O[0][1], I_O[0][2], I_O[1][0], I_O[1][1], I_O[1][2], I_O[2][0],
                      I_O[2][1], I_O[2][2]);
  // [torque; force] = M_O [alpha; a_O]: h_O = I_O w + m c x v_O, p = m v_O - m c x w.
  const Mat33 C = SimTK::crossMat(Vec3(mc[0], mc[1], mc[2]));
  const Mat33 blocks[2][2] = {{I_O_mat, C}, {-C, m * Mat33(1)}};
  // In the Free mobilizer's u (the base's angular and linear velocity in its frame F).
  Eigen::Matrix<double, 6, 6> M_F;
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const Mat33 block = ~R_GF_ * blocks[a][b] * R_GF_;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) M_F(3 * a + i, 3 * b + j) = block(i, j);
    }
  const int u0 = root.getFirstUIndex(s);
  const double* f_u = mobilityForces.getContiguousScalarData();
  Eigen::Matrix<double, 6, 1> rhs;
  const Vec3 rhs_angular = ~R_GF_ * residual[0], rhs_linear = ~R_GF_ * residual[1];
  for (int i = 0; i < 3; ++i) {
    rhs[i] = rhs_angular[i] + f_u[u0 + i];
    rhs[3 + i] = rhs_linear[i] + f_u[u0 + 3 + i];
  }
  const Eigen::Matrix<double, 6, 1> base = M_F.llt().solve(rhs);  // M_F: symmetric positive definite
  double* ud = udot.updContiguousScalarData();
  for (int i = 0; i < 6; ++i) ud[u0 + i] = base[i];
  const Vec3 alpha = R_GF_ * Vec3(base[0], base[1], base[2]);
  const Vec3 a_O = R_GF_ * Vec3(base[3], base[4], base[5]);
  SpatialVec* A = &A_GB[0];
  for (std::size_t k = 0; k < body_mass.size(); ++k)
    A[body_mass[k].index] += SpatialVec(alpha, a_O + alpha % origins_[k]);
}

std::vector<double> Robot::calcServoTorques(const SimTK::State& s, const SimTK::Vector& udot) const {
  // Residual of M udot + c - applied: the generalized force the servo must supply.
  SimTK::Vector tau_u;
  matter_.calcResidualForceIgnoringConstraints(s, system().getMobilityForces(s, SimTK::Stage::Dynamics),
                                               system().getRigidBodyForces(s, SimTK::Stage::Dynamics),
                                               udot, tau_u);
  std::vector<double> tau;
  tau.reserve(joint_bodies_.size());
  for (const Slot& slot : jointSlots(s)) tau.push_back(slot.u < 0 ? 0.0 : tau_u[slot.u]);
  return tau;
}

}  // namespace duet::robot

namespace duet::robot {

ModelSummary calcModelSummary(std::shared_ptr<const RobotModel> model) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const Robot robot(model, matter, /*weld_base=*/true);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  system.realize(s, SimTK::Stage::Position);
  ModelSummary out;
  out.total_mass_kg = matter.calcSystemMass(s);
  out.com_zero_pose_m = matter.calcSystemMassCenterLocationInGround(s);
  for (const char* j : ReemcNames::joints()) out.joints.push_back(robot.built().joint(j));
  const char* names[2] = {"left", "right"};
  for (int side = 0; side < 2; ++side) {
    out.frames[std::string(names[side]) + "_sole"] =
        robot.findLinkTransformInGround(s, ReemcNames::sole[side]).p();
    out.frames[std::string(names[side]) + "_wrist_ft"] =
        robot.findLinkTransformInGround(s, ReemcNames::wrist_ft[side]).p();
  }
  return out;
}

}  // namespace duet::robot
