// A trial folder's files (docs/outputs.md) as the built `duet` writes them: the same files in
// every folder, columns.json covering every column, steps.csv agreeing with events.csv, the
// resolved config.yaml reproducing the trial, provenance, the --out rule and --quiet.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>

#include "duet/experiments/provenance.h"
#include "duet/robot/robot.h"

#include "support/duet_test_support.h"
#include "support/summary_test_support.h"

namespace {

namespace fs = std::filesystem;
using duet::test::readText;
using duet::test::runCli;
using nlohmann::json;

/// The rows of a CSV file without quoted commas (the tables here quote only speech text,
/// which these tests do not split), first row the header.
std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(readText(path));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::string cell;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') quoted = !quoted;
      else if (c == ',' && !quoted) row.push_back(cell), cell.clear();
      else cell += c;
    }
    row.push_back(cell);
    rows.push_back(row);
  }
  return rows;
}

/// A table as maps from column name to field, one per row.
std::vector<std::map<std::string, std::string>> readTable(const fs::path& path) {
  const auto rows = readCsv(path);
  std::vector<std::map<std::string, std::string>> out;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    std::map<std::string, std::string> m;
    for (std::size_t c = 0; c < rows[0].size() && c < rows[i].size(); ++c) m[rows[0][c]] = rows[i][c];
    out.push_back(m);
  }
  return out;
}

std::set<std::string> filesIn(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.insert(e.path().filename().string());
  return names;
}

const std::set<std::string> kTrialFiles = {"summary.json", "config.yaml", "timeseries.csv", "columns.json",
                                           "events.csv",   "steps.csv",   "metrics.json"};

/// Runs duet with `args` and expects exit 0.
void runOk(const std::vector<std::string>& args) {
  const auto r = runCli(args);
  ASSERT_EQ(r.code, 0) << r.err;
}

/// A coupled HW+SC trial of 6 s of stepping (several steps, with speech and cues), written once
/// per test process into a folder that lives as long as the process.
const fs::path& coupledTrial() {
  static const duet::test::TempDir dir("outputs_coupled");
  static bool done = false;
  if (!done) {
    runOk({"trial", "--signals", "HW+SC", "--duration", "6", "--seed", "2", "--out", (dir.path() / "t").string()});
    done = true;
  }
  return dir.path();
}

TEST(TrialFolder, EveryFolderHasTheSameFiles) {
  duet::test::TempDir dir("outputs_files");
  runOk({"trial", "--signals", "HD", "--partner", "none", "--duration", "2", "--out", (dir.path() / "alone").string()});
  runOk({"walk", "--duration", "2", "--out", (dir.path() / "walk").string()});
  EXPECT_EQ(filesIn(coupledTrial() / "t"), kTrialFiles);
  EXPECT_EQ(filesIn(dir.path() / "alone"), kTrialFiles);
  EXPECT_EQ(filesIn(dir.path() / "walk"), kTrialFiles);
  // And no temporary sibling stays beside them.
  EXPECT_EQ(filesIn(dir.path()), (std::set<std::string>{"alone", "walk"}));
}

/// Every column of `file`'s header has exactly one entry in columns.json, in file order, each
/// with a unit, a frame and a meaning.
void expectColumnsCovered(const fs::path& dir, const std::string& file) {
  const json columns = json::parse(readText(dir / "columns.json"));
  const json& list = columns.at("files").at(file);
  const auto header = readCsv(dir / file).at(0);
  ASSERT_EQ(list.size(), header.size()) << file;
  for (std::size_t i = 0; i < header.size(); ++i) {
    EXPECT_EQ(list[i].at("name"), header[i]) << file;
    for (const char* k : {"unit", "frame", "meaning"})
      EXPECT_FALSE(list[i].at(k).get<std::string>().empty()) << file << " " << header[i] << " " << k;
  }
}

TEST(TrialFolder, ColumnsJsonCoversEveryColumnWithAndWithoutTheFollower) {
  duet::test::TempDir dir("outputs_columns");
  runOk({"trial", "--signals", "TR", "--partner", "none", "--duration", "1", "--out", (dir.path() / "alone").string()});
  for (const fs::path& d : {coupledTrial() / "t", dir.path() / "alone"})
    for (const char* file : {"timeseries.csv", "events.csv", "steps.csv"}) expectColumnsCovered(d, file);
  // The follower's columns are there only with the follower.
  const auto with = readCsv(coupledTrial() / "t" / "timeseries.csv").at(0);
  const auto alone = readCsv(dir.path() / "alone" / "timeseries.csv").at(0);
  EXPECT_GT(with.size(), alone.size());
}

/// The events of `kind` by `actor` in events.csv.
std::vector<std::map<std::string, std::string>> eventsOf(const std::vector<std::map<std::string, std::string>>& ev,
                                                         const std::string& actor, const std::string& kind) {
  std::vector<std::map<std::string, std::string>> out;
  for (const auto& e : ev)
    if (e.at("actor") == actor && e.at("kind") == kind) out.push_back(e);
  return out;
}

