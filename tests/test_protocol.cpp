// The protocol: the study's trials and blocks, the population's experience and initial-comfort
// counts, anthropometry and response styles, seeded orders, and a short protocol with the
// follower end to end through the CLI, with its report (test_questionnaire.cpp has the answers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include "duet/experiments/protocol.h"

#include "support/duet_test_support.h"

namespace {

namespace fs = std::filesystem;
using namespace duet::experiments;

TEST(Protocol, ThirteenTrialsInThreeBlocks) {
  const auto& t = studyTrials();
  ASSERT_EQ(t.size(), 13u);
  std::map<int, int> per_block;
  for (const auto& x : t) ++per_block[x.block];
  EXPECT_EQ(per_block[1], 8);
  EXPECT_EQ(per_block[2], 2);
  EXPECT_EQ(per_block[3], 3);
  EXPECT_EQ(t[4].signals, "HW+HD");
  EXPECT_EQ(t[5].signals, "HW+HD");  // the study's repetition
}

TEST(Protocol, PopulationMatchesTheStudy) {
  const auto ps = sampleParticipants(22, 7);
  ASSERT_EQ(ps.size(), 22u);
  std::map<int, int> dance, robot;
  double age = 0;
  std::map<std::string, std::vector<double>> heights;
  for (const auto& p : ps) {
    ++dance[p.dance_experience], ++robot[p.robot_experience];
    age += p.age;
    EXPECT_GE(p.age, 21);
    EXPECT_LE(p.age, 44);
    heights[p.sex].push_back(p.height_m);
    // Orders: each block's trials once, blocks in sequence.
    ASSERT_EQ(p.order.size(), 13u);
    for (std::size_t k = 0; k < 13; ++k) EXPECT_EQ(studyTrials()[std::size_t(p.order[k] - 1)].block, k < 8 ? 1 : k < 10 ? 2 : 3);
    EXPECT_EQ(std::set<int>(p.order.begin(), p.order.end()).size(), 13u);
  }
  // method.md §6 counts, exactly for 22.
  EXPECT_EQ(dance, (std::map<int, int>{{1, 3}, {2, 9}, {3, 4}, {4, 4}, {5, 2}}));
  EXPECT_EQ(robot, (std::map<int, int>{{1, 3}, {2, 7}, {3, 4}, {4, 4}, {5, 4}}));
  std::map<int, int> comfort_pre;
  for (const auto& p : ps) ++comfort_pre[p.comfort_pre];
  EXPECT_EQ(comfort_pre, (std::map<int, int>{{3, 6}, {4, 7}, {5, 9}}));
  EXPECT_EQ(heights["female"].size(), 11u);
  // Seeded: the same seed gives the same population, another seed another order.
  const auto again = sampleParticipants(22, 7), other = sampleParticipants(22, 8);
  EXPECT_EQ(again[3].order, ps[3].order);
  EXPECT_DOUBLE_EQ(again[3].height_m, ps[3].height_m);
  bool differs = false;
  for (std::size_t i = 0; i < 22; ++i) differs |= other[i].order != ps[i].order;
  EXPECT_TRUE(differs);
}

TEST(Protocol, LargePopulationFollowsTheSurveyStatistics) {
  // 4000 people: sample means within 4 standard errors of the ANSUR II means, and the age mean
  // at the study's 30.2 (triangular law: SE = sd / sqrt(n), sd = 4.9 years).
  const auto ps = sampleParticipants(4000, 3);
  std::map<std::string, double> h, m, n;
  double age = 0;
  for (const auto& p : ps) h[p.sex] += p.height_m, m[p.sex] += p.mass_kg, n[p.sex] += 1, age += p.age;
  EXPECT_NEAR(h["male"] / n["male"], 1.756, 4 * 0.069 / std::sqrt(n["male"]));
  EXPECT_NEAR(h["female"] / n["female"], 1.629, 4 * 0.064 / std::sqrt(n["female"]));
  EXPECT_NEAR(m["male"] / n["male"], 85.5, 4 * 14.2 / std::sqrt(n["male"]));
  EXPECT_NEAR(age / 4000, 30.2, 4 * 4.9 / std::sqrt(4000.0) + 0.05);  // + rounding to whole years
  // Arm stiffness: log-normal (sigma 0.15, truncated at 2 sigma) times 1 + 0.1 (3 - robot
  // level); reaction time:
  // log-normal (sigma 0.1). Means of the logs within 4 standard errors.
  std::map<int, std::pair<double, int>> log_k;
  double log_rt = 0, log_rt2 = 0;
  for (const auto& p : ps) {
    auto& [sum, count] = log_k[p.robot_experience];
    sum += std::log(p.arm_stiffness_scale), ++count;
    log_rt += std::log(p.reaction_time_scale), log_rt2 += std::pow(std::log(p.reaction_time_scale), 2);
  }
  for (const auto& [level, sc] : log_k)
    EXPECT_NEAR(sc.first / sc.second, std::log(1 + 0.1 * (3 - level)), 4 * 0.15 / std::sqrt(sc.second)) << level;
  for (const auto& p : ps) {  // the truncation: within e^(+-0.3) of the level's factor
    EXPECT_LE(p.arm_stiffness_scale, std::exp(0.3) * (1 + 0.1 * (3 - p.robot_experience)) + 1e-12);
    EXPECT_GE(p.arm_stiffness_scale, std::exp(-0.3) * (1 + 0.1 * (3 - p.robot_experience)) - 1e-12);
  }
  EXPECT_NEAR(log_rt / 4000, 0.0, 4 * 0.1 / std::sqrt(4000.0));
  EXPECT_NEAR(std::sqrt(log_rt2 / 4000), 0.1, 0.01);  // SE of a sd: sigma / sqrt(2 n) = 0.001
  // Response styles: b ~ N(0, 0.3), log s ~ N(0, 0.2), sigma 0.5 for everybody; means within 4
  // standard errors, SDs within 4 SEs of an SD (sigma / sqrt(2 n)).
  double b = 0, b2 = 0, ls = 0, ls2 = 0;
  for (const auto& p : ps) {
    b += p.style.acquiescence, b2 += p.style.acquiescence * p.style.acquiescence;
    ls += std::log(p.style.scale_use), ls2 += std::pow(std::log(p.style.scale_use), 2);
    EXPECT_EQ(p.style.noise_sd, 0.5);
  }
  EXPECT_NEAR(b / 4000, 0, 4 * 0.3 / std::sqrt(4000.0));
  EXPECT_NEAR(std::sqrt(b2 / 4000), 0.3, 4 * 0.3 / std::sqrt(8000.0));
  EXPECT_NEAR(ls / 4000, 0, 4 * 0.2 / std::sqrt(4000.0));
  EXPECT_NEAR(std::sqrt(ls2 / 4000), 0.2, 4 * 0.2 / std::sqrt(8000.0));
  // Counts for other sizes: largest-remainder apportionment of the study's proportions.
  EXPECT_EQ(apportion({3, 9, 4, 4, 2}, 11), (std::vector<int>{2, 4, 2, 2, 1}));
  EXPECT_EQ(apportion({3, 9, 4, 4, 2}, 44), (std::vector<int>{6, 18, 8, 8, 4}));
  EXPECT_EQ(apportion({0, 0, 6, 7, 9}, 11), (std::vector<int>{0, 0, 3, 4, 4}));  // 3, 3.5, 4.5: the tie to the first
}

TEST(Protocol, ResponseStylesAreAStreamOfTheirOwn) {
  // Other sizes of the response model change the styles only, not a seed's bodies, senses,
  // experience or orders.
  ResponseModelParams wide;
  wide.acquiescence_sd = 1, wide.scale_use_log_sd = 0.5, wide.noise_sd = 1;
  const auto a = sampleParticipants(30, 4), b = sampleParticipants(30, 4, wide);
  bool styles_differ = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].order, b[i].order);
    EXPECT_EQ(a[i].height_m, b[i].height_m);
    EXPECT_EQ(a[i].arm_stiffness_scale, b[i].arm_stiffness_scale);
    EXPECT_EQ(a[i].torso_threshold_factor, b[i].torso_threshold_factor);
    EXPECT_EQ(a[i].dance_experience, b[i].dance_experience);
    EXPECT_EQ(a[i].comfort_pre, b[i].comfort_pre);
    EXPECT_NEAR(b[i].style.acquiescence, a[i].style.acquiescence / 0.3, 1e-12);  // the same z
    styles_differ |= a[i].style.scale_use != b[i].style.scale_use;
  }
  EXPECT_TRUE(styles_differ);
}


