#include "duet/robot/walking.h"

#include <algorithm>
#include <cmath>

#include "duet/constants.h"
#include "duet/multibody/eigen_simtk.h"

namespace duet::robot {

namespace {

using multibody::toEigen;

Eigen::Matrix3d rotX(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()).toRotationMatrix(); }
Eigen::Matrix3d rotY(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix(); }
Eigen::Matrix3d rotZ(double a) { return Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

}  // namespace

LegGeometry LegGeometry::fromRobot(const Robot& robot) {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  const Robot zero(robot.sharedModel(), matter, /*weld_base=*/true);
  system.realizeTopology();
  SimTK::State s = system.getDefaultState();
  system.realize(s, SimTK::Stage::Position);
  auto at = [&](const std::string& link) { return toEigen(zero.findLinkTransformInGround(s, link).p()); };
  LegGeometry g;
  const char* side_name[2] = {"left", "right"};
  for (int side = 0; side < 2; ++side) {
    const std::string leg = std::string("leg_") + side_name[side] + "_";
    g.p_BH[side] = at(leg + "1_link");
    g.thigh_m = (at(leg + "4_link") - at(leg + "3_link")).norm();
    g.shank_m = (at(leg + "5_link") - at(leg + "4_link")).norm();
    g.ankle_height_m = (at(leg + "6_link") - at(ReemcNames::sole[side])).norm();
  }
  return g;
}

bool solveLegIk(const LegGeometry& leg, int side, const Eigen::Isometry3d& X_WB,
                const Eigen::Isometry3d& X_WS, Eigen::Matrix<double, 6, 1>& q) {
  const Eigen::Matrix3d& R_B = X_WB.linear();
  const Eigen::Matrix3d& R_F = X_WS.linear();
  const Eigen::Vector3d p_hip = X_WB * leg.p_BH[side];
  const Eigen::Vector3d p_ankle = X_WS * Eigen::Vector3d(0, 0, leg.ankle_height_m);
  const Eigen::Vector3d r = R_F.transpose() * (p_hip - p_ankle);  // ankle -> hip, foot frame
  const double A = leg.thigh_m, B = leg.shank_m, C = r.norm();
  double c = (C * C - A * A - B * B) / (2 * A * B);
  const bool reachable = c <= 1.0 && c >= -1.0;
  c = std::clamp(c, -1.0, 1.0);
  const double knee = std::acos(c);
  const double alpha = std::asin(std::clamp(A * std::sin(knee) / C, -1.0, 1.0));
  const double ankle_pitch =
      -std::atan2(r.x(), std::copysign(std::hypot(r.y(), r.z()), r.z())) - alpha;
  const double ankle_roll = std::atan2(r.y(), r.z());
  const Eigen::Matrix3d R =
      R_B.transpose() * R_F * rotX(ankle_roll).transpose() * rotY(knee + ankle_pitch).transpose();
  const double yaw = std::atan2(-R(0, 1), R(1, 1));
  const double roll = std::atan2(R(2, 1), -R(0, 1) * std::sin(yaw) + R(1, 1) * std::cos(yaw));
  const double pitch = std::atan2(-R(2, 0), R(2, 2));
  q << yaw, roll, pitch, knee, ankle_pitch, ankle_roll;
  return reachable;
}

double calcLeftForceShare(const Eigen::Vector2d& p_d, const Eigen::Vector2d& p_left,
                          const Eigen::Vector2d& p_right) {
  const Eigen::Vector2d d = p_left - p_right;
  const double n2 = d.squaredNorm();
  if (n2 < 1e-12) return 0.5;  // coincident points: no information, share equally
  return std::clamp((p_d - p_right).dot(d) / n2, 0.0, 1.0);
}

std::array<double, 2> distributeFootForces(double alpha, double total_N,
                                           const std::array<double, 2>& min_N) {
  double left = alpha * total_N;
  if (min_N[0] + min_N[1] <= total_N) left = std::clamp(left, min_N[0], total_N - min_N[1]);
  return {left, total_N - left};
}

double stepForceDifferenceControl(double dz, double df_desired, double df_measured, double D,
                                  double T, double dt, double limit) {
  dz += dt * ((df_desired - df_measured) / D - dz / T);
  return std::clamp(dz, -limit, limit);
}

double stepServoLead(double lead, double a0, double a1, double w, double zeta, double T) {
  const double tau = 2 * zeta / w;
  const double e = std::exp(-T / tau);
  return e * lead + (1 - e) * a0 / (w * w) + (a1 - a0) / (w * w) * (1 - tau * (1 - e) / T);
}

namespace {

/// f'' at t by central difference, h = 1 ms: on the swing polynomial < 1e-7 m after the / w^2.
template <class F>
auto secondDifference(F&& f, double t) {
  const double h = 1e-3;
  return decltype(f(t))((f(t + h) - 2 * f(t) + f(t - h)) / (h * h));
}

Eigen::Vector3d startCom(const Robot& robot, const SimTK::State& s) {
  return toEigen(robot.calcCenterOfMass(s));
}

WalkingParams withComHeight(WalkingParams p, const Robot& robot, const SimTK::State& s) {
  p.preview.com_height_m = startCom(robot, s).z();  // the model's own COM height, over the ground
  return p;
}

}  // namespace

WalkingController::WalkingController(const Robot& robot, FootstepPlan plan, WalkingParams params,
                                     const SimTK::State& s)
    : robot_(robot),
      plan_(std::move(plan)),
      params_(withComHeight(std::move(params), robot, s)),
      leg_(LegGeometry::fromRobot(robot)),
      gains_(calcPreviewGains(params_.preview)),
      axes_{PreviewAxis(params_.preview, gains_, startCom(robot, s).x()),
            PreviewAxis(params_.preview, gains_, startCom(robot, s).y())} {
  for (int side = 0; side < 2; ++side)
    for (int j = 0; j < 6; ++j) leg_index_[6 * side + j] = robot.jointIndex(ReemcNames::leg_joints[side][j]);
  const std::vector<double> q = robot.getJointPositions(s);
  for (int i = 0; i < 12; ++i) q_target_[i] = q[leg_index_[i]];
  q_target_prev_ = q_target_;
  t_next_update_ = t_last_update_ = s.getTime();
}

Eigen::Vector2d WalkingController::calcMeasuredZmp(const Robot& robot, const SimTK::State& s,
                                                   const RobotSensors& sensors, double min_force,
                                                   std::array<double, 2>& fz) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double total = 0;
  for (int side = 0; side < 2; ++side) {
    const SimTK::SpatialVec& w = sensors.ankle[side].external_S;  // about the sole origin, in S
    fz[side] = w[1][2];
    if (fz[side] < min_force) continue;
    // The sole frame lies in the contact plane, so the CoP is (-tau_y, tau_x) / f_z there.
    const SimTK::Vec3 cop_S(-w[0][1] / fz[side], w[0][0] / fz[side], 0);
    const SimTK::Vec3 cop_W = robot.findLinkTransformInGround(s, ReemcNames::sole[side]) * cop_S;
    sum += fz[side] * Eigen::Vector2d(cop_W[0], cop_W[1]);
    total += fz[side];
  }
  return total > 0 ? Eigen::Vector2d(sum / total) : Eigen::Vector2d::Constant(std::nan(""));
}