bool hasEvent(const std::vector<std::map<std::string, std::string>>& ev, const std::string& actor,
              const std::string& kind, const std::string& t,
              const std::map<std::string, std::string>& fields = {}) {
  for (const auto& e : eventsOf(ev, actor, kind)) {
    if (e.at("t") != t) continue;
    bool all = true;
    for (const auto& [k, v] : fields) all = all && e.at(k) == v;
    if (all) return true;
  }
  return false;
}

TEST(TrialFolder, StepsAgreeWithEventsAndTheSummary) {
  const fs::path d = coupledTrial() / "t";
  const auto steps = readTable(d / "steps.csv");
  const auto events = readTable(d / "events.csv");
  const json summary = json::parse(readText(d / "summary.json"));
  ASSERT_GE(steps.size(), 3u);
  int missed = 0, answered = 0;
  double lag_sum = 0;
  for (const auto& s : steps) {
    const std::string& step = s.at("step");
    // The robot's side: each time is an event of that step (and foot) in events.csv.
    EXPECT_TRUE(hasEvent(events, "robot", "cue", s.at("cue_onset_t"), {{"step", step}, {"box_step", s.at("box_step")}}))
        << "step " << step;
    EXPECT_TRUE(hasEvent(events, "robot", "speech", s.at("speech_onset_t"))) << "step " << step;
    EXPECT_TRUE(hasEvent(events, "robot", "liftoff", s.at("liftoff_t"), {{"step", step}, {"foot", s.at("foot")}}))
        << "step " << step;
    if (!s.at("landing_t").empty()) {
      EXPECT_TRUE(hasEvent(events, "robot", "landing", s.at("landing_t"), {{"foot", s.at("foot")}})) << "step " << step;
    }
    // The speech follows the cue (sequential timing), and the foot lifts off after both.
    EXPECT_LT(std::stod(s.at("cue_onset_t")), std::stod(s.at("speech_onset_t")));
    EXPECT_LT(std::stod(s.at("speech_onset_t")), std::stod(s.at("liftoff_t")));
    if (s.at("outcome") == "missed") {
      ++missed;
      EXPECT_EQ(s.at("follower_decision_t"), "");
      continue;
    }
    // The follower's side: its decision (with that step's percept times), lift-off and landing.
    EXPECT_TRUE(hasEvent(events, "human", "decision", s.at("follower_decision_t"),
                         {{"first_percept_t", s.at("follower_first_percept_t")}, {"go_t", s.at("follower_go_t")}}))
        << "step " << step;
    EXPECT_TRUE(hasEvent(events, "human", "liftoff", s.at("follower_liftoff_t"))) << "step " << step;
    if (!s.at("follower_landing_t").empty()) {
      EXPECT_TRUE(hasEvent(events, "human", "landing", s.at("follower_landing_t"))) << "step " << step;
    }
    EXPECT_EQ(s.at("outcome"), s.at("follower_box_step") == s.at("box_step") ? "right" : "wrong") << "step " << step;
    // lag = follower lift-off - planned lift-off, to the files' 9 significant digits.
    const double lag = std::stod(s.at("lag_s"));
    EXPECT_NEAR(lag, std::stod(s.at("follower_liftoff_t")) - std::stod(s.at("planned_liftoff_t")), 1e-8);
    lag_sum += lag;
    ++answered;
  }
  // The summary's figures are the same matching's: its missed count and mean lag.
  EXPECT_EQ(missed, summary.at("follower_missed_steps").get<int>());
  ASSERT_GT(answered, 0);
  EXPECT_NEAR(lag_sum / answered, summary.at("follower_mean_lag_s").get<double>(), 1e-8);
}

TEST(TrialFolder, ConfigYamlReproducesTheTrialByteForByte) {
  duet::test::TempDir dir("outputs_config");
  const fs::path a = coupledTrial() / "t", b = dir.path() / "again";
  // No --duration or --seed: config.yaml carries them (6 s, seed 2).
  runOk({"trial", "--signals", "HW+SC", "--config", (a / "config.yaml").string(), "--out", b.string()});
  for (const char* f : {"config.yaml", "timeseries.csv", "columns.json", "events.csv", "steps.csv", "metrics.json"})
    EXPECT_TRUE(readText(a / f) == readText(b / f)) << f << " differs";
  // summary.json differs only where it records the invocation and the wall time.
  EXPECT_EQ(duet::test::summaryWithoutInvocation(a), duet::test::summaryWithoutInvocation(b));
}

