#include "duet/coupling/simulation.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>

#include "duet/constants.h"
#include "duet/input_error.h"

namespace duet::coupling {
namespace {

/// Uniform gravity, the forces of SimTK::Force::Gravity (m g at each mass centre, as a body
/// force at the body origin), with the bodies' handles and mass properties read once: Gravity
/// looks up each body's handle, mass properties and pose in the State on every evaluation, a
/// third of the force stage in Debian's Simbody, whose cache lookups are costly.
class UniformGravity : public SimTK::Force::Custom::Implementation {
 public:
  UniformGravity(const SimTK::SimbodyMatterSubsystem& matter, const SimTK::Vec3& g_G)
      : matter_(matter), g_G_(g_G) {}
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    for (const Body& b : bodies(s)) {
      const SimTK::Vec3 f_G = b.m * g_G_;
      bodyForces[b.index] += SimTK::SpatialVec((b.body->getBodyRotation(s) * b.p_BC) % f_G, f_G);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State& s) const override {
    double pe = 0;  // zero at the height of Ground's origin
    for (const Body& b : bodies(s)) pe -= b.m * (~g_G_ * b.body->findStationLocationInGround(s, b.p_BC));
    return pe;
  }

 private:
  struct Body {
    SimTK::MobilizedBodyIndex index;
    const SimTK::MobilizedBody* body;
    double m;
    SimTK::Vec3 p_BC;
  };
  /// Every body but Ground; mass properties are fixed from the Instance stage on.
  const std::vector<Body>& bodies(const SimTK::State& s) const {
    if (bodies_.empty())
      for (SimTK::MobilizedBodyIndex b(1); b < matter_.getNumBodies(); ++b) {
        const SimTK::MobilizedBody& body = matter_.getMobilizedBody(b);
        const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
        bodies_.push_back(Body{b, &body, mp.getMass(), mp.getMassCenter()});
      }
    return bodies_;
  }
  const SimTK::SimbodyMatterSubsystem& matter_;
  SimTK::Vec3 g_G_;
  mutable std::vector<Body> bodies_;
};

std::string formatTime(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", t);
  return buf;
}

/// kFaultNanEnv's time, or NaN when it is unset or not a number.
double readFaultTime() {
  const char* v = std::getenv(kFaultNanEnv);
  if (!v || !*v) return SimTK::NaN;
  char* end = nullptr;
  const double t = std::strtod(v, &end);
  return end && *end == '\0' ? t : SimTK::NaN;
}

}  // namespace

SimulationDiverged::SimulationDiverged(double t, const std::string& coordinate)
    : std::runtime_error("simulation diverged at t = " + formatTime(t) + " s: " + coordinate + " is not finite"),
      t_(t),
      coordinate_(coordinate) {}

/// Constant forces in Ground at points fixed on bodies (pushes, pulls, disturbances).
class CoSimulation::ExternalForces : public SimTK::Force::Custom::Implementation {
 public:
  explicit ExternalForces(const SimTK::SimbodyMatterSubsystem& matter) : matter_(matter) {}
  struct Push {
    SimTK::MobilizedBodyIndex body;
    SimTK::Vec3 p_B, f_G;
  };
  std::map<std::string, Push> pushes;  ///< by link name
  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces,
                 SimTK::Vector_<SimTK::Vec3>&, SimTK::Vector&) const override {
    for (const auto& [link, push] : pushes)
      matter_.getMobilizedBody(push.body).applyForceToBodyPoint(s, push.p_B, push.f_G, bodyForces);
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
};

CoSimulation::CoSimulation(std::shared_ptr<const robot::RobotModel> model, SimulationParams p)
    : params_(p), matter_(system_), forces_(system_) {
  if (!(p.control_period_s > 0) || p.substeps < 1)
    throw InputError("simulation: control period must be > 0 and substeps >= 1");
  matter_.setShowDefaultGeometry(false);
  SimTK::Force::Custom(forces_, new UniformGravity(matter_, SimTK::Vec3(0, 0, -kGravity)));
  robot_ = std::make_unique<robot::Robot>(model, matter_, p.weld_base, p.X_GB_welded, p.servo);
  ground_ = new GroundContact(matter_, forces_, p.ground);
  SimTK::Force::Custom(forces_, ground_);
  external_ = new ExternalForces(matter_);
  SimTK::Force::Custom(forces_, external_);
  for (const auto& c : robot_->built().collisions) {
    if (c.shape.name != "sole_contact" || c.shape.kind != multibody::ShapeKind::Box) continue;
    const int box = ground_->addBox(c.body, c.X_BS, c.shape.size);
    for (int side = 0; side < 2; ++side)
      if (c.link == robot::ReemcNames::sole[side]) sole_box_[side] = box;
  }
  if (sole_box_[0] < 0 || sole_box_[1] < 0)
    throw InputError(model->urdf().sourceName() +
                     ": both sole links need a <collision name=\"sole_contact\"> box");
  if (p.partner) partner_ = std::make_unique<HumanPartner>(*p.partner, matter_, forces_, *ground_, *robot_);
  system_.realizeTopology();
  state_ = system_.getDefaultState();
  system_.realizeModel(state_);
  std::vector<SimTK::MobilizedBodyIndex> roots;
  if (!p.weld_base) roots.push_back(robot_->built().root);
  if (partner_) roots.push_back(partner_->root());
  for (auto b : roots) free_quaternions_.push_back(matter_.getMobilizedBody(b).getFirstQIndex(state_));
  fault_nan_at_s_ = readFaultTime();
}

void CoSimulation::setCommands(const std::vector<double>& q_c, const std::vector<double>& qdot_c) {
  robot_->setCommands(state_, q_c, qdot_c);
}

void CoSimulation::setExternalForce(const std::string& link, const SimTK::Vec3& p_L,
                                    const SimTK::Vec3& f_G) {
  const multibody::LinkFrame& f = robot_->built().link(link);
  external_->pushes[link] = ExternalForces::Push{f.body, f.X_BL * p_L, f_G};
  state_.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

void CoSimulation::clearExternalForces() {
  external_->pushes.clear();
  state_.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

void CoSimulation::placeStanding(const std::vector<double>& q, double x, double y) {
  robot_->setJointPositions(state_, q);
  robot_->setCommands(state_, q);
  const auto& base = matter_.getMobilizedBody(robot_->built().root);
  base.setQToFitTransform(state_, SimTK::Transform());
  base.setUToFitVelocity(state_, SimTK::SpatialVec(SimTK::Vec3(0), SimTK::Vec3(0)));
  system_.realize(state_, SimTK::Stage::Position);
  double lowest = SimTK::Infinity;
  for (int side = 0; side < 2; ++side)
    lowest = std::min(lowest, robot_->findLinkTransformInGround(state_, robot::ReemcNames::sole[side]).p()[2]);
  // Static penetration: the weight shared by the 8 sole-bottom corners.
  const double mass = robot_->built().mass;
  const double depth = mass * kGravity / (8 * params_.ground.normal_stiffness_N_per_m);
  if (!params_.weld_base)
    base.setQToFitTransform(state_, SimTK::Transform(SimTK::Vec3(x, y, -lowest - depth)));
  system_.realize(state_, SimTK::Stage::Position);
  if (partner_) partner_->place(state_, params_.control_period_s);
}

void CoSimulation::evaluate() {
  system_.realize(state_, SimTK::Stage::Dynamics);
  calcAccelerations(state_, udot_, A_GB_);
}

void CoSimulation::calcAccelerations(const SimTK::State& s, SimTK::Vector& udot,
                                     SimTK::Vector_<SimTK::SpatialVec>& A_GB) const {
  // Each tree by itself (no constraint joins them, so the mass matrix is block diagonal): the
  // robot's only free mobilities are its base's (Robot::calcAccelerations, Newton-Euler), the
  // follower's by the articulated-body algorithm on its tree alone (multibody::ArticulatedTree).
  // Both are cheaper than Simbody's articulated-body solve of the whole system, and far cheaper
  // than realizing the Acceleration stage, which Simbody runs through its general constrained
  // solver.
  const SimTK::Vector& f_u = system_.getMobilityForces(s, SimTK::Stage::Dynamics);
  const SimTK::Vector_<SimTK::SpatialVec>& F_B = system_.getRigidBodyForces(s, SimTK::Stage::Dynamics);
  robot_->calcAccelerations(s, f_u, F_B, udot, A_GB);  // zeroes the follower's entries
  if (partner_) {
    partner_->fillServoAccelerations(s, udot);
    partner_->tree(s).calcAccelerations(s, f_u, F_B, udot, A_GB);
  }
}

void CoSimulation::advance(const Controller& controller) {
  // With one substep the first evaluation already fixed the period's accelerations; with more,
  // the commands are held so that substeps refine the integration, not the control delay (a
  // 0.2 ms step used to let new commands act 1.8 ms sooner than the 2 ms one).
  const bool hold = params_.substeps > 1;
  for (int k = 0; k < params_.substeps; ++k) {
    evaluate();
    if (k == 0) {
      if (hold) held_ = captureCommands();
      if (controller) controller(robot_->readSensors(state_, A_GB_));
      if (partner_) partner_->tick(state_, params_.control_period_s);
      if (hold) exchangeHeldCommands();  // the old ones act again; the new ones wait
    }
    // The contacts' anchors implied by this step's forces become the state's (ground_contact.h).
    state_.autoUpdateDiscreteVariables();
    integrate(udot_);
  }
  if (hold) exchangeHeldCommands();
  if (!std::isnan(fault_nan_at_s_) && state_.getTime() >= fault_nan_at_s_) {  // test-only (kFaultNanEnv)
    for (const auto& j : robot_->built().joints)
      if (!j.locked) {
        state_.updU()[matter_.getMobilizedBody(j.body).getFirstUIndex(state_)] = SimTK::NaN;
        break;
      }
    fault_nan_at_s_ = SimTK::NaN;
  }
  checkFinite();
}

void CoSimulation::checkFinite() const {
  // Once per control period, on the state's contiguous q and u (about 150 numbers): a
  // non-finite value would otherwise spread through every later evaluation into the outputs.
  const int nq = state_.getNQ(), nu = state_.getNU();
  const double* q = state_.getQ().getContiguousScalarData();
  const double* u = state_.getU().getContiguousScalarData();
  int bad_q = -1, bad_u = -1;
  for (int i = 0; i < nq && bad_q < 0; ++i)
    if (!std::isfinite(q[i])) bad_q = i;
  for (int i = 0; i < nu && bad_q < 0 && bad_u < 0; ++i)
    if (!std::isfinite(u[i])) bad_u = i;
  if (bad_q < 0 && bad_u < 0) return;
  // Only on failure: which body owns the coordinate.
  for (SimTK::MobilizedBodyIndex b(1); b < matter_.getNumBodies(); ++b) {
    const auto& body = matter_.getMobilizedBody(b);
    const int first = bad_q >= 0 ? int(body.getFirstQIndex(state_)) : int(body.getFirstUIndex(state_));
    const int n = bad_q >= 0 ? body.getNumQ(state_) : body.getNumU(state_);
    const int at = bad_q >= 0 ? bad_q : bad_u;
    if (at >= first && at < first + n)
      throw SimulationDiverged(state_.getTime(), describeBody(b) + (bad_q >= 0 ? " q" : " u") +
                                                     (n > 1 ? "[" + std::to_string(at - first) + "]" : ""));
  }
  throw SimulationDiverged(state_.getTime(), std::string(bad_q >= 0 ? "q[" : "u[") +
                                                 std::to_string(bad_q >= 0 ? bad_q : bad_u) + "]");
}

std::string CoSimulation::describeBody(SimTK::MobilizedBodyIndex b) const {
  auto find = [b](const multibody::BuiltMultibody& built, const std::string& root_link) -> std::string {
    if (b == built.root) return "base '" + root_link + "'";
    for (const auto& j : built.joints)
      if (j.body == b && !j.locked) return "joint '" + j.name + "'";
    return "";
  };
  if (std::string r = find(robot_->built(), robot_->model().urdf().rootLink()); !r.empty()) return "robot " + r;
  if (partner_)
    if (std::string h = find(partner_->built(), "pelvis"); !h.empty()) return "follower " + h;
  return "body " + std::to_string(int(b));
}

CoSimulation::HeldCommands CoSimulation::captureCommands() const {
  HeldCommands c{robot_->commands(), robot_->commandVelocities(), {}};
  if (partner_) c.partner = partner_->getCommands();
  return c;
}

void CoSimulation::exchangeHeldCommands() {
  HeldCommands now = captureCommands();
  robot_->setCommands(state_, held_.q, held_.qdot);
  if (partner_) partner_->setCommands(state_, held_.partner);
  held_ = std::move(now);
}

void CoSimulation::integrate(const SimTK::Vector& udot) {
  // Semi-implicit (symplectic) Euler: velocities first, then positions from the new velocities.
  // On the state's contiguous q and u (Simbody's Vector arithmetic allocates); qdot is taken
  // before the state is touched, and time first, so the cache is invalidated once.
  const double h = integrationStep();
  const int nu = udot.size();
  if (u_next_.size() != nu) u_next_.resize(nu);  // kept: no allocation per step
  SimTK::Vector& u_next = u_next_;
  double* u = u_next.updContiguousScalarData();
  const double* u_now = state_.getU().getContiguousScalarData();
  const double* udot_data = udot.getContiguousScalarData();
  for (int i = 0; i < nu; ++i) u[i] = u_now[i] + h * udot_data[i];
  matter_.multiplyByN(state_, false, u_next, qdot_);
  state_.updTime() += h;
  double* u_state = state_.updU().updContiguousScalarData();
  for (int i = 0; i < nu; ++i) u_state[i] = u[i];
  double* q = state_.updQ().updContiguousScalarData();
  const double* qdot_data = qdot_.getContiguousScalarData();
  for (int i = 0; i < qdot_.size(); ++i) q[i] += h * qdot_data[i];
  for (int i0 : free_quaternions_) {  // a Free mobilizer's q starts with its quaternion
    double norm = 0;
    for (int i = 0; i < 4; ++i) norm += q[i0 + i] * q[i0 + i];
    norm = std::sqrt(norm);
    for (int i = 0; i < 4; ++i) q[i0 + i] /= norm;
  }
}

}  // namespace duet::coupling