TEST(Protocol, FamiliarityGrowsAlongTheParticipantsOrder) {
  const Participant who = sampleParticipants(1, 3).front();
  for (const StudyTrial& t : studyTrials()) {
    const auto position = std::find(who.order.begin(), who.order.end(), t.id) - who.order.begin();
    std::map<std::string, std::string> set;
    for (const auto& [k, v] : participantSettings(who, t, 3, 30)) set[k] = v;
    EXPECT_EQ(set.at("trial.partner"), "human");
    // 30 box steps danced in each earlier trial of this participant's order.
    EXPECT_EQ(set.at("human.prior_exposure_steps"), std::to_string(30 * position)) << t.signals;
    // The participant's own body and senses go to every trial (written with 9 significant digits).
    EXPECT_NEAR(std::stod(set.at("human.arm_stiffness_scale")), who.arm_stiffness_scale, 1e-8);
    EXPECT_NEAR(std::stod(set.at("human.reaction_time_scale")), who.reaction_time_scale, 1e-8);
    EXPECT_NEAR(std::stod(set.at("human.torso_threshold_rad")), 0.035 * who.torso_threshold_factor, 1e-9);
  }
}

using duet::test::readText;

/// A CSV file as rows of column -> field (no quoted commas in duet's tables).
std::vector<std::map<std::string, std::string>> readCsv(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::stringstream ss(l);
    std::string f;
    while (std::getline(ss, f, ',')) v.push_back(f);
    if (!l.empty() && l.back() == ',') v.push_back("");
    return v;
  };
  if (std::getline(in, line)) header = split(line);
  while (std::getline(in, line)) {
    const auto v = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < header.size(); ++i) row[header[i]] = i < v.size() ? v[i] : "";
    rows.push_back(row);
  }
  return rows;
}

