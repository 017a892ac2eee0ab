// A downstream program: loads the installed REEM-C model and checks its mass.
#include <cmath>
#include <iostream>

#include "duet/robot/robot.h"

int main() {
  const auto model = duet::robot::RobotModel::load(std::string(DUET_MODEL_DIR) + "/reemc.urdf");
  const auto summary = duet::robot::calcModelSummary(model);
  std::cout << "installed model: " << summary.total_mass_kg << " kg\n";
  return std::abs(summary.total_mass_kg - 76.0) < 1e-9 ? 0 : 1;
}
