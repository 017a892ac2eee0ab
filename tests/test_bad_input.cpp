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
#include "duet/experiments/sweep.h"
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

/// URDF text too big to keep as a file: nesting and attribute lengths no robot has, which a
/// recursive parser (TinyXML's elements, std::regex's matcher) would overflow the stack on.
TEST(BadInput, DeeplyNestedOrHugeXmlIsAnInputError) {
  TempDir dir;
  std::string deep = "<robot name=\"r\">";
  for (int i = 0; i < 200000; ++i) deep += "<a>";
  const std::string deep_path = (dir.path() / "deep.urdf").string();
  std::ofstream(deep_path) << deep;
  expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadFile(deep_path); }), {deep_path, "nests deeper than"});
  // Malformed (unclosed) with a 1 MB attribute: the message names the element left open.
  const std::string huge = "<robot name=\"r\">\n<link name=\"" + std::string(1 << 20, 'x') + "\" other=\"y\">";
  const std::string huge_path = (dir.path() / "huge.urdf").string();
  std::ofstream(huge_path) << huge;
  expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadFile(huge_path); }), {huge_path, "malformed XML"});
}

/// Fuzz findings kept in the harness's corpus (tests/fuzz/corpus/urdf/regression_*.urdf).
TEST(BadInput, FuzzFoundUrdfShapesAreInputErrors) {
  const std::string dir = std::string(DUET_TEST_DATA) + "/../fuzz/corpus/urdf/";
  for (const auto& [file, element] : {std::pair<std::string, std::string>{"regression_box_zero_side.urdf", "<visual> 0"},
                                      {"regression_cylinder_zero_length.urdf", "<collision> 0"}}) {
    const std::string path = dir + file;
    expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadFile(path); }), {path, "link 'base'", element, "size"});
  }
  const std::string percent = dir + "regression_percent_n.urdf";  // urdfdom's printf of "n%n"
  expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadFile(percent); }), {percent, "line 13", "'%'"});
  // Bytes that are not UTF-8, the last a lead byte: TinyXML stepped over it past the text's end
  // (ASan: heap-buffer-overflow in TiXmlBase::ReadName, fuzz_urdf 2026-12-24). The first byte
  // that is not UTF-8 is a 0xfd at offset 191, on line 5.
  const std::string lead = dir + "regression_utf8_lead_at_end.urdf";
  expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadFile(lead); }), {lead, "line 5", "not UTF-8", "byte 191"});
  // A finite mass of 1e105 kg: Simbody's shift of the inertia to the body origin and back
  // rounds it away and its own check threw SimTK::Exception (fuzz_urdf 2026-12-24).
  const std::string huge = dir + "regression_huge_mass.urdf";
  const UrdfModel huge_model = UrdfModel::loadFile(huge);
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter(system);
  expectOneLineNaming(inputErrorOf([&] { duet::multibody::buildMultibody(huge_model, matter); }),
                      {huge, "link 'link1'", "mass 1.11111e+105 kg"});
  // A lead byte as the last byte, one whose continuation is missing mid-text, and one that is
  // not a lead at all.
  expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadString("<robot name=\"r\">\xdf", "end.urdf"); }),
                      {"end.urdf", "line 1", "not UTF-8", "byte 16"});
  for (const std::string& text : {std::string("<robot name=\"r\">\n<link name=\"a\xc3\"/>\n</robot>"),
                                  std::string("<robot name=\"r\">\n\n<link name=\"\xff\"/></robot>")})
    expectOneLineNaming(inputErrorOf([&] { UrdfModel::loadString(text, "mem.urdf"); }),
                        {"mem.urdf", text.find('\xff') == std::string::npos ? "line 2" : "line 3", "not UTF-8"});
}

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

// ---- text readers: the footstep list, the configuration file, the grid and shard specs, and
// the files a sweep reads back (sweep.json, a point's metrics.json). Each kind is one row
// (docs/reliability.md counts them); the fuzz harnesses (tests/fuzz/) run the same readers.

struct BadText {
  std::string test_name;
  std::string text;                  ///< the file's content, or the spec
  std::vector<std::string> needles;  ///< what the message must name besides the file
};

void PrintTo(const BadText& b, std::ostream* os) { *os << b.test_name; }