int countLines(const std::string& s) { return int(std::count(s.begin(), s.end(), '\n')); }

TEST(Protocol, RunsEndToEndWithTheFollowerAndItsReport) {
  duet::test::TempDir root("protocol");
  const fs::path out = root.path() / "p";
  const std::string args = "protocol --participants 2 --seed 3 --jobs 2 --set trial.duration_s=3 --out ";
  const auto run = duet::test::runCliShell(args + out.string());
  ASSERT_EQ(run.code, 0) << run.err;
  const auto trials = readCsv(out / "trials.csv");
  const auto people = readCsv(out / "participants.csv");
  ASSERT_EQ(trials.size(), 2u * 13u);
  ASSERT_EQ(people.size(), 2u);
  EXPECT_EQ(countLines(readText(out / "signals.csv")), 1 + 12);
  // Each participant danced its own trials with its follower: 26 distinct runs.
  int runs = 0;
  for (const auto& e : fs::directory_iterator(out / "runs")) runs += fs::exists(e.path() / "metrics.json");
  EXPECT_EQ(runs, 26);
  // Per participant and block the weights sum to 1 (or 0 when it abstained), P per trial is
  // 3 + (2 / 2) sum(best - worst), and ratings are on the scale.
  std::map<std::pair<std::string, std::string>, std::pair<double, double>> sums;
  std::map<std::string, double> p_trial, comfort_sum;
  for (const auto& r : trials) {
    auto& s = sums[{r.at("participant"), r.at("block")}];
    s.first += std::stod(r.at("chosen_best")), s.second += std::stod(r.at("chosen_worst"));
    p_trial[r.at("trial")] += std::stod(r.at("chosen_best")) - std::stod(r.at("chosen_worst"));
    comfort_sum[r.at("participant")] += std::stod(r.at("comfort_proxy"));
    for (const char* c : {"comfort_rating", "confidence_rating"}) {
      EXPECT_GE(std::stoi(r.at(c)), 1);
      EXPECT_LE(std::stoi(r.at(c)), 5);
    }
    const double v = std::stod(r.at("confidence_proxy"));
    EXPECT_TRUE(v >= 0 && v <= 1) << v;
  }
  for (const auto& r : trials) {
    const auto& s = sums.at({r.at("participant"), r.at("block")});
    const bool abstained = r.at("abstained_best") == "1";
    EXPECT_EQ(r.at("abstained_best"), r.at("abstained_worst"));
    // Weights printed with 9 significant digits: 8 of them (1/8 each) sum within 1e-8 of 1.
    EXPECT_NEAR(s.first, abstained ? 0 : 1, 1e-8);
    EXPECT_NEAR(s.second, abstained ? 0 : 1, 1e-8);
  }
  for (const auto& s : readCsv(out / "signals.csv")) {
    double p = 0;
    int n = 0;
    for (const auto& t : studyTrials())
      if (t.signals == s.at("signals")) p += 3 + p_trial[std::to_string(t.id)], ++n;
    EXPECT_NEAR(std::stod(s.at("P")), p / n, 1e-7) << s.at("signals");
  }
  // After the session: general comfort moved by half the disconfirmation (beta 0.5), and
  // "dance again" iff it is at least 3.
  for (const auto& p : people) {
    const int pre = std::stoi(p.at("comfort_pre")), post = std::stoi(p.at("comfort_post"));
    EXPECT_GE(pre, 3);
    const double mean = comfort_sum.at(p.at("participant")) / 13;
    EXPECT_EQ(post, std::clamp(int(std::lround(pre + 0.5 * 4 * (mean - (pre - 1) / 4.0))), 1, 5));
    EXPECT_EQ(p.at("dance_again"), post >= 3 ? "1" : "0");
    for (const char* c : {"acquiescence", "scale_use", "rating_noise", "best_block", "worst_block"})
      EXPECT_TRUE(p.count(c)) << c;
  }
  // The report was written at the end; duet report writes it again on the same folder.
  ASSERT_TRUE(fs::exists(out / "report.md"));
  // ... with the questionnaire's sections filled from the new columns, none skipped for want of one.
  const std::string report = readText(out / "report.md");
  EXPECT_EQ(report.find("participants.csv has no"), std::string::npos);
  EXPECT_NE(report.find("From the abstained_best/abstained_worst columns."), std::string::npos);
  EXPECT_NE(run.out.find("report: " + (out / "report.md").string()), std::string::npos) << run.out;
  const auto again = duet::test::runCliShell("report " + out.string());
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(again.out, "report: " + (out / "report.md").string() + "\n");
  // Deterministic: the same seed writes the same tables.
  const fs::path same = root.path() / "q";
  ASSERT_EQ(duet::test::runCliShell(args + same.string() + " --no-report").code, 0);
  for (const char* f : {"trials.csv", "signals.csv", "participants.csv"})
    EXPECT_EQ(readText(out / f), readText(same / f)) << f;
  EXPECT_FALSE(fs::exists(same / "report.md"));
}