Eigen::Isometry3d WalkingController::footTarget(int side, double t) const {
  const Foot foot = side == 0 ? Foot::Left : Foot::Right;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const PlannedStep* step = plan_.stepAt(t);
  // Force difference control: left -dz/2, right +dz/2 (Kajita 2010 eq. 16).
  const double dz = (side == 0 ? -0.5 : 0.5) * foot_dz_;
  Eigen::Vector3d p;
  if (step && step->foot == foot && t >= step->t_liftoff) {
    p = plan_.swingPosition(*step, t);
    X.linear() = rotZ(plan_.swingYaw(*step, t));
  } else {
    const FootPose pose = plan_.footAt(foot, t);
    p = Eigen::Vector3d(pose.p.x(), pose.p.y(), 0);
    X.linear() = rotZ(pose.yaw) * rotY(ankle_offset_[side].x()) * rotX(ankle_offset_[side].y());
  }
  X.translation() = p + foot_lead_[side] + Eigen::Vector3d(0, 0, dz - sink_ff_[side]);
  return X;
}

void WalkingController::updateHandShift(const SimTK::State& s, const RobotSensors& sensors,
                                        const Eigen::Vector2d& p_ref, double normal_force) {
  const StabilizerParams& st = params_.stabilizer;
  SimTK::Vec3 moment(0);
  double f_up = 0;
  const SimTK::Vec3 p(p_ref.x(), p_ref.y(), 0);
  for (int side = 0; side < 2; ++side) {
    const SimTK::Transform X_WS = robot_.findLinkTransformInGround(s, ReemcNames::wrist_ft[side]);
    const SimTK::Vec3 f = X_WS.R() * sensors.wrist[side].external_S[1];
    const SimTK::Vec3 m = X_WS.R() * sensors.wrist[side].external_S[0];
    moment += m + (X_WS.p() - p) % f;
    f_up += f[2];
  }
  const double N = std::max(normal_force, 0.5 * (normal_force + f_up));
  Eigen::Vector2d shift = Eigen::Vector2d::Zero();
  if (N > st.min_contact_force_N) shift = Eigen::Vector2d(moment[1], -moment[0]) / N;
  const double a = params_.preview.period_s / st.hand_wrench_time_constant_s;
  hand_shift_ += a * (shift - hand_shift_);
  for (int k = 0; k < 2; ++k)
    hand_shift_[k] = std::clamp(hand_shift_[k], -st.max_hand_wrench_shift_m, st.max_hand_wrench_shift_m);
}

