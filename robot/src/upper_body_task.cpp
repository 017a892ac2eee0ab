#include "duet/robot/upper_body_task.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "duet/input_error.h"
#include "duet/multibody/eigen_simtk.h"

namespace duet::robot {

namespace {

using multibody::toEigen;

/// The bodies on the path from `body` to Ground (`body` first, Ground left out): the joints
/// whose mobilizers move `body`. One walk per hand instead of one per joint (each step is a
/// mobilizer lookup with debug validation in Debian's Simbody).
std::vector<SimTK::MobilizedBodyIndex> pathToGround(const SimTK::SimbodyMatterSubsystem& matter,
                                                    SimTK::MobilizedBodyIndex body) {
  std::vector<SimTK::MobilizedBodyIndex> path;
  for (SimTK::MobilizedBodyIndex b = body; b != 0;
       b = matter.getMobilizedBody(b).getParentMobilizedBody().getMobilizedBodyIndex())
    path.push_back(b);
  return path;
}

/// The hands' current poses and the current joint positions: targets that ask for no motion.
UpperBodyTargets currentTargets(const Robot& robot, const SimTK::State& s) {
  UpperBodyTargets t;
  t.q_d = gatherUpperBody(robot.getJointPositions(s));
  for (int side = 0; side < 2; ++side) t.X_d[side] = calcHandKinematics(robot, s, side).X_BH;
  return t;
}

bool sameTargets(const UpperBodyTargets& a, const UpperBodyTargets& b) {
  for (std::size_t h = 0; h < 2; ++h)
    if (a.X_d[h].matrix() != b.X_d[h].matrix() || a.F_app[h] != b.F_app[h]) return false;
  return a.q_d == b.q_d;
}

/// Rotation vector of R_b R_a^T (base frame): slerp from a to b turns about it.
Eigen::Vector3d rotationBetween(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(R_b * R_a.transpose()));
  return aa.angle() * aa.axis();
}

}  // namespace

HandChain findHandChain(const Robot& robot, const SimTK::State& s, int side) {
  const auto& matter = robot.matter();
  const std::vector<SimTK::MobilizedBodyIndex> path =
      pathToGround(matter, robot.built().link(ReemcNames::hand[side]).body);
  const auto& names = upperBodyJointNames();
  HandChain chain;
  chain.side = side;
  for (int c = 0; c < kUpperBodyJoints; ++c) {
    const JointMobilizer& j = robot.built().joint(names[c]);
    const SimTK::MobilizedBody& mobod = matter.getMobilizedBody(j.body);
    chain.joints[std::size_t(c)] = HandChain::Joint{&mobod, int(mobod.getFirstUIndex(s)),
                                                    std::find(path.begin(), path.end(), j.body) != path.end(),
                                                    mobod.getOutboardFrame(s)};
  }
  return chain;
}

HandKinematics calcHandKinematics(const Robot& robot, const SimTK::State& s, int side) {
  return calcHandKinematics(robot, s, findHandChain(robot, s, side));
}

HandKinematics calcHandKinematics(const Robot& robot, const SimTK::State& s, const HandChain& chain) {
  const SimTK::Transform X_GB = robot.findLinkTransformInGround(s, ReemcNames::base);
  const SimTK::Transform X_GH = robot.findLinkTransformInGround(s, ReemcNames::hand[chain.side]);
  const Eigen::Matrix3d R_BG = toEigen(X_GB.R()).transpose();
  HandKinematics k;
  const SimTK::Transform X_BH = ~X_GB * X_GH;
  k.X_BH.linear() = toEigen(X_BH.R());
  k.X_BH.translation() = Eigen::Vector3d(X_BH.p()[0], X_BH.p()[1], X_BH.p()[2]);

  // Revolute joints: column = [a x (p_H - p_j); a] with a the joint axis (the mobilizer's
  // z, Pin convention) and p_j a point on it, zero for joints not between hand and base. This
  // is Simbody's frame Jacobian restricted to the 16 columns (test_kinematics checks the
  // same Jacobian against finite differences), at a fraction of calcFrameJacobian's cost.
  const double* u = s.getU().getContiguousScalarData();
  const Eigen::Vector3d p_H(X_GH.p()[0], X_GH.p()[1], X_GH.p()[2]);
  Eigen::Matrix<double, kUpperBodyJoints, 1> qdot;
  for (int c = 0; c < kUpperBodyJoints; ++c) {
    const HandChain::Joint& j = chain.joints[std::size_t(c)];
    qdot[c] = u[j.u];
    if (!j.on_path) continue;
    const SimTK::Transform X_GM = j.mobod->getBodyTransform(s) * j.X_BM;
    const Eigen::Vector3d a(X_GM.z()[0], X_GM.z()[1], X_GM.z()[2]);
    const Eigen::Vector3d p_j(X_GM.p()[0], X_GM.p()[1], X_GM.p()[2]);
    k.J.block<3, 1>(0, c) = R_BG * a.cross(p_H - p_j);
    k.J.block<3, 1>(3, c) = R_BG * a;
  }
  k.V_BH = k.J * qdot;
  return k;
}