TEST(Protocol, ShardedAndResumedWriteTheSameTablesAsOneRun) {
  // Two shards into one folder, the first one killed-like (a dead owner's temporary left in
  // runs/), write byte for byte the tables of one uninterrupted run.
  duet::test::TempDir root("protocol_shards");
  const fs::path whole = root.path() / "whole", sharded = root.path() / "sharded";
  const std::string args = "protocol --participants 1 --seed 5 --set trial.duration_s=3 --no-report ";
  ASSERT_EQ(duet::test::runCliShell(args + "--jobs 2 --out " + whole.string()).code, 0);
  const auto first = duet::test::runCliShell(args + "--shard 0/2 --out " + sharded.string());
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("7/13 finished, the tables when all are"), std::string::npos) << first.out;
  EXPECT_FALSE(fs::exists(sharded / "trials.csv"));
  const auto status = duet::test::runCliShell("status " + sharded.string());
  EXPECT_EQ(status.out.substr(0, status.out.find('\n')),
            "protocol " + sharded.string() + ": 13 distinct trials, 7 finished, 0 running, 6 missing");
  // The merge alone lists what is missing and fails while anything is.
  const auto merge = duet::test::runCliShell(args + "--merge --out " + sharded.string());
  EXPECT_EQ(merge.code, 1);
  EXPECT_EQ(countLines(merge.out), 1 + 6) << merge.out;
  EXPECT_NE(merge.out.find("\nmissing run_0001_"), std::string::npos) << merge.out;
  // A killed trial's temporary: its owner (a reaped child) is dead.
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0);
  char host[256] = {0};
  gethostname(host, sizeof host - 1);
  const fs::path stale = sharded / "runs" / (".run_0001_x.tmp~" + std::string(host) + "~" + std::to_string(child) + "~");
  fs::create_directories(stale);
  std::ofstream(stale / "half.csv") << "t\n";
  const auto second = duet::test::runCliShell(args + "--shard 1/2 --out " + sharded.string());
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_FALSE(fs::exists(stale));
  for (const char* f : {"trials.csv", "signals.csv", "participants.csv", "protocol.json"})
    EXPECT_EQ(readText(sharded / f), readText(whole / f)) << f;
  // A rerun of the whole protocol runs nothing and leaves the tables as they were.
  const auto again = duet::test::runCliShell(args + "--out " + sharded.string());
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(again.out.find("(0 run now)"), std::string::npos) << again.out;
  EXPECT_EQ(readText(sharded / "trials.csv"), readText(whole / "trials.csv"));
  // Another protocol into the same folder is refused, naming it.
  const auto other = duet::test::runCliShell("protocol --participants 1 --seed 6 --out " + sharded.string());
  EXPECT_EQ(other.code, 2);
  EXPECT_NE(other.err.find("holds a different protocol"), std::string::npos) << other.err;
}

