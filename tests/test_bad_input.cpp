// Bad input is rejected with a duet::InputError whose message is one line naming the file and
// the offending element, and the CLI turns it into exit status 2 with that one line on stderr
// (nothing on stdout). Also: `duet model --json` on the real model prints valid JSON.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "duet/experiments/config.h"
#include "duet/input_error.h"
#include "duet/multibody/builder.h"
#include "duet/robot/robot.h"
#include "duet/multibody/urdf_model.h"

#include "support/duet_test_support.h"

namespace {

namespace fs = std::filesystem;
using duet::robot::RobotModel;
using duet::multibody::UrdfModel;

std::string badFile(const std::string& name) { return std::string(DUET_TEST_DATA) + "/bad/" + name; }

using duet::test::CliRun;
using duet::test::readText;
using duet::test::TempDir;

CliRun runCli(std::initializer_list<std::string> args) { return duet::test::runCli(std::vector<std::string>(args)); }

/// One line (no line break) containing every needle.
void expectOneLineNaming(const std::string& message, const std::vector<std::string>& needles) {
  EXPECT_EQ(message.find_first_of("\r\n"), std::string::npos) << "not one line: " << message;
  for (const auto& n : needles)
    EXPECT_NE(message.find(n), std::string::npos) << "'" << n << "' missing from: " << message;
}

/// Exit status 2, empty stdout, exactly one "duet: ..." line on stderr containing the needles.
void expectCliRejects(const CliRun& run, const std::vector<std::string>& needles) {
  EXPECT_EQ(run.code, 2) << run.err;
  EXPECT_EQ(run.out, "");
  ASSERT_FALSE(run.err.empty());
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_EQ(run.err.back(), '\n') << run.err;
  EXPECT_EQ(run.err.rfind("duet: ", 0), 0u) << run.err;
  const std::string line = run.err.substr(0, run.err.find('\n'));
  for (const auto& n : needles)
    EXPECT_NE(line.find(n), std::string::npos) << "'" << n << "' missing from: " << line;
}

template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const duet::InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a duet::InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no exception";
  return "";
}

// ---- files the URDF loader rejects -------------------------------------------------------

struct BadUrdf {
  std::string test_name;
  std::string file;                  ///< in tests/data/bad, or a path that does not exist
  std::vector<std::string> elements;  ///< what the message must name besides the file
};

void PrintTo(const BadUrdf& b, std::ostream* os) { *os << b.file; }

class BadUrdfFile : public testing::TestWithParam<BadUrdf> {};

TEST_P(BadUrdfFile, LoaderThrowsOneLineInputError) {
  const std::string path = badFile(GetParam().file);
  std::vector<std::string> needles = GetParam().elements;
  needles.push_back(path);
  expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadFile(path); }), needles);
  expectOneLineNaming(inputErrorOf([&] { RobotModel::load(path); }), needles);
}

TEST_P(BadUrdfFile, CliExitsTwoWithOneLine) {
  const std::string path = badFile(GetParam().file);
  std::vector<std::string> needles = GetParam().elements;
  needles.push_back(path);
  expectCliRejects(runCli({"model", "--urdf", path, "--json"}), needles);
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, BadUrdfFile,
    testing::Values(
        BadUrdf{"MissingFile", "no_such_file.urdf", {"cannot open"}},
        BadUrdf{"MalformedXml", "malformed.urdf", {"malformed XML", "link 'upper_link'", "line 7"}},
        BadUrdf{"LinkChildOfTwoJoints", "loop.urdf",
                {"loop", "tip_link", "tip_from_left_joint", "tip_from_base_joint"}},
        BadUrdf{"CycleBesideTheRoot", "cycle.urdf", {"loop", "ring_a_link", "ring_ba_joint"}},
        BadUrdf{"CycleWithoutRoot", "cycle_no_root.urdf",
                {"loop", "root", "ring_a_link", "ring_ca_joint"}},
        BadUrdf{"NegativeMass", "negative_mass.urdf", {"upper_link", "mass", "negative"}},
        BadUrdf{"NanInJointOrigin", "nan_joint_origin.urdf", {"shoulder_joint", "origin", "nan"}},
        BadUrdf{"NanInInertialOrigin", "nan_inertial_origin.urdf",
                {"upper_link", "inertial", "NaN"}},
        BadUrdf{"TriangleInequality", "triangle_inequality.urdf",
                {"upper_link", "triangle inequality"}},
        BadUrdf{"FloatingJoint", "floating.urdf", {"shoulder_joint", "floating"}}),
    [](const testing::TestParamInfo<BadUrdf>& info) { return info.param.test_name; });

