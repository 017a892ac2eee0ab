#pragma once
// The robot-model options (--urdf, --mass-model) of the commands that load REEM-C.

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

#include "duet/robot/robot.h"

namespace duet::cli {

struct ModelOptions {
  std::string urdf = robot::defaultRobotUrdf();
  std::string mass_model = "paper";
};

inline void addModelOptions(CLI::App* cmd, ModelOptions& o) {
  cmd->add_option("--urdf", o.urdf, "robot URDF file")->capture_default_str();
  cmd->add_option("--mass-model", o.mass_model, "paper: the study's 76 kg; urdf: the description's 68.63 kg")
      ->capture_default_str();
}

/// @throws duet::InputError naming the file or the mass model.
inline std::shared_ptr<const robot::RobotModel> loadModel(const ModelOptions& o) {
  return robot::RobotModel::load(o.urdf, robot::parseMassModel(o.mass_model));
}

}  // namespace duet::cli
