#include "duet/coupling/human_partner.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "duet/constants.h"
#include "duet/input_error.h"
#include "duet/multibody/eigen_simtk.h"
#include "duet/multibody/joint_servo.h"
#include "duet/multibody/kinematics.h"
#include "duet/robot/leading.h"
#include "step_damping.h"

namespace duet::coupling {

using SimTK::Vec3;
using robot::ReemcNames;
using multibody::toEigen;
using multibody::toSimTK;

namespace {

bool contains(const std::string& s, const char* part) { return s.find(part) != std::string::npos; }

/// The trunk and arm joints' impedance gain groups (human::ImpedanceParams' k_ and
/// max_torque_ pairs); shoulder and elbow flexion are also coupled on each side.
enum class GainGroup { Lumbar, ShoulderFlexion, Shoulder, ElbowFlexion, Pronation, Wrist };

/// A joint's gain group, by its name, decided once where the joints are listed.
GainGroup gainGroupOf(const std::string& joint) {
  if (contains(joint, "lumbar")) return GainGroup::Lumbar;
  if (contains(joint, "shoulder_flexion")) return GainGroup::ShoulderFlexion;
  if (contains(joint, "shoulder")) return GainGroup::Shoulder;
  if (contains(joint, "elbow_flexion")) return GainGroup::ElbowFlexion;
  if (contains(joint, "pronation")) return GainGroup::Pronation;
  return GainGroup::Wrist;
}

}  // namespace

/// Trunk and arm joint impedance: tau = K (q_ref - q) - D u + tau_gravity, clamped to the
/// joint's torque limit; shoulder and elbow flexion are coupled through K's off-diagonal term.
class HumanPartner::Impedance : public SimTK::Force::Custom::Implementation {
 public:
  struct Entry {
    SimTK::MobilizedBodyIndex body;
    int joint = -1;      ///< revolute joint index
    GainGroup group = GainGroup::Wrist;
    human::Side side = human::Side::Center;
    double k = 0, d = 0, tau_max = 0;
    int partner = -1;    ///< index into entries of the coupled joint
    double k_c = 0, d_c = 0;
    double d_step = 0;   ///< d as applied for the integration step (useStepDamping)
    int q = -1, u = -1;  ///< the joint's slots in the state's q and u (fixed from Model on)
  };
  Impedance(const SimTK::SimbodyMatterSubsystem& matter, int num_joints, double gravity_share)
      : q_ref(num_joints, 0.0), tau_g(num_joints, 0.0), tau(num_joints, 0.0), matter_(matter),
        gravity_share_(gravity_share) {}
  mutable std::vector<Entry> entries;  ///< mutable: slots() fills the state slots once
  std::vector<double> q_ref, tau_g;
  mutable std::vector<double> tau;

  void calcForce(const SimTK::State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobility) const override {
    // By the joints' q and u slots: each mobilizer lookup costs debug validation in Debian's
    // Simbody, and this runs at every evaluation.
    slots(s);
    const double* q = s.getQ().getContiguousScalarData();
    const double* u = s.getU().getContiguousScalarData();
    for (const Entry& e : entries) {
      double t = e.k * (q_ref[e.joint] - q[e.q]) - e.d_step * u[e.u] + gravity_share_ * tau_g[e.joint];
      if (e.partner >= 0) {
        const Entry& c = entries[std::size_t(e.partner)];
        t += e.k_c * (q_ref[c.joint] - q[c.q]) - e.d_c * u[c.u];
      }
      t = std::clamp(t, -e.tau_max, e.tau_max);
      tau[e.joint] = t;
      mobility[e.u] += t;
    }
  }
  /// Fills each entry's q and u slots on first use (they are fixed once the Model stage is).
  void slots(const SimTK::State& s) const {
    if (entries.empty() || entries.front().q >= 0) return;
    for (Entry& e : entries) {
      const auto& b = matter_.getMobilizedBody(e.body);
      e.q = b.getFirstQIndex(s);
      e.u = b.getFirstUIndex(s);
    }
  }
  SimTK::Real calcPotentialEnergy(const SimTK::State&) const override { return 0; }