void WalkingController::updateAnkleDamping(const RobotSensors& sensors,
                                           const std::array<double, 2>& fz, double T) {
  const StabilizerParams& st = params_.stabilizer;
  for (int side = 0; side < 2; ++side) {
    const double f = fz[side];
    Eigen::Vector2d rate = -ankle_offset_[side] / st.ankle_time_constant_s;
    const bool single = fz[1 - side] < st.min_contact_force_N;
    if (f >= st.min_contact_force_N && single) {
      const SimTK::SpatialVec& w = sensors.ankle[side].external_S;
      const Eigen::Vector2d cop(-w[0][1] / f, w[0][0] / f);  // sole frame
      const double outward = side == 0 ? 1.0 : -1.0;
      const Eigen::Vector2d target(plan_.gait().zmp_forward_m, outward * plan_.gait().zmp_outward_m);
      // pitch: CoP ahead of its target -> toes up (negative rotation about y);
      // roll: CoP left of its target -> raise the left edge (positive rotation about x).
      rate.x() += -f * (cop.x() - target.x()) / st.ankle_damping_N_m_s_per_rad;
      rate.y() += f * (cop.y() - target.y()) / st.ankle_damping_N_m_s_per_rad;
    }
    ankle_offset_[side] += T * rate;
    for (int a = 0; a < 2; ++a)
      ankle_offset_[side][a] =
          std::clamp(ankle_offset_[side][a], -st.max_ankle_offset_rad, st.max_ankle_offset_rad);
  }
}

void WalkingController::updateForceDifference(const SimTK::State& state, const Eigen::Vector2d& p_d,
                                              const std::array<double, 2>& fz, double t,
                                              double T) {
  const StabilizerParams& st = params_.stabilizer;
  const GaitParams& g = plan_.gait();
  const PlannedStep* step = plan_.stepAt(t);
  std::array<double, 2> lo{0, 0};
  Eigen::Vector2d p_foot[2];
  int tracking = -1;
  for (int side = 0; side < 2; ++side) {
    const Foot foot = side == 0 ? Foot::Left : Foot::Right;
    p_foot[side] = calcFootZmpPoint(plan_.footAt(foot, t), foot, g);
    const bool mover = step && int(step->foot) == side;
    const bool swinging = mover && t >= step->t_liftoff;
    const bool down = fz[side] >= st.min_contact_force_N;
    if (!swinging) airborne_[side] = false;
    if (swinging && !down) airborne_[side] = landing_[side] = true;
    if (landing_[side] && fz[side] >= st.min_foot_force_N) landing_[side] = false;
    if (landing_[side]) tracking = side;
    // A foot that is down keeps a least load unless it is about to lift (its step's double
    // support, or a swing that has not left the ground yet).
    if (down && !(mover && !airborne_[side])) lo[side] = st.min_foot_force_N;
  }
  // Distribute the measured total (not m g): vertical COM dynamics then leave the difference alone.
  const double alpha = calcLeftForceShare(p_d, p_foot[0], p_foot[1]);
  const double total = std::max(fz[0], 0.0) + std::max(fz[1], 0.0);
  desired_fz_ = distributeFootForces(alpha, total, lo);
  if (tracking >= 0) {
    // From lift-off until it carries its least load, a foot's sole follows its planned height
    // (0 after the swing): dz integrates the measured error, so the stance sag, tilt and servo
    // lag do not make it touch down early and hard.
    const double z_plan = step && int(step->foot) == tracking && t >= step->t_liftoff
                              ? plan_.swingPosition(*step, t).z()
                              : 0.0;
    const double e =
        robot_.findLinkTransformInGround(state, ReemcNames::sole[tracking]).p()[2] - z_plan;
    foot_dz_ += (tracking == 1 ? -1.0 : 1.0) * T / st.swing_height_time_constant_s * e;
    foot_dz_ = std::clamp(foot_dz_, -st.max_force_difference_offset_m, st.max_force_difference_offset_m);
    return;
  }
  foot_dz_ = stepForceDifferenceControl(foot_dz_, desired_fz_[0] - desired_fz_[1], fz[0] - fz[1],
                                        st.force_difference_damping_N_s_per_m,
                                        st.force_difference_time_constant_s, T,
                                        st.max_force_difference_offset_m);
}

