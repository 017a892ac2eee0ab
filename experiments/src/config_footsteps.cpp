// The footstep list of `duet walk --footsteps FILE`: a YAML sequence of {foot, dx, dy, dyaw}.
#include <yaml-cpp/yaml.h>

#include <cmath>

#include "duet/experiments/config.h"
#include "duet/input_error.h"

namespace duet::experiments {

std::vector<robot::StepCommand> readFootstepFile(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw InputError(path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw InputError(path + ": " + e.what());
  }
  if (!doc.IsSequence()) throw InputError(path + ": expected a list of steps");
  std::vector<robot::StepCommand> steps;
  for (std::size_t i = 0; i < doc.size(); ++i) {
    const YAML::Node& n = doc[i];
    const std::string where = path + ": step " + std::to_string(i + 1);
    if (!n.IsMap()) throw InputError(where + ": expected a map of foot, dx, dy, dyaw");
    robot::StepCommand c;
    // A number key: yaml-cpp reads ".nan" and ".inf" as doubles; a plan needs finite ones.
    auto number = [&](const YAML::Node& v, const std::string& key) {
      const double x = v.as<double>();
      if (!std::isfinite(x)) throw InputError(where + ": " + key + " is not a finite number");
      return x;
    };
    try {
      for (const auto& kv : n) {
        const std::string key = kv.first.as<std::string>();
        if (key == "foot") {
          const std::string foot = kv.second.as<std::string>();
          if (foot != "left" && foot != "right")
            throw InputError(where + ": foot '" + foot + "' is not left or right");
          c.foot = foot == "left" ? robot::Foot::Left : robot::Foot::Right;
        } else if (key == "dx") {
          c.dx = number(kv.second, key);
        } else if (key == "dy") {
          c.dy = number(kv.second, key);
        } else if (key == "dyaw") {
          c.dyaw = number(kv.second, key);
        } else {
          throw InputError(where + ": unknown key '" + key + "'");
        }
      }
    } catch (const YAML::Exception& e) {
      throw InputError(where + ": " + e.what());
    }
    steps.push_back(c);
  }
  return steps;
}

}  // namespace duet::experiments
