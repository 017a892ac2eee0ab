#include "duet/experiments/timeseries.h"

#include "duet/io.h"

namespace duet::experiments {

namespace {

template <class Record>
struct Column {
  const char* name;
  double (*get)(const Record&);
};

// timeseries.csv's columns in file order (shared/spec/interfaces.md): the one place that names them.
const Column<RobotSample> kRobotColumns[] = {
    {"t", [](const RobotSample& s) { return s.t; }},
    {"left_hand_x", [](const RobotSample& s) { return s.hand_B[0][0]; }},
    {"left_hand_y", [](const RobotSample& s) { return s.hand_B[0][1]; }},
    {"left_hand_z", [](const RobotSample& s) { return s.hand_B[0][2]; }},
    {"right_hand_x", [](const RobotSample& s) { return s.hand_B[1][0]; }},
    {"right_hand_y", [](const RobotSample& s) { return s.hand_B[1][1]; }},
    {"right_hand_z", [](const RobotSample& s) { return s.hand_B[1][2]; }},
    {"left_ft_fx", [](const RobotSample& s) { return s.wrist_force_B[0][0]; }},
    {"left_ft_fy", [](const RobotSample& s) { return s.wrist_force_B[0][1]; }},
    {"left_ft_fz", [](const RobotSample& s) { return s.wrist_force_B[0][2]; }},
    {"right_ft_fx", [](const RobotSample& s) { return s.wrist_force_B[1][0]; }},
    {"right_ft_fy", [](const RobotSample& s) { return s.wrist_force_B[1][1]; }},
    {"right_ft_fz", [](const RobotSample& s) { return s.wrist_force_B[1][2]; }},
    {"torso_yaw", [](const RobotSample& s) { return s.torso_yaw; }},
    {"torso_pitch", [](const RobotSample& s) { return s.torso_pitch; }},
    {"robot_com_x", [](const RobotSample& s) { return s.com[0]; }},
    {"robot_com_y", [](const RobotSample& s) { return s.com[1]; }},
    {"zmp_x", [](const RobotSample& s) { return s.zmp[0]; }},
    {"zmp_y", [](const RobotSample& s) { return s.zmp[1]; }},
    {"zmp_ref_x", [](const RobotSample& s) { return s.zmp_ref[0]; }},
    {"zmp_ref_y", [](const RobotSample& s) { return s.zmp_ref[1]; }},
    {"com_ref_x", [](const RobotSample& s) { return s.com_ref[0]; }},
    {"com_ref_y", [](const RobotSample& s) { return s.com_ref[1]; }},
    {"left_fz", [](const RobotSample& s) { return s.sole_fz[0]; }},
    {"right_fz", [](const RobotSample& s) { return s.sole_fz[1]; }},
    {"zmp_margin", [](const RobotSample& s) { return s.zmp_margin; }},
};

const Column<FollowerSample> kFollowerColumns[] = {
    {"human_com_x", [](const FollowerSample& s) { return s.com[0]; }},
    {"human_com_y", [](const FollowerSample& s) { return s.com[1]; }},
    {"human_pelvis_z", [](const FollowerSample& s) { return s.pelvis_z; }},
    {"human_left_hand_x", [](const FollowerSample& s) { return s.hand_G[0][0]; }},
    {"human_left_hand_y", [](const FollowerSample& s) { return s.hand_G[0][1]; }},
    {"human_left_hand_z", [](const FollowerSample& s) { return s.hand_G[0][2]; }},
    {"human_right_hand_x", [](const FollowerSample& s) { return s.hand_G[1][0]; }},
    {"human_right_hand_y", [](const FollowerSample& s) { return s.hand_G[1][1]; }},
    {"human_right_hand_z", [](const FollowerSample& s) { return s.hand_G[1][2]; }},
    {"human_left_fx", [](const FollowerSample& s) { return s.hand_force_G[0][0]; }},
    {"human_left_fy", [](const FollowerSample& s) { return s.hand_force_G[0][1]; }},
    {"human_left_fz", [](const FollowerSample& s) { return s.hand_force_G[0][2]; }},
    {"human_right_fx", [](const FollowerSample& s) { return s.hand_force_G[1][0]; }},
    {"human_right_fy", [](const FollowerSample& s) { return s.hand_force_G[1][1]; }},
    {"human_right_fz", [](const FollowerSample& s) { return s.hand_force_G[1][2]; }},
    {"human_arm_effort_Nm", [](const FollowerSample& s) { return s.arm_effort_Nm; }},
    {"feet_distance_m", [](const FollowerSample& s) { return s.feet_distance_m; }},
    {"human_com_ref_x", [](const FollowerSample& s) { return s.com_ref[0]; }},
    {"human_com_ref_y", [](const FollowerSample& s) { return s.com_ref[1]; }},
    {"human_zmp_x", [](const FollowerSample& s) { return s.zmp[0]; }},
    {"human_zmp_y", [](const FollowerSample& s) { return s.zmp[1]; }},
    {"human_dcm_x", [](const FollowerSample& s) { return s.dcm[0]; }},
    {"human_dcm_y", [](const FollowerSample& s) { return s.dcm[1]; }},
    {"human_dcm_ref_x", [](const FollowerSample& s) { return s.dcm_ref[0]; }},
    {"human_dcm_ref_y", [](const FollowerSample& s) { return s.dcm_ref[1]; }},
};

template <class Record, std::size_t N>
void appendRow(std::string& out, const Column<Record> (&columns)[N], const Record& r, bool first) {
  for (const auto& c : columns) {
    if (!first) out += ',';
    out += formatSignificant(c.get(r), kCsvDigits);
    first = false;
  }
}

}  // namespace

std::vector<double> calcRow(const Sample& s) {
  std::vector<double> row;
  for (const auto& c : kRobotColumns) row.push_back(c.get(s.robot));
  if (s.follower)
    for (const auto& c : kFollowerColumns) row.push_back(c.get(*s.follower));
  return row;
}

std::string formatTimeseriesCsv(const std::vector<Sample>& samples, bool with_follower) {
  std::string out;
  bool first = true;
  for (const auto& c : kRobotColumns) out += (first ? "" : ",") + std::string(c.name), first = false;
  if (with_follower)
    for (const auto& c : kFollowerColumns) out += "," + std::string(c.name);
  out += "\n";
  for (const Sample& s : samples) {
    appendRow(out, kRobotColumns, s.robot, true);
    if (s.follower) appendRow(out, kFollowerColumns, *s.follower, false);
    out += "\n";
  }
  return out;
}

}  // namespace duet::experiments