void WalkingController::stepPreview(const Eigen::Vector2d& p_now, double t) {
  const double T = params_.preview.period_s;
  const int n = params_.preview.preview_steps;
  std::array<std::vector<double>, 2> future{std::vector<double>(n), std::vector<double>(n)};
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector2d p = plan_.zmpReference(t + (j + 1) * T) - hand_shift_;
    future[0][j] = p.x();
    future[1][j] = p.y();
  }
  for (int a = 0; a < 2; ++a) axes_[a].step(p_now[a] - hand_shift_[a], future[a]);
}

Eigen::Vector2d WalkingController::calcDcmCorrection(const SimTK::State& s, const Eigen::Vector3d& com) {
  const StabilizerParams& st = params_.stabilizer;
  const double omega = std::sqrt(params_.preview.gravity / comHeight());
  const Eigen::Vector3d com_vel = toEigen(robot_.calcCenterOfMassVelocity(s));
  const Eigen::Vector2d xi = com.head<2>() + com_vel.head<2>() / omega;
  const Eigen::Vector2d xi_ref(axes_[0].state()[0] + axes_[0].state()[1] / omega,
                               axes_[1].state()[0] + axes_[1].state()[1] / omega);
  status_.dcm_error = xi - xi_ref;
  Eigen::Vector2d correction = -st.dcm_gain * status_.dcm_error;
  for (int a = 0; a < 2; ++a)
    correction[a] = std::clamp(correction[a], -st.max_dcm_correction_m, st.max_dcm_correction_m);
  return correction;
}

void WalkingController::updateSoleSink(const std::array<double, 2>& fz, double t) {
  const double T = params_.preview.period_s;
  const double t1 = t + T;
  const GaitParams& g = plan_.gait();
  const Eigen::Vector2d p_l = calcFootZmpPoint(plan_.footAt(Foot::Left, t1), Foot::Left, g);
  const Eigen::Vector2d p_r = calcFootZmpPoint(plan_.footAt(Foot::Right, t1), Foot::Right, g);
  const double alpha = calcLeftForceShare(plan_.zmpReference(t1), p_l, p_r);
  // The weight on the soles, low-passed: the measured total itself would close a loop of
  // gain 1 through the sole spring (the feet commanded lower the more they carry: 590
  // landing events in 30 steps at the 2 ms step, measured).
  const double total = std::max(fz[0], 0.0) + std::max(fz[1], 0.0);
  if (!(weight_N_ > 0)) weight_N_ = total;
  weight_N_ += T / params_.weight_time_constant_s * (total - weight_N_);
  sink_ff_ = {alpha * weight_N_ / params_.sole_stiffness_N_per_m,
              (1 - alpha) * weight_N_ / params_.sole_stiffness_N_per_m};
}

Eigen::Isometry3d WalkingController::calcPelvisTarget(const Eigen::Vector2d& com_cmd, double t) const {
  const double yaw = 0.5 * (plan_.footAt(Foot::Left, t).yaw + plan_.footAt(Foot::Right, t).yaw);
  Eigen::Isometry3d X_WB_cmd = Eigen::Isometry3d::Identity();
  X_WB_cmd.linear() = rotZ(yaw);
  const Eigen::Vector3d offset_W = X_WB_cmd.linear() * com_offset_B_;
  X_WB_cmd.translation() =
      Eigen::Vector3d(com_cmd.x() - offset_W.x(), com_cmd.y() - offset_W.y(), params_.pelvis_height_m);
  return X_WB_cmd;
}

void WalkingController::updateServoLead(double t) {
  const double T = params_.preview.period_s;
  // The servo-lag feed-forward inverts the servos the robot has (Robot::servo()).
  const double w = robot_.servo().bandwidth_rad_s, zeta = robot_.servo().damping_ratio;
  const double t1 = t + T;
  const PlannedStep* step = plan_.stepAt(t1);
  for (int side = 0; side < 2; ++side) {
    Eigen::Vector3d acc = Eigen::Vector3d::Zero();
    if (step && int(step->foot) == side && t1 >= step->t_liftoff)
      acc = secondDifference([&](double t) { return plan_.swingPosition(*step, t); }, t1);
    for (int a = 0; a < 3; ++a)
      foot_lead_[side][a] = stepServoLead(foot_lead_[side][a], foot_acc_[side][a], acc[a], w, zeta, T);
    foot_acc_[side] = acc;
  }
  const Eigen::Vector2d acc(axes_[0].state()[2], axes_[1].state()[2]);
  for (int a = 0; a < 2; ++a)
    pelvis_lead_[a] = stepServoLead(pelvis_lead_[a], pelvis_acc_[a], acc[a], w, zeta, T);
  pelvis_acc_ = acc;
}