TEST(TrialFolder, SummaryRecordsProvenanceAndIntegers) {
  const json s = json::parse(readText(coupledTrial() / "t" / "summary.json"));
  EXPECT_TRUE(s.at("schema_version").is_number_integer());
  const json& p = s.at("provenance");
  EXPECT_FALSE(p.at("duet_version").get<std::string>().empty());
  EXPECT_EQ(p.at("simbody_version").get<std::string>().rfind("3.", 0), 0u) << p;
  EXPECT_EQ(p.at("command_line").at(1), "trial");
  const std::string model = p.at("model").at("file");
  EXPECT_TRUE(fs::equivalent(model, duet::robot::defaultRobotUrdf()));
  // Against coreutils' sha256sum, an implementation of its own.
  duet::test::TempDir dir("outputs_sha");
  const std::string cmd = "sha256sum " + duet::test::shellQuote(model) + " > " + (dir.path() / "sum").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(readText(dir.path() / "sum").substr(0, 64), p.at("model").at("sha256").get<std::string>());
  // Whole numbers are JSON integers: counts, the seed and integer keys of the configuration.
  for (const char* k : {"robot_steps", "seed", "follower_steps", "follower_missed_steps"})
    EXPECT_TRUE(s.at(k).is_number_integer()) << k;
  EXPECT_TRUE(s.at("config").at("trial.seed").is_number_integer());
  EXPECT_EQ(s.at("config").at("trial.seed"), 2);
}

TEST(TrialFolder, Sha256OfTheStandardVector) {
  // FIPS 180-2, appendix B.1: SHA-256("abc").
  duet::test::TempDir dir("outputs_abc");
  { std::ofstream(dir.path() / "abc") << "abc"; }
  EXPECT_EQ(duet::experiments::calcFileSha256(dir.path() / "abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST(TrialFolder, DocsOutputsMdDefinesEveryColumnAndKey) {
  const std::string doc = readText(std::string(DUET_TEST_DATA) + "/../../docs/outputs.md");
  ASSERT_FALSE(doc.empty());
  const json columns = json::parse(readText(coupledTrial() / "t" / "columns.json"));
  for (const auto& [file, list] : columns.at("files").items())
    for (const json& c : list) EXPECT_NE(doc.find("`" + c.at("name").get<std::string>() + "`"), std::string::npos) << file << " " << c;
  // summary.json's keys and provenance's, each named in a table row.
  const json s = json::parse(readText(coupledTrial() / "t" / "summary.json"));
  for (const auto& [key, value] : s.items()) EXPECT_NE(doc.find("`" + key), std::string::npos) << key;
  for (const auto& [key, value] : s.at("provenance").items()) EXPECT_NE(doc.find("`" + key), std::string::npos) << key;
}

TEST(OutRule, NonEmptyFolderNeedsForceWhichLeavesNoStaleFile) {
  duet::test::TempDir dir("outputs_force");
  const fs::path out = dir.path() / "t";
  fs::create_directories(out);  // an empty folder is taken as it is
  runOk({"walk", "--duration", "1", "--out", out.string()});
  { std::ofstream(out / "old_figure.png") << "stale"; }
  const auto refused = runCli({"trial", "--signals", "NS", "--partner", "none", "--duration", "1", "--out", out.string()});
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(std::count(refused.err.begin(), refused.err.end(), '\n'), 1) << refused.err;
  EXPECT_NE(refused.err.find(out.string()), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("--force"), std::string::npos) << refused.err;
  EXPECT_TRUE(fs::exists(out / "old_figure.png"));
  runOk({"trial", "--signals", "NS", "--partner", "none", "--duration", "1", "--out", out.string(), "--force"});
  EXPECT_EQ(filesIn(out), kTrialFiles);
  EXPECT_EQ(json::parse(readText(out / "summary.json")).at("signals"), "NS");
  EXPECT_EQ(filesIn(dir.path()), std::set<std::string>{"t"});
  // render and plot follow the same rule (refused before any work).
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"render", "--signals", "HW", "--out", out.string()},
        std::vector<std::string>{"walk", "--out", out.string()},
        std::vector<std::string>{"plot", (coupledTrial() / "t").string(), "--out", out.string()}}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 2) << args[0];
    EXPECT_NE(r.err.find("--force"), std::string::npos) << args[0] << ": " << r.err;
  }
}

TEST(Quiet, NoProgressAndNoInformationLines) {
  duet::test::TempDir dir("outputs_quiet");
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"--quiet", "trial", "--signals", "HW", "--partner", "none", "--duration", "1", "--out",
                                 (dir.path() / "a").string()},
        std::vector<std::string>{"walk", "--duration", "1", "--quiet", "--out", (dir.path() / "b").string()}}) {
    const auto r = runCli(args);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_EQ(r.err, "");
  }
  // Errors still go to stderr.
  const auto bad = runCli({"--quiet", "trial", "--signals", "XX", "--out", (dir.path() / "c").string()});
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--signals"), std::string::npos) << bad.err;
  // A command's product stays: the key listing.
  const auto config = runCli({"--quiet", "config"});
  EXPECT_EQ(config.code, 0);
  EXPECT_NE(config.out.find("signal.f_d"), std::string::npos);
}

}  // namespace