Vector6d calcPoseError(const Eigen::Isometry3d& X, const Eigen::Isometry3d& X_d) {
  Vector6d e;
  e.head<3>() = X.translation() - X_d.translation();
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(X.linear() * X_d.linear().transpose()));
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

Vector6d calcHandWrench(const Robot& robot, const SimTK::State& s, const RobotSensors& sensors,
                        int side) {
  const SimTK::Transform X_GB = robot.findLinkTransformInGround(s, ReemcNames::base);
  const SimTK::Transform X_GS = robot.findLinkTransformInGround(s, ReemcNames::wrist_ft[side]);
  const SimTK::Vec3 p_GH = robot.findLinkTransformInGround(s, ReemcNames::hand[side]).p();
  const SimTK::SpatialVec& w = sensors.wrist[side].external_S;
  const SimTK::Vec3 f_G = X_GS.R() * w[1];
  const SimTK::Vec3 m_G = X_GS.R() * w[0] + (X_GS.p() - p_GH) % f_G;  // about the palm origin
  const SimTK::Vec3 f_B = ~X_GB.R() * f_G, m_B = ~X_GB.R() * m_G;
  Vector6d out;
  out << f_B[0], f_B[1], f_B[2], m_B[0], m_B[1], m_B[2];
  return out;
}

WrenchLowPass::WrenchLowPass(double cutoff_hz, double period_s)
    : a_(cutoff_hz > 0 ? 1.0 - std::exp(-2.0 * M_PI * cutoff_hz * period_s) : 1.0) {}

const Vector6d& WrenchLowPass::filter(const Vector6d& x) {
  y_ = started_ ? Vector6d(y_ + a_ * (x - y_)) : x;
  started_ = true;
  return y_;
}

// ---- TargetRamp ---------------------------------------------------------------------------

TargetRamp::TargetRamp(const UpperBodyTargets& targets, double transition_s)
    : start_(targets), goal_(targets), transition_s_(transition_s) {
  requireFinite("controller.transition_s", transition_s);
  if (transition_s < 0) failInput("controller.transition_s", formatNumber(transition_s) + " must be >= 0");
}

void TargetRamp::setGoal(const UpperBodyTargets& goal, double t) {
  if (sameTargets(goal, goal_)) return;
  start_ = commanded(t);  // continuous in value: the new transition leaves from where it is
  goal_ = goal;
  t0_ = t;
  for (std::size_t h = 0; h < 2; ++h)
    rotation_[h] = rotationBetween(start_.X_d[h].linear(), goal_.X_d[h].linear());
}

UpperBodyTargets TargetRamp::commanded(double t) const {
  const double s = transitionFraction(t - t0_, transition_s_);
  if (s >= 1.0) return goal_;
  if (s <= 0.0) return start_;
  UpperBodyTargets c;
  for (std::size_t h = 0; h < 2; ++h) {
    const Eigen::Quaterniond q0(start_.X_d[h].linear()), q1(goal_.X_d[h].linear());
    c.X_d[h].linear() = q0.slerp(s, q1).toRotationMatrix();
    c.X_d[h].translation() =
        start_.X_d[h].translation() + s * (goal_.X_d[h].translation() - start_.X_d[h].translation());
    c.F_app[h] = start_.F_app[h] + s * (goal_.F_app[h] - start_.F_app[h]);
  }
  c.q_d = start_.q_d + s * (goal_.q_d - start_.q_d);
  return c;
}