void WalkingController::solveLegTargets(const Eigen::Isometry3d& X_WB_cmd, double t) {
  const double T = params_.preview.period_s;
  status_.ik_ok = true;
  q_target_prev_ = q_target_;
  for (int side = 0; side < 2; ++side) {
    Eigen::Matrix<double, 6, 1> q;
    status_.ik_ok &= solveLegIk(leg_, side, X_WB_cmd, footTarget(side, t + T), q);
    q_target_.segment<6>(6 * side) = q;
  }
}

void WalkingController::replan(const SimTK::State& s, const RobotSensors& sensors, double t) {
  const double T = params_.preview.period_s;
  const StabilizerParams& st = params_.stabilizer;
  const Eigen::Vector3d com = toEigen(robot_.calcCenterOfMass(s));
  const Eigen::Isometry3d X_WB = toEigen(robot_.findLinkTransformInGround(s, ReemcNames::base));
  com_offset_B_ = X_WB.linear().transpose() * (com - X_WB.translation());

  std::array<double, 2> fz{0, 0};
  const Eigen::Vector2d zmp_m = calcMeasuredZmp(robot_, s, sensors, st.min_contact_force_N, fz);

  const bool in_contact = fz[0] >= st.min_contact_force_N || fz[1] >= st.min_contact_force_N;
  const Eigen::Vector2d p_now = plan_.zmpReference(t);
  if (st.enabled) updateHandShift(s, sensors, p_now, fz[0] + fz[1]);

  stepPreview(p_now, t);
  const Eigen::Vector2d model_zmp(axes_[0].zmp(), axes_[1].zmp());
  Eigen::Vector2d com_cmd(axes_[0].state()[0], axes_[1].state()[0]);
  status_.com_ref = com_cmd;

  if (st.enabled && in_contact) {
    com_cmd += calcDcmCorrection(s, com);
    updateAnkleDamping(sensors, fz, T);
    if (st.force_difference_control) updateForceDifference(s, p_now, fz, t, T);
  }
  if (params_.sole_stiffness_N_per_m > 0) updateSoleSink(fz, t);

  Eigen::Isometry3d X_WB_cmd = calcPelvisTarget(com_cmd, t);
  if (params_.servo_lead) {
    updateServoLead(t);
    X_WB_cmd.translation().head<2>() += pelvis_lead_;
  }
  solveLegTargets(X_WB_cmd, t);

  status_.t = t;
  status_.zmp_ref = p_now;
  status_.zmp_model = model_zmp;
  status_.zmp_measured = zmp_m;
  status_.hand_shift = hand_shift_;
  status_.com_measured = com.head<2>();
  status_.ankle_offset = ankle_offset_;
  status_.contact_force_N = fz;
  status_.desired_force_N = desired_fz_;
  status_.foot_height_difference_m = foot_dz_;
}

void WalkingController::update(const SimTK::State& s, const RobotSensors& sensors,
                               std::vector<double>& q_c, std::vector<double>& qdot_c) {
  const double t = s.getTime();
  const double T = params_.preview.period_s;
  if (t + 1e-9 >= t_next_update_) {
    // On the grid: at a 2 ms tick the 5 ms updates fall at 0, 6, 10, 16, ... ms. Timing them
    // from the tick instead (targets for tick + T, next update a period after the tick) made
    // every period last 6 ms while the commands' velocity assumed 5: the joints ran ~4 ms
    // ahead of the plan (1.5 mm at the swing foot's top speed, measured).
    const double t_grid = t_next_update_ + T * std::floor((t + 1e-9 - t_next_update_) / T);
    replan(s, sensors, t_grid);
    t_last_update_ = t_grid;
    t_next_update_ = t_grid + T;
  }
  // Between updates, ramp from the previous target to the new one over one period.
  const double a = std::clamp((t - t_last_update_) / T, 0.0, 1.0);
  for (int i = 0; i < 12; ++i) {
    q_c[leg_index_[i]] = q_target_prev_[i] + a * (q_target_[i] - q_target_prev_[i]);
    qdot_c[leg_index_[i]] = (q_target_[i] - q_target_prev_[i]) / T;
  }
}

}  // namespace duet::robot