/// `text` written to a file in `dir`; its path.
std::string writeText(const TempDir& dir, const std::string& name, const std::string& text) {
  const std::string path = (dir.path() / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

class BadFootstepFile : public testing::TestWithParam<BadText> {};

TEST_P(BadFootstepFile, ReaderThrowsOneLineInputError) {
  TempDir dir;
  const std::string path = writeText(dir, "steps.yaml", GetParam().text);
  std::vector<std::string> needles = GetParam().needles;
  needles.push_back(path);
  expectOneLineNaming(inputErrorOf([&] { duet::experiments::readFootstepFile(path); }), needles);
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, BadFootstepFile,
    testing::Values(BadText{"NotAList", "foot: left\n", {"expected a list of steps"}},
                    BadText{"StepNotAMap", "- {foot: left}\n- [1, 2]\n", {"step 2", "expected a map"}},
                    BadText{"StepIsAWord", "- left\n", {"step 1", "expected a map"}},
                    BadText{"NanDx", "- {foot: left, dx: .nan}\n", {"step 1", "dx", "not a finite number"}},
                    BadText{"InfiniteDyaw", "- {foot: right, dyaw: -.inf}\n", {"step 1", "dyaw", "finite"}},
                    BadText{"WordForDy", "- {dy: far}\n", {"step 1"}},
                    BadText{"UnknownKey", "- {foot: left, dz: 0.1}\n", {"step 1", "unknown key 'dz'"}},
                    BadText{"UnknownFoot", "- {foot: middle}\n", {"step 1", "foot 'middle'"}},
                    BadText{"ListAsKey", "- {[a]: 1}\n", {"step 1"}},
                    BadText{"UnclosedFlowMap", "- {foot: left\n", {"steps.yaml"}}),
    [](const testing::TestParamInfo<BadText>& info) { return info.param.test_name; });

TEST(BadInput, WalkFootstepFileWithNanIsRejectedBeforeAnySimulation) {
  TempDir dir;
  const std::string path = writeText(dir, "steps.yaml", "- {foot: left, dx: .nan}\n");
  const std::string out = (dir.path() / "walk").string();
  expectCliRejects(runCli({"walk", "--footsteps", path, "--out", out}), {path, "step 1", "dx"});
  EXPECT_FALSE(fs::exists(out));
}

class BadConfigFile : public testing::TestWithParam<BadText> {};

TEST_P(BadConfigFile, ReaderThrowsOneLineInputError) {
  TempDir dir;
  const std::string path = writeText(dir, "config.yaml", GetParam().text);
  std::vector<std::string> needles = GetParam().needles;
  needles.push_back(path);
  expectOneLineNaming(inputErrorOf([&] { duet::experiments::buildTrialParams("HW", path, {}); }), needles);
}

/// YAML whose aliases repeat a map 10^7 times (7 levels of 10): flattened, it would hang.
std::string aliasBomb() {
  std::string y = "a0: &a0 {x: 1}\n";
  for (int level = 1; level <= 7; ++level) {
    y += "a" + std::to_string(level) + ": &a" + std::to_string(level) + " {";
    for (int k = 0; k < 10; ++k) y += (k ? ", " : "") + std::string("k") + std::to_string(k) + ": *a" + std::to_string(level - 1);
    y += "}\n";
  }
  return y;
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, BadConfigFile,
    testing::Values(BadText{"NotAMap", "- 1\n- 2\n", {"expected a map"}},
                    BadText{"ListValue", "signal: {f_d: [1, 2]}\n", {"signal.f_d", "expected a value or a map"}},
                    BadText{"ListAsKey", "? [signal, f_d]\n: 2\n", {"key is not a word"}},
                    BadText{"UnknownKey", "signal: {no_such_key: 1}\n", {"signal.no_such_key"}},
                    BadText{"WordForNumber", "signal.f_d: strong\n", {"signal.f_d", "'strong'"}},
                    BadText{"InfiniteNumber", "signal.f_d: .inf\n", {"signal.f_d", "'.inf'"}},
                    BadText{"OutOfRange", "sim.substeps: 1000\n", {"sim.substeps"}},
                    BadText{"NotAnInteger", "sim.substeps: 2.5\n", {"sim.substeps", "integer"}},
                    BadText{"UnclosedFlowMap", "signal: {f_d: 2\n", {"config.yaml"}},
                    BadText{"AliasBomb", aliasBomb(), {"more than 10000 settings"}}),
    [](const testing::TestParamInfo<BadText>& info) { return info.param.test_name; });

class BadGridSpec : public testing::TestWithParam<BadText> {};

TEST_P(BadGridSpec, ParserThrowsOneLineInputError) {
  expectOneLineNaming(inputErrorOf([&] { duet::experiments::parseGridAxis(GetParam().text); }), GetParam().needles);
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, BadGridSpec,
    testing::Values(BadText{"NoEquals", "signal.f_d", {"--grid", "KEY=LO:HI:N"}},
                    BadText{"NoKey", "=0:1:2", {"--grid", "KEY=LO:HI:N"}},
                    BadText{"TwoParts", "signal.f_d=0:1", {"--grid", "KEY=LO:HI:N"}},
                    BadText{"NanBound", "signal.f_d=nan:1:2", {"signal.f_d LO", "finite"}},
                    BadText{"WordBound", "signal.f_d=0:high:2", {"signal.f_d HI", "'high'"}},
                    BadText{"ZeroPoints", "signal.f_d=0:1:0", {"N must be an integer"}},
                    BadText{"FractionalPoints", "signal.f_d=0:1:2.5", {"N must be an integer"}},
                    BadText{"HugePointCount", "signal.f_d=0:1:1e300", {"N must be an integer in [1, 10000]"}}),
    [](const testing::TestParamInfo<BadText>& info) { return info.param.test_name; });

class BadShardSpec : public testing::TestWithParam<BadText> {};

TEST_P(BadShardSpec, ParserThrowsOneLineInputError) {
  expectOneLineNaming(inputErrorOf([&] { duet::experiments::parseShard(GetParam().text); }), GetParam().needles);
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, BadShardSpec,
    testing::Values(BadText{"NoSlash", "1", {"--shard", "I/N"}},
                    BadText{"IndexNotBelowCount", "2/2", {"--shard", "0 <= I < N"}},
                    BadText{"NegativeIndex", "-1/2", {"--shard", "0 <= I < N"}},
                    BadText{"FractionalIndex", "0.5/2", {"--shard", "integers"}},
                    BadText{"ZeroCount", "0/0", {"--shard"}},
                    BadText{"WordCount", "0/all", {"--shard N", "'all'"}},
                    // int(1e301) was undefined behaviour (UBSan: float-cast-overflow)
                    BadText{"CountBeyondInt", "1e300/1e301", {"--shard", "N <= 100000"}}),
    [](const testing::TestParamInfo<BadText>& info) { return info.param.test_name; });

class BadPointMetrics : public testing::TestWithParam<BadText> {};

TEST_P(BadPointMetrics, ReaderThrowsOneLineInputError) {
  TempDir dir;
  const std::string path = writeText(dir, "metrics.json", GetParam().text);
  std::vector<std::string> needles = GetParam().needles;
  needles.push_back(path);
  expectOneLineNaming(inputErrorOf([&] { duet::experiments::readPointMetrics(path); }), needles);
}

/// {"metrics": {"a": {"a": ... 1 ...}}} nested `depth` maps deep.
std::string deeplyNested(int depth) {
  std::string j = "{\"metrics\": ";
  for (int i = 0; i < depth; ++i) j += "{\"a\":";
  j += "1";
  j += std::string(std::size_t(depth), '}');
  return j + "}";
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, BadPointMetrics,
    testing::Values(BadText{"Empty", "", {"not a point's metrics.json"}},
                    BadText{"Truncated", "{\"metrics\": {\"peak_force_N\": 1", {"not a point's metrics.json"}},
                    BadText{"TopLevelArray", "[1, 2]", {"no \"metrics\" map"}},
                    BadText{"NoMetrics", "{\"point\": 3}", {"no \"metrics\" map"}},
                    BadText{"MetricsNotAMap", "{\"metrics\": 5}", {"no \"metrics\" map"}},
                    BadText{"MetricIsAnArray", "{\"metrics\": {\"hand\": [1, 2]}}", {"'hand' is an array"}},
                    BadText{"NestedTooDeep", deeplyNested(100000), {"nests too deep"}}),
    [](const testing::TestParamInfo<BadText>& info) { return info.param.test_name; });

TEST(BadInput, SweepDefinitionThatIsNotJsonIsNamed) {
  TempDir dir;
  for (const std::string text : {"", "{\"signals\": ", "\xff\xfe"}) {
    const std::string path = writeText(dir, "sweep.json", text);
    expectOneLineNaming(inputErrorOf([&] { duet::experiments::readSweepDefinition(path); }),
                        {path, "not a sweep definition"});
  }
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