UpperBodyTargetRates TargetRamp::rates(double t) const {
  const double ds = transitionRate(t - t0_, transition_s_);
  UpperBodyTargetRates r;
  for (std::size_t h = 0; h < 2; ++h) {
    r.V_d[h].head<3>() = ds * (goal_.X_d[h].translation() - start_.X_d[h].translation());
    r.V_d[h].tail<3>() = ds * rotation_[h];
  }
  r.qdot_d = ds * (goal_.q_d - start_.q_d);
  return r;
}

// ---- UpperBodyTask --------------------------------------------------------------------------

UpperBodyTask::UpperBodyTask(const Robot& robot, UpperBodyParams params, const SimTK::State& s,
                             double control_period_s)
    : robot_(robot),
      controller_(std::move(params), gatherUpperBody(robot.getJointPositions(s)), control_period_s),
      targets_(currentTargets(robot, s)),
      ramp_(targets_, controller_.params().transition_s),
      commanded_(targets_),
      lowpass_{WrenchLowPass(controller_.params().ft_lowpass_hz, control_period_s),
               WrenchLowPass(controller_.params().ft_lowpass_hz, control_period_s)},
      chains_{findHandChain(robot, s, 0), findHandChain(robot, s, 1)} {}

void UpperBodyTask::setTargets(const UpperBodyTargets& targets, double t) {
  targets_ = targets;
  ramp_.setGoal(targets_, t);
}

void UpperBodyTask::update(const SimTK::State& s, const RobotSensors& sensors,
                           std::vector<double>& q_c, std::vector<double>& qdot_c) {
  const std::array<Vector6d, 2> F_raw{lowpass_[0].filter(calcHandWrench(robot_, s, sensors, 0)),
                                      lowpass_[1].filter(calcHandWrench(robot_, s, sensors, 1))};
  std::array<Vector6d, 2> F_m = F_raw;
  tare(sensors.t, F_m);
  ramp_.setGoal(targets_, sensors.t);  // a change made through updTargets() starts now
  commanded_ = ramp_.commanded(sensors.t);
  const UpperBodyTargetRates rates = ramp_.rates(sensors.t);
  std::array<HandInput, 2> in;
  for (std::size_t side = 0; side < 2; ++side) {
    const HandKinematics k = calcHandKinematics(robot_, s, chains_[side]);
    in[side].F_raw = F_raw[side];
    in[side].F_m = F_m[side];
    in[side].X_err = calcPoseError(k.X_BH, commanded_.X_d[side]);
    in[side].V_err = k.V_BH - rates.V_d[side];
    in[side].F_app = commanded_.F_app[side];
    in[side].F_app_goal = ramp_.goal().F_app[side];
    in[side].J = k.J;
    position_error_[side] = in[side].X_err.head<3>().norm();
  }
  const UpperBodyVector q = gatherUpperBody(sensors.q), qdot = gatherUpperBody(sensors.qdot);
  controller_.step(sensors.t, in, q - commanded_.q_d, qdot - rates.qdot_d);
  scatterUpperBody(controller_.qCommand(), q_c);
  scatterUpperBody(controller_.dqCommand(), qdot_c);
}

void UpperBodyTask::tare(double t, std::array<Vector6d, 2>& F_m) {
  const UpperBodyParams& p = controller_.params();
  if (p.ft_tare_window_s <= 0) return;
  if (!tared_) {
    if (t >= p.ft_tare_time_s - p.ft_tare_window_s && t < p.ft_tare_time_s) {
      for (int side = 0; side < 2; ++side) bias_sum_[side] += F_m[side];
      ++bias_samples_;
    } else if (t >= p.ft_tare_time_s) {
      tared_ = true;
      if (bias_samples_ > 0)
        for (int side = 0; side < 2; ++side) bias_[side] = bias_sum_[side] / bias_samples_;
    }
  }
  for (int side = 0; side < 2; ++side) F_m[side] -= bias_[side];
}

}  // namespace duet::robot