TEST(Protocol, BadInputExitsWithOneLine) {
  duet::test::TempDir root("protocol_bad");
  const fs::path none = root.path() / "none";
  // Rejected before any trial runs: exit 2, one line naming the option or key, nothing written.
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"--partner none", "--partner"},         {"--partner robot", "--partner"},
      {"--set signal.f_d=-1", "signal.f_d"},   {"--participants 0", "--participants"},
      {"--set no.key=1", "no.key"},            {"--rating-noise -1", "--rating-noise"},
      {"--expectation-weight 2", "--expectation-weight"}};
  for (const auto& [args, names] : bad) {
    const auto run = duet::test::runCliShell("protocol " + args + " --out " + none.string());
    EXPECT_EQ(run.code, 2) << args;
    EXPECT_EQ(countLines(run.err), 1) << run.err;
    EXPECT_NE(run.err.find(names), std::string::npos) << run.err;
    EXPECT_FALSE(fs::exists(none)) << args;
  }
  // duet report on what is not a protocol folder: exit 2, one line naming it.
  for (const fs::path& dir : {root.path() / "missing", root.path()}) {
    const auto run = duet::test::runCliShell("report " + dir.string());
    EXPECT_EQ(run.code, 2) << dir;
    EXPECT_EQ(countLines(run.err), 1) << run.err;
    EXPECT_NE(run.err.find(dir.string()), std::string::npos) << run.err;
  }
}

}  // namespace