  /// Joint damping for the explicit step h (s), calcStepDamping with I = 1 / (M^-1)_jj, the
  /// joint's effective inertia at s (all joints free: the smallest I, the most stable choice).
  /// Keeps the light forearm and wrist joints, where h d / I reaches 1.2 at h = 2 ms, from
  /// ringing. Needs s realized to Position.
  void useStepDamping(const SimTK::State& s, double h) {
    SimTK::Vector e(matter_.getNumMobilities(), 0.0), minv_e;
    for (Entry& en : entries) {
      const int u = matter_.getMobilizedBody(en.body).getFirstUIndex(s);
      e[u] = 1;
      matter_.multiplyByMInv(s, e, minv_e);
      e[u] = 0;
      const double inertia = 1 / minv_e[u];
      en.d_step = calcStepDamping(en.d, inertia, h);
    }
  }

 private:
  const SimTK::SimbodyMatterSubsystem& matter_;
  double gravity_share_;
};

namespace {

double yawOf(const SimTK::Rotation& R) { return std::atan2(R.asMat33()(1, 0), R.asMat33()(0, 0)); }


}  // namespace

std::vector<human::PatternStep> followerBoxStep() {
  std::vector<human::PatternStep> steps;
  for (const robot::BoxStepRow& row : robot::boxStepTable()) {
    human::PatternStep s;
    s.robot_foot = int(row.foot);
    s.foot = 1 - s.robot_foot;  // the robot's left foot faces the follower's right
    s.displacement = {row.dx, row.dy};
    const double yaw = robot::calcTorsoYaw(row, 1.0);
    s.torso_yaw_sign = yaw > 0 ? 1 : (yaw < 0 ? -1 : 0);
    steps.push_back(s);
  }
  return steps;
}

namespace {

/// Folds PartnerParams' scales and channel switches into the follower's parameters.
void applyVariation(PartnerParams& p) {
  human::ImpedanceParams& ip = p.follower.impedance;
  for (double* k : {&ip.k_shoulder, &ip.k_elbow, &ip.k_shoulder_elbow, &ip.k_shoulder_other, &ip.k_pronation,
                    &ip.k_wrist, &ip.k_lumbar})
    *k *= p.arm_stiffness_scale;
  human::PerceptionParams& pp = p.follower.perception;
  for (human::ChannelParams* c : {&pp.force, &pp.displacement, &pp.torso, &pp.sway, &pp.feet, &pp.audio})
    c->delay_s *= p.reaction_time_scale;
  pp.force.enabled = pp.force.enabled && p.haptic;
  pp.displacement.enabled = pp.displacement.enabled && p.haptic;
  if (p.dance_experience > 0) pp.familiarity0 = (p.dance_experience - 1) / 4.0;
  pp.torso.enabled = pp.sway.enabled = pp.feet.enabled = p.visual;
  pp.audio.enabled = p.audio;
}

}  // namespace

HumanPartner::HumanPartner(PartnerParams p, SimTK::SimbodyMatterSubsystem& matter,
                           SimTK::GeneralForceSubsystem& forces, GroundContact& ground,
                           const robot::Robot& robot)
    : p_(std::move(p)), matter_(matter), robot_(robot), ground_(ground),
      body_(human::HumanBody::build(p_.body)) {
  applyVariation(p_);
  built_ = multibody::buildMultibody(body_.toModel(), matter);
  joints_ = human::revoluteJoints(body_);
  const int n = int(joints_.size());
  q_c_ = std::make_shared<std::vector<double>>(n, 0.0);
  qdot_c_ = std::make_shared<std::vector<double>>(n, 0.0);
  std::set<int> seen;
  for (const auto& [name, link] : built_.links)
    if (seen.insert(int(link.body)).second) bodies_.push_back(link.body);

  const human::ImpedanceParams& ip = p_.follower.impedance;
  impedance_ = new Impedance(matter, n, ip.gravity_compensation);
  for (int i = 0; i < n; ++i) {
    const std::string& j = joints_[std::size_t(i)];
    joint_body_.push_back(built_.joint(j).body);
    if (human::isLegJoint(j)) {
      multibody::addJointServo(matter, joint_body_.back(), q_c_, qdot_c_, i, p_.leg_servo);
      continue;
    }
    Impedance::Entry e;
    e.body = joint_body_.back();
    e.joint = i;
    e.group = gainGroupOf(j);
    e.side = body_.joint(j).side;
    switch (e.group) {
      case GainGroup::Lumbar: e.k = ip.k_lumbar, e.tau_max = ip.max_torque_lumbar; break;
      case GainGroup::ShoulderFlexion:
        e.k = ip.k_shoulder, e.k_c = ip.k_shoulder_elbow, e.tau_max = ip.max_torque_shoulder;
        break;
      case GainGroup::Shoulder: e.k = ip.k_shoulder_other, e.tau_max = ip.max_torque_shoulder; break;
      case GainGroup::ElbowFlexion:
        e.k = ip.k_elbow, e.k_c = ip.k_shoulder_elbow, e.tau_max = ip.max_torque_elbow;
        break;
      case GainGroup::Pronation: e.k = ip.k_pronation, e.tau_max = ip.max_torque_forearm; break;
      case GainGroup::Wrist: e.k = ip.k_wrist, e.tau_max = ip.max_torque_wrist; break;
    }
    e.d = e.d_step = ip.damping_s * e.k;
    e.d_c = ip.damping_s * e.k_c;
    impedance_->entries.push_back(e);
  }
  // Couple each side's shoulder and elbow flexion.
  auto& es = impedance_->entries;
  for (std::size_t a = 0; a < es.size(); ++a)
    for (std::size_t b = 0; b < es.size(); ++b) {
      const bool same_side = es[a].side == es[b].side;
      if (same_side && ((es[a].group == GainGroup::ShoulderFlexion && es[b].group == GainGroup::ElbowFlexion) ||
                        (es[a].group == GainGroup::ElbowFlexion && es[b].group == GainGroup::ShoulderFlexion)))
        es[a].partner = int(b);
    }
  SimTK::Force::Custom(forces, impedance_);

  // Feet on the ground: the sole box drawn for each foot.
  for (int side = 0; side < 2; ++side) {
    const std::string foot = side == 0 ? "left_foot" : "right_foot";
    const human::BodySegment& seg = body_.segment(foot);
    const multibody::LinkFrame& f = built_.link(foot);
    const SimTK::Transform X_BC = f.X_BL * SimTK::Transform(Vec3(seg.visual_center_S.x(), seg.visual_center_S.y(),
                                                                 seg.visual_center_S.z()));
    sole_box_[side] = ground.addBox(f.body, X_BC, Vec3(seg.visual_size.x(), seg.visual_size.y(), seg.visual_size.z()),
                                   p_.feet_ground);
  }
  // Palms: the follower's left hand rests on the robot's right one and vice versa.
  hands_ = new HandContact(matter, forces, p_.hands);
  for (int side = 0; side < 2; ++side) {
    const std::string hand = side == 0 ? "left_hand" : "right_hand";
    const human::BodySegment& seg = body_.segment(hand);
    // Palm centre: 0.4 of the hand length from the wrist, on the palm face (medial at q = 0).
    const double half_thickness = seg.visual_size.x();
    const Vec3 p_S(0, side == 0 ? -half_thickness : half_thickness, -0.4 * seg.length_m);
    const multibody::LinkFrame& h = built_.link(hand);
    palm_point_H_[side] = h.X_BL * p_S;
    const multibody::LinkFrame& r = robot.built().link(ReemcNames::hand[1 - side]);
    hands_->addPair(h.body, palm_point_H_[side], r.body, r.X_BL);
  }
  SimTK::Force::Custom(forces, hands_);
}

SimTK::Transform HumanPartner::findSegmentTransform(const SimTK::State& s, const std::string& segment) const {
  const multibody::LinkFrame& f = built_.link(segment);
  return matter_.getMobilizedBody(f.body).getBodyTransform(s) * f.X_BL;
}

Eigen::VectorXd HumanPartner::getJointPositions(const SimTK::State& s) const {
  if (joint_q_.empty())  // q slots are fixed from the Model stage on
    for (SimTK::MobilizedBodyIndex b : joint_body_) joint_q_.push_back(matter_.getMobilizedBody(b).getFirstQIndex(s));
  Eigen::VectorXd q(joints_.size());
  const double* q_s = s.getQ().getContiguousScalarData();
  for (std::size_t i = 0; i < joints_.size(); ++i) q[int(i)] = q_s[joint_q_[i]];
  return q;
}

namespace {

/// Writes a chain's joint angles qc (rad, chain order) into q (rad, by revolute joint).
void setChain(const std::vector<std::string>& joints, const human::JointChain& c, const Eigen::VectorXd& qc,
              Eigen::VectorXd& q) {
  for (int i = 0; i < c.size(); ++i)
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (joints[k] == c.jointNames()[std::size_t(i)]) q[int(k)] = qc[i];
}

/// An IK start for chain c: values (rad) for the joints whose names contain a key, 0 elsewhere.
Eigen::VectorXd guessChain(const human::JointChain& c, const std::map<std::string, double>& values) {
  Eigen::VectorXd g = Eigen::VectorXd::Zero(c.size());
  for (int i = 0; i < c.size(); ++i)
    for (const auto& [part, v] : values)
      if (contains(c.jointNames()[std::size_t(i)], part.c_str())) g[i] = v;
  return g;
}

}  // namespace

Eigen::VectorXd HumanPartner::solveLegPosture(const Eigen::Isometry3d& X_WP) const {
  using human::JointChain;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(int(joints_.size()));
  const double ankle_h = body_.segment("left_foot").visual_size.z();
  for (int side = 0; side < 2; ++side) {
    const std::string pre = side == 0 ? "left_" : "right_";
    const JointChain leg = JointChain::between(body_, "pelvis", pre + "foot");
    Eigen::Isometry3d X_PA = Eigen::Isometry3d::Identity();  // ankle under the hip
    X_PA.translation() << 0, body_.segment(pre + "thigh").origin_W.y(),
        ankle_h - X_WP.translation().z();
    const auto ik = leg.solve(X_PA, Eigen::Vector3d::Zero(),
                              guessChain(leg, {{"hip_flexion", 0.2}, {"knee", 0.4}, {"dorsiflexion", 0.2}}), 100);
    if (ik.position_error_m > 1e-4) throw InputError("human: the legs cannot reach the ground (pelvis_drop_m)");
    setChain(joints_, leg, ik.q, q);
  }
  return q;
}

double HumanPartner::solveArmPosture(const SimTK::State& s, const Eigen::Isometry3d& X_WP, Eigen::VectorXd& q,
                                     Eigen::VectorXd& q_ref) const {
  using human::JointChain;
  double worst = 0;
  for (int side = 0; side < 2; ++side) {
    const std::string pre = side == 0 ? "left_" : "right_";
    const JointChain arm = JointChain::between(body_, "pelvis", pre + "hand");
    std::vector<bool> frozen;
    for (const std::string& j : arm.jointNames()) frozen.push_back(contains(j, "lumbar"));
    const SimTK::Transform X_GPalm = robot_.findLinkTransformInGround(s, ReemcNames::hand[1 - side]);
    Eigen::Matrix3d R_WH;  // hand frame: z towards the robot (+x W), palm (-+y) down
    R_WH.col(2) = Eigen::Vector3d::UnitX();
    R_WH.col(1) = (side == 0 ? 1 : -1) * Eigen::Vector3d::UnitZ();
    R_WH.col(0) = R_WH.col(1).cross(R_WH.col(2));
    const human::BodySegment& seg = body_.segment(pre + "hand");
    const Eigen::Vector3d p_S(0, (side == 0 ? -1 : 1) * seg.visual_size.x(), -0.4 * seg.length_m);
    Eigen::VectorXd q_arm = guessChain(arm, {{"shoulder_flexion", 0.3}, {"elbow_flexion", 1.4}, {"pronation", 1.5}});
    for (double press : {0.0, p_.hand_press_m}) {
      const Vec3 target = X_GPalm.p() - press * X_GPalm.R().y();
      Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
      X_WH.linear() = R_WH;
      X_WH.translation() = toEigen(target) - R_WH * p_S;
      const auto ik = arm.solve(X_WP.inverse() * X_WH, p_S, q_arm, 200, 0.3, 1e-4, frozen);
      worst = std::max(worst, ik.position_error_m);
      q_arm = ik.q;
      setChain(joints_, arm, ik.q, press == 0.0 ? q : q_ref);
    }
  }
  return worst;
}

void HumanPartner::setStartState(SimTK::State& s, const Eigen::VectorXd& q, const Eigen::VectorXd& q_ref,
                                 Eigen::Isometry3d X_WP, double control_period_s) {
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    matter_.getMobilizedBody(joint_body_[i]).setOneQ(s, 0, q[int(i)]);
    matter_.getMobilizedBody(joint_body_[i]).setOneU(s, 0, 0);
    (*q_c_)[i] = q[int(i)];
    (*qdot_c_)[i] = 0;
    impedance_->q_ref[i] = q_ref[int(i)];
  }
  const auto& root = matter_.getMobilizedBody(built_.root);
  root.setQToFitTransform(s, toSimTK(X_WP));
  root.setUToFitVelocity(s, SimTK::SpatialVec(Vec3(0), Vec3(0)));
  matter_.getSystem().realize(s, SimTK::Stage::Position);
  // Lowered until the soles sink by the static depth, the weight shared by the 8 sole
  // corners: depth = m g / (8 k).
  double lowest = SimTK::Infinity;
  for (int side = 0; side < 2; ++side)
    for (const Vec3& c : ground_.findBoxCornersInGround(s, sole_box_[side])) lowest = std::min(lowest, c[2]);
  const double depth = mass() * kGravity / (8 * ground_.params().normal_stiffness_N_per_m);
  X_WP.translation().z() -= lowest + depth;
  root.setQToFitTransform(s, toSimTK(X_WP));
  matter_.getSystem().realize(s, SimTK::Stage::Velocity);
  impedance_->useStepDamping(s, control_period_s);
  hands_->useStepDamping(s, control_period_s);
}

