#include "duet/experiments/timeseries.h"

#include "duet/experiments/columns.h"
#include "duet/io.h"

namespace duet::experiments {

namespace {

/// One column of timeseries.csv: what it is (columns.json) and how to read it off a record.
template <class Record>
struct Column {
  ColumnInfo info;
  double (*get)(const Record&);
};

// timeseries.csv's columns in file order: the one place that names and describes them
// (columns.json, docs/outputs.md).
const Column<RobotSample> kRobotColumns[] = {
    {{"t", "s", "-", "simulated time"}, [](const RobotSample& s) { return s.t; }},
    {{"left_hand_x", "m", "base", "robot left hand link origin, x"},
     [](const RobotSample& s) { return s.hand_B[0][0]; }},
    {{"left_hand_y", "m", "base", "robot left hand link origin, y"},
     [](const RobotSample& s) { return s.hand_B[0][1]; }},
    {{"left_hand_z", "m", "base", "robot left hand link origin, z"},
     [](const RobotSample& s) { return s.hand_B[0][2]; }},
    {{"right_hand_x", "m", "base", "robot right hand link origin, x"},
     [](const RobotSample& s) { return s.hand_B[1][0]; }},
    {{"right_hand_y", "m", "base", "robot right hand link origin, y"},
     [](const RobotSample& s) { return s.hand_B[1][1]; }},
    {{"right_hand_z", "m", "base", "robot right hand link origin, z"},
     [](const RobotSample& s) { return s.hand_B[1][2]; }},
    {{"left_ft_fx", "N", "base", "left wrist F/T: external force on the hand, x"},
     [](const RobotSample& s) { return s.wrist_force_B[0][0]; }},
    {{"left_ft_fy", "N", "base", "left wrist F/T: external force on the hand, y"},
     [](const RobotSample& s) { return s.wrist_force_B[0][1]; }},
    {{"left_ft_fz", "N", "base", "left wrist F/T: external force on the hand, z"},
     [](const RobotSample& s) { return s.wrist_force_B[0][2]; }},
    {{"right_ft_fx", "N", "base", "right wrist F/T: external force on the hand, x"},
     [](const RobotSample& s) { return s.wrist_force_B[1][0]; }},
    {{"right_ft_fy", "N", "base", "right wrist F/T: external force on the hand, y"},
     [](const RobotSample& s) { return s.wrist_force_B[1][1]; }},
    {{"right_ft_fz", "N", "base", "right wrist F/T: external force on the hand, z"},
     [](const RobotSample& s) { return s.wrist_force_B[1][2]; }},
    {{"torso_yaw", "rad", "joint", "torso yaw encoder angle (torso_1_joint)"},
     [](const RobotSample& s) { return s.torso_yaw; }},
    {{"torso_pitch", "rad", "joint", "torso pitch encoder angle (torso_2_joint)"},
     [](const RobotSample& s) { return s.torso_pitch; }},
    {{"robot_com_x", "m", "world", "robot centre of mass, x"}, [](const RobotSample& s) { return s.com[0]; }},
    {{"robot_com_y", "m", "world", "robot centre of mass, y"}, [](const RobotSample& s) { return s.com[1]; }},
    {{"zmp_x", "m", "world", "measured ZMP from the ankle F/T, x (NaN: no foot in contact)"},
     [](const RobotSample& s) { return s.zmp[0]; }},
    {{"zmp_y", "m", "world", "measured ZMP from the ankle F/T, y (NaN: no foot in contact)"},
     [](const RobotSample& s) { return s.zmp[1]; }},
    {{"zmp_ref_x", "m", "world", "walking controller's ZMP reference, x"},
     [](const RobotSample& s) { return s.zmp_ref[0]; }},
    {{"zmp_ref_y", "m", "world", "walking controller's ZMP reference, y"},
     [](const RobotSample& s) { return s.zmp_ref[1]; }},
    {{"com_ref_x", "m", "world", "walking controller's COM reference, x"},
     [](const RobotSample& s) { return s.com_ref[0]; }},
    {{"com_ref_y", "m", "world", "walking controller's COM reference, y"},
     [](const RobotSample& s) { return s.com_ref[1]; }},
    {{"left_fz", "N", "-", "left ankle F/T normal force"}, [](const RobotSample& s) { return s.sole_fz[0]; }},
    {{"right_fz", "N", "-", "right ankle F/T normal force"}, [](const RobotSample& s) { return s.sole_fz[1]; }},
    {{"zmp_margin", "m", "world", "signed distance of the measured ZMP to the support polygon's edge (+ inside)"},
     [](const RobotSample& s) { return s.zmp_margin; }},
};

const Column<FollowerSample> kFollowerColumns[] = {
    {{"human_com_x", "m", "world", "follower's centre of mass, x"}, [](const FollowerSample& s) { return s.com[0]; }},
    {{"human_com_y", "m", "world", "follower's centre of mass, y"}, [](const FollowerSample& s) { return s.com[1]; }},
    {{"human_pelvis_z", "m", "world", "follower's pelvis origin height"},
     [](const FollowerSample& s) { return s.pelvis_z; }},
    {{"human_left_hand_x", "m", "world", "follower's left hand contact point, x"},
     [](const FollowerSample& s) { return s.hand_G[0][0]; }},
    {{"human_left_hand_y", "m", "world", "follower's left hand contact point, y"},
     [](const FollowerSample& s) { return s.hand_G[0][1]; }},
    {{"human_left_hand_z", "m", "world", "follower's left hand contact point, z"},
     [](const FollowerSample& s) { return s.hand_G[0][2]; }},
    {{"human_right_hand_x", "m", "world", "follower's right hand contact point, x"},
     [](const FollowerSample& s) { return s.hand_G[1][0]; }},
    {{"human_right_hand_y", "m", "world", "follower's right hand contact point, y"},
     [](const FollowerSample& s) { return s.hand_G[1][1]; }},
    {{"human_right_hand_z", "m", "world", "follower's right hand contact point, z"},
     [](const FollowerSample& s) { return s.hand_G[1][2]; }},
    {{"human_left_fx", "N", "world", "force of the robot on the follower's left hand, x"},
     [](const FollowerSample& s) { return s.hand_force_G[0][0]; }},
    {{"human_left_fy", "N", "world", "force of the robot on the follower's left hand, y"},
     [](const FollowerSample& s) { return s.hand_force_G[0][1]; }},
    {{"human_left_fz", "N", "world", "force of the robot on the follower's left hand, z"},
     [](const FollowerSample& s) { return s.hand_force_G[0][2]; }},
    {{"human_right_fx", "N", "world", "force of the robot on the follower's right hand, x"},
     [](const FollowerSample& s) { return s.hand_force_G[1][0]; }},
    {{"human_right_fy", "N", "world", "force of the robot on the follower's right hand, y"},
     [](const FollowerSample& s) { return s.hand_force_G[1][1]; }},
    {{"human_right_fz", "N", "world", "force of the robot on the follower's right hand, z"},
     [](const FollowerSample& s) { return s.hand_force_G[1][2]; }},
    {{"human_arm_effort_Nm", "N m", "-", "norm of the follower's shoulder and elbow torques above gravity compensation"},
     [](const FollowerSample& s) { return s.arm_effort_Nm; }},
    {{"feet_distance_m", "m", "world", "least horizontal distance between a follower sole and a robot sole (0: overlap)"},
     [](const FollowerSample& s) { return s.feet_distance_m; }},
    {{"human_com_ref_x", "m", "world", "follower balance controller's COM reference, x"},
     [](const FollowerSample& s) { return s.com_ref[0]; }},
    {{"human_com_ref_y", "m", "world", "follower balance controller's COM reference, y"},
     [](const FollowerSample& s) { return s.com_ref[1]; }},
    {{"human_zmp_x", "m", "world", "follower balance controller's commanded ZMP, x"},
     [](const FollowerSample& s) { return s.zmp[0]; }},
    {{"human_zmp_y", "m", "world", "follower balance controller's commanded ZMP, y"},
     [](const FollowerSample& s) { return s.zmp[1]; }},
    {{"human_dcm_x", "m", "world", "follower's measured divergent component of motion (capture point), x"},
     [](const FollowerSample& s) { return s.dcm[0]; }},
    {{"human_dcm_y", "m", "world", "follower's measured divergent component of motion (capture point), y"},
     [](const FollowerSample& s) { return s.dcm[1]; }},
    {{"human_dcm_ref_x", "m", "world", "follower's planned divergent component of motion, x"},
     [](const FollowerSample& s) { return s.dcm_ref[0]; }},
    {{"human_dcm_ref_y", "m", "world", "follower's planned divergent component of motion, y"},
     [](const FollowerSample& s) { return s.dcm_ref[1]; }},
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

std::vector<ColumnInfo> timeseriesColumnInfo(bool with_follower) {
  std::vector<ColumnInfo> out;
  for (const auto& c : kRobotColumns) out.push_back(c.info);
  if (with_follower)
    for (const auto& c : kFollowerColumns) out.push_back(c.info);
  return out;
}

std::string formatTimeseriesCsv(const std::vector<Sample>& samples, bool with_follower) {
  std::string out;
  bool first = true;
  for (const auto& c : kRobotColumns) out += (first ? "" : ",") + c.info.name, first = false;
  if (with_follower)
    for (const auto& c : kFollowerColumns) out += "," + c.info.name;
  out += "\n";
  for (const Sample& s : samples) {
    appendRow(out, kRobotColumns, s.robot, true);
    if (s.follower) appendRow(out, kFollowerColumns, *s.follower, false);
    out += "\n";
  }
  return out;
}

}  // namespace duet::experiments