// ---- files the loader accepts but the builder or the REEM-C check rejects ----------------

/// tests/data/bad/no_inertial.urdf: upper_link moves (revolute) and has no <inertial>.
TEST(BadInput, MovingLinkWithoutInertialRejectedByBuilder) {
  const std::string path = badFile("no_inertial.urdf");
  const UrdfModel model = UrdfModel::loadFile(path);
  ASSERT_FALSE(model.link("upper_link").has_inertial);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  expectOneLineNaming(inputErrorOf([&] { duet::multibody::buildMultibody(model, matter); }),
                      {path, "upper_link", "no mass"});
}

/// REEM-C with leg_left_5_link's <inertial> removed (leg_left_5_link moves and has no fixed children).
std::string reemcWithoutHeadInertial() {
  std::string xml = readText(duet::robot::defaultRobotUrdf());
  const std::size_t link = xml.find("<link name=\"leg_left_5_link\">");
  const std::size_t end = xml.find("</link>", link);
  const std::size_t begin = xml.find("<inertial>", link);
  const std::size_t stop = xml.find("</inertial>", begin);
  if (link == std::string::npos || begin > end || stop > end) return "";
  return xml.erase(begin, stop + std::string("</inertial>").size() - begin);
}

TEST(BadInput, ReemcMovingLinkWithoutInertial) {
  const std::string xml = reemcWithoutHeadInertial();
  ASSERT_FALSE(xml.empty()) << "leg_left_5_link's <inertial> not found in the model";
  TempDir dir;
  const std::string path = (dir.path() / "reemc_no_head_inertial.urdf").string();
  std::ofstream(path) << xml;

  const auto model = RobotModel::load(path);  // the loader and the REEM-C check accept it
  ASSERT_FALSE(model->urdf().link("leg_left_5_link").has_inertial);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  expectOneLineNaming(inputErrorOf([&] {
                        duet::multibody::buildMultibody(model->urdf(), matter, model->buildOptions());
                      }),
                      {path, "leg_left_5_link", "no mass"});
  expectCliRejects(runCli({"model", "--urdf", path, "--json"}), {path, "leg_left_5_link", "no mass"});
}

/// A valid URDF that is not REEM-C: UrdfModel accepts it, RobotModel names the missing link.
TEST(BadInput, NotReemc) {
  const std::string path = badFile("not_reemc.urdf");
  EXPECT_NO_THROW(UrdfModel::loadFile(path));
  const std::vector<std::string> needles = {path, "not a REEM-C model", "link 'imu_link'"};
  expectOneLineNaming(inputErrorOf([&] { RobotModel::load(path); }), needles);
  expectCliRejects(runCli({"model", "--urdf", path, "--json"}), needles);
}

// ---- bad options -------------------------------------------------------------------------

TEST(BadInput, UnknownMassModel) {
  expectOneLineNaming(inputErrorOf([] { duet::robot::parseMassModel("bogus"); }),
                      {"--mass-model", "bogus"});
  expectCliRejects(runCli({"model", "--mass-model", "bogus", "--json"}), {"--mass-model", "bogus"});
}

TEST(BadInput, UnknownCliOption) {
  expectCliRejects(runCli({"model", "--no-such-option", "--json"}), {"--no-such-option"});
}

// ---- the strict command line: given values are checked, unknown commands named ----------

TEST(BadInput, NonPositiveDurationAndNegativeSeedAreRejected) {
  TempDir dir;
  const std::string out = (dir.path() / "run").string();
  // Each exits before any simulation, naming the option; -1 used to mean "unset" internally.
  expectCliRejects(runCli({"trial", "--signals", "HW", "--duration", "-3", "--out", out}), {"--duration", "-3"});
  expectCliRejects(runCli({"trial", "--signals", "HW", "--duration", "0", "--out", out}), {"--duration", "0"});
  expectCliRejects(runCli({"trial", "--signals", "HW", "--seed", "-5", "--out", out}), {"--seed", "-5"});
  expectCliRejects(runCli({"render", "--signals", "HW", "--duration", "-3", "--out", out}), {"--duration", "-3"});
  expectCliRejects(runCli({"render", "--signals", "HW", "--seed", "-5", "--out", out}), {"--seed", "-5"});
  expectCliRejects(runCli({"walk", "--duration", "-1", "--out", out}), {"--duration", "-1"});
  expectCliRejects(runCli({"stand", "--duration", "0"}), {"--duration", "0"});
  EXPECT_FALSE(fs::exists(out)) << "a rejected command wrote its output folder";
}