void HumanPartner::startFollower(const SimTK::State& s, const Eigen::VectorXd& q_ref) {
  std::array<human::FootPose, 2> feet;
  for (int side = 0; side < 2; ++side) {
    const SimTK::Transform X = findSegmentTransform(s, side == 0 ? "left_foot" : "right_foot");
    feet[std::size_t(side)] = {Eigen::Vector2d(X.p()[0], X.p()[1]), yawOf(X.R())};
  }
  human::FollowerParams fp = p_.follower;
  fp.balance.com_height_m = calcCom(s)[2];
  follower_ = std::make_unique<human::Follower>(body_, fp, p_.pattern, p_.seed, q_ref, feet, toEigen(calcCom(s)),
                                                toEigen(findSegmentTransform(s, "pelvis")));
}

void HumanPartner::place(SimTK::State& s, double control_period_s) {
  matter_.getSystem().realize(s, SimTK::Stage::Position);
  const SimTK::Transform X_GR = robot_.findLinkTransformInGround(s, ReemcNames::base);
  // Pelvis facing the robot, knees bent by pelvis_drop_m.
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.translation() << X_GR.p()[0] + p_.distance_m, X_GR.p()[1], body_.pelvisHeight() - p_.follower.pelvis_drop_m;
  X_WP.linear() = Eigen::AngleAxisd(SimTK::Pi, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::VectorXd q_legs = solveLegPosture(X_WP);
  // A follower too far to reach steps closer, 1 cm at a time (down to 0.45 m): people of
  // other statures stand at other distances.
  Eigen::VectorXd q = q_legs, q_ref = q_legs;
  for (double distance = p_.distance_m;; distance -= 0.01) {
    X_WP.translation().x() = X_GR.p()[0] + distance;
    q = q_ref = q_legs;
    const double worst = solveArmPosture(s, X_WP, q, q_ref);
    if (worst <= 5e-3) {  // m: within the palm contact's compliance
      distance_m_ = distance;
      break;
    }
    if (distance < 0.45)
      throw InputError("human.distance_m: the robot's hands are out of the follower's reach from " +
                       formatNumber(p_.distance_m) + " m down to 0.45 m (" + formatNumber(worst * 1e3) +
                       " mm short)");
  }
  setStartState(s, q, q_ref, X_WP, control_period_s);
  startFollower(s, q_ref);
  updateGravityCompensation(s);
}

SimTK::Vec3 HumanPartner::calcCom(const SimTK::State& s) const {
  if (mass_points_.empty()) mass_points_ = multibody::findBodyMassPoints(matter_, s, bodies_);
  return multibody::calcMassCenter(s, mass_points_);
}

void HumanPartner::updateGravityCompensation(const SimTK::State& s) {
  SimTK::Vector_<SimTK::SpatialVec>& F = gravity_forces_;  // reused: this runs every tick
  if (F.size() != matter_.getNumBodies()) {
    F.resize(matter_.getNumBodies());
    F.setToZero();  // the robot's entries stay zero: only the follower's bodies are written
  }
  const Vec3 g(0, 0, -kGravity);
  if (body_mass_.empty())  // mass properties are fixed from the Instance stage on
    for (SimTK::MobilizedBodyIndex b : bodies_) {
      const auto& body = matter_.getMobilizedBody(b);
      const SimTK::MassProperties& mp = body.getBodyMassProperties(s);
      body_mass_.push_back(BodyMass{b, &body, mp.getMass(), mp.getMassCenter()});
    }
  for (const BodyMass& b : body_mass_) {  // every body of the follower's tree
    const Vec3 r = b.body->getBodyRotation(s) * b.p_BC;
    F[b.index] = SimTK::SpatialVec(r % (b.m * g), b.m * g);
  }
  // J^T F on the follower's tree alone (the robot's bodies carry none of these forces).
  SimTK::Vector& f = gravity_generalized_;
  if (f.size() != s.getNU()) f.resize(s.getNU());
  tree(s).multiplyByJacobianTranspose(s, F, f);
  impedance_->slots(s);
  for (const Impedance::Entry& e : impedance_->entries) impedance_->tau_g[e.joint] = -f[e.u];
}

std::array<HandContact::Reading, 2> HumanPartner::calcHandReadings(const SimTK::State& s) const {
  return {hands_->calcReading(s, 0), hands_->calcReading(s, 1)};
}

human::WorldCues HumanPartner::senseRobot(const SimTK::State& s) const {
  human::WorldCues w;
  w.robot_torso_yaw = robot_.getJointPositions(s)[std::size_t(robot_.jointIndex(ReemcNames::torso_yaw_joint))];
  Eigen::Vector2d mid = Eigen::Vector2d::Zero();
  for (int side = 0; side < 2; ++side) {
    const Vec3 p = robot_.findLinkTransformInGround(s, ReemcNames::sole[side]).p();
    w.robot_feet[std::size_t(side)] = {p[0], p[1]};
    mid += 0.5 * w.robot_feet[std::size_t(side)];
  }
  const Vec3 base = robot_.findLinkTransformInGround(s, ReemcNames::base).p();
  w.robot_base_offset = Eigen::Vector2d(base[0], base[1]) - mid;
  // Hands relative to the trunk (the arms' deflection), in W axes at the trunk's start yaw:
  // the follower's own steps do not move them, the partner's hands do.
  const SimTK::Transform X_GT = findSegmentTransform(s, "thorax");
  const SimTK::Rotation R_WT0(SimTK::Pi, SimTK::ZAxis);
  for (int side = 0; side < 2; ++side) {
    const Vec3 palm = matter_.getMobilizedBody(built_.link(side == 0 ? "left_hand" : "right_hand").body)
                          .findStationLocationInGround(s, palm_point_H_[side]);
    const Vec3 off = R_WT0 * (~X_GT * palm);
    w.hand_offset[std::size_t(side)] = {off[0], off[1]};
  }
  const Vec3 left = R_WT0 * Vec3(0, 1, 0);
  w.follower_left = {left[0], left[1]};
  return w;
}

void HumanPartner::tick(SimTK::State& s, double dt) {
  human::FollowerInput in;
  in.t = s.getTime();
  in.q = getJointPositions(s);
  in.X_W_pelvis = toEigen(findSegmentTransform(s, "pelvis"));
  in.com = toEigen(calcCom(s));
  const auto hands = calcHandReadings(s);
  for (int i = 0; i < 2; ++i) in.hand_force[std::size_t(i)] = toEigen(hands[std::size_t(i)].f_on_human_G);
  in.cues = senseRobot(s);
  const human::FollowerOutput out = follower_->update(in, dt);
  for (std::size_t i = 0; i < joints_.size(); ++i) {
    (*q_c_)[i] = out.q_c[int(i)];
    (*qdot_c_)[i] = out.qdot_c[int(i)];
  }
  events_.insert(events_.end(), out.events.begin(), out.events.end());
  updateGravityCompensation(s);
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

HumanPartner::Commands HumanPartner::getCommands() const {
  return {*q_c_, *qdot_c_, impedance_->tau_g};
}

void HumanPartner::setCommands(SimTK::State& s, const Commands& c) {
  *q_c_ = c.q_c;
  *qdot_c_ = c.qdot_c;
  impedance_->tau_g = c.tau_g;
  s.invalidateAllCacheAtOrAbove(SimTK::Stage::Dynamics);
}

const std::vector<double>& HumanPartner::jointTorques() const { return impedance_->tau; }
const std::vector<double>& HumanPartner::gravityTorques() const { return impedance_->tau_g; }

std::vector<HumanPartner::JointImpedance> HumanPartner::jointImpedances() const {
  std::vector<JointImpedance> out;
  const double share = p_.follower.impedance.gravity_compensation;
  for (const Impedance::Entry& e : impedance_->entries)
    out.push_back(JointImpedance{e.body, e.k, e.d, e.d_step, impedance_->q_ref[e.joint],
                                 share * impedance_->tau_g[e.joint], e.tau_max, e.partner, e.k_c, e.d_c});
  return out;
}

const multibody::ArticulatedTree& HumanPartner::tree(const SimTK::State& s) const {
  if (!tree_) tree_ = std::make_unique<multibody::ArticulatedTree>(matter_, s, built_.root, servoedJointBodies());
  return *tree_;
}

std::vector<SimTK::MobilizedBodyIndex> HumanPartner::servoedJointBodies() const {
  std::vector<SimTK::MobilizedBodyIndex> out;
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (human::isLegJoint(joints_[i])) out.push_back(joint_body_[i]);
  return out;
}

void HumanPartner::fillServoAccelerations(const SimTK::State& s, SimTK::Vector& udot) const {
  if (servo_slots_.empty())  // the slots are fixed once the Model stage is realized
    for (std::size_t i = 0; i < joints_.size(); ++i)
      if (human::isLegJoint(joints_[i])) {
        const SimTK::MobilizedBody& body = matter_.getMobilizedBody(joint_body_[i]);
        servo_slots_.push_back(ServoSlot{int(i), int(body.getFirstQIndex(s)), int(body.getFirstUIndex(s))});
      }
  const double* q = s.getQ().getContiguousScalarData();
  const double* u = s.getU().getContiguousScalarData();
  double* ud = udot.updContiguousScalarData();
  for (const ServoSlot& slot : servo_slots_)
    ud[slot.u] = multibody::servoAcceleration(p_.leg_servo, (*q_c_)[slot.joint], (*qdot_c_)[slot.joint],
                                              q[slot.q], u[slot.u]);
}

std::vector<human::FollowerEvent> HumanPartner::takeEvents() {
  std::vector<human::FollowerEvent> e;
  e.swap(events_);
  return e;
}

std::vector<human::FollowerEvent> HumanPartner::finish(double t) {
  std::vector<human::FollowerEvent> e = takeEvents();
  const std::vector<human::FollowerEvent> last = follower_->finish(t);
  e.insert(e.end(), last.begin(), last.end());
  return e;
}

}  // namespace duet::coupling