TEST(BadInput, VersionPrintsTheVersionAndCommit) {
  const CliRun run = runCli({"--version"});
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  // cli/CMakeLists.txt: PROJECT_VERSION and `git describe --always --dirty`, or "unknown".
  EXPECT_TRUE(std::regex_match(run.out, std::regex("duet [0-9]+\\.[0-9]+\\.[0-9]+ \\(commit [^ ()]+\\)\n")))
      << run.out;
}

TEST(BadInput, UnknownCommandIsNamedWithTheCommands) {
  expectCliRejects(runCli({"frobnicate"}), {"unknown command 'frobnicate'", "trial", "render", "config"});
  expectCliRejects(runCli({}), {"command is required", "trial", "config"});
}

TEST(BadInput, RenamedConfigurationKeyNamesTheNewOne) {
  TempDir dir;
  expectCliRejects(runCli({"trial", "--signals", "HW", "--set", "hands.normal_stiffness_N_per_m=1e4", "--out",
                           (dir.path() / "run").string()}),
                   {"hands.normal_stiffness_N_per_m", "hands.stiffness_N_per_m"});
}

// ---- duet config --------------------------------------------------------------------------

TEST(ConfigCli, JsonListsEveryKeyWithItsFields) {
  const CliRun run = runCli({"config", "--json"});
  ASSERT_EQ(run.code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const auto names = duet::experiments::configKeyNames();
  ASSERT_EQ(j.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& k = j.at(i);
    EXPECT_EQ(k.at("key"), names[i]);
    for (const char* field : {"default", "unit", "meaning"})
      EXPECT_FALSE(k.at(field).get<std::string>().empty()) << names[i] << " " << field;
    EXPECT_NE(k.contains("range"), k.contains("choices")) << names[i];  // one or the other
  }
}

TEST(ConfigCli, YamlTemplateReproducesTheDefaults) {
  // duet config --yaml > f; what duet trial --config f would build equals the defaults.
  TempDir dir;
  const std::string path = (dir.path() / "defaults.yaml").string();
  const CliRun run = runCli({"config", "--yaml"});
  ASSERT_EQ(run.code, 0) << run.err;
  std::ofstream(path) << run.out;
  using duet::experiments::buildTrialParams;
  using duet::experiments::resolvedConfig;
  EXPECT_EQ(resolvedConfig(buildTrialParams("HW", path, {})), resolvedConfig(buildTrialParams("HW", "", {})));
}

TEST(ConfigCli, MarkdownIsDocsConfigurationMd) {
  const CliRun run = runCli({"config", "--markdown"});
  ASSERT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.out, readText(std::string(DUET_TEST_DATA) + "/../../docs/configuration.md"));
  expectCliRejects(runCli({"config", "--json", "--yaml"}), {"--json", "--yaml"});
}

// ---- the good model, for contrast --------------------------------------------------------

double cliTotalMass(std::initializer_list<std::string> args) {
  const CliRun run = runCli(args);
  EXPECT_EQ(run.code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(run.out);
  } catch (const nlohmann::json::parse_error& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << run.out;
    return 0;
  }
  EXPECT_EQ(j.at("joints").size(), 30u);
  return j.at("total_mass_kg").get<double>();
}

TEST(BadInput, GoodModelPrintsJson) {
  EXPECT_NEAR(cliTotalMass({"model", "--json"}), 76.0, 1e-9);
  EXPECT_NEAR(cliTotalMass({"model", "--mass-model", "urdf", "--json"}), 68.62625, 1e-9);
  EXPECT_NEAR(cliTotalMass({"model", "--urdf", duet::robot::defaultRobotUrdf(), "--json"}), 76.0,
              1e-9);
}

// ---- the --out rule (docs/outputs.md): one line naming the folder and --force ----------------

TEST(BadInput, NonEmptyOutWithoutForceIsRefusedByEveryFolderCommand) {
  duet::test::TempDir dir("bad_out");
  std::ofstream(dir.path() / "kept.txt") << "an earlier run";
  const std::string out = dir.path().string();
  expectCliRejects(runCli({"trial", "--signals", "HW", "--out", out}), {"--out", out, "--force"});
  expectCliRejects(runCli({"walk", "--out", out}), {"--out", out, "--force"});
  expectCliRejects(runCli({"render", "--signals", "HW", "--out", out}), {"--out", out, "--force"});
  expectCliRejects(runCli({"plot", out, "--force"}), {"--force", "--out"});
  EXPECT_EQ(readText(dir.path() / "kept.txt"), "an earlier run");
}

}  // namespace
