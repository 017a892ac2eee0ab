// duet plot: the CLI runs python/duet_analysis/plots.py and writes real figures (PNG with the
// size the figure asks for, PDF, and the script that redraws each) into DIR or under the --out
// rule; bad input exits 2 and leaves nothing behind. The figures' content is tested in Python
// (python/tests/test_plots.py).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace {

namespace fs = std::filesystem;

/// Width and height from a PNG's IHDR chunk; {0, 0} if it is not a PNG.
std::pair<int, int> pngSize(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), 24);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, h) || std::string(reinterpret_cast<char*>(h + 12), 4) != "IHDR") return {0, 0};
  auto be = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  return {be(16), be(20)};
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

bool isPdf(const fs::path& p) {
  const std::string s = slurp(p);
  return s.rfind("%PDF-", 0) == 0 && s.find("%%EOF") != std::string::npos;
}

int run(const std::string& cmd) { return WEXITSTATUS(std::system((cmd + " >/dev/null 2>&1").c_str())); }

std::size_t count(const fs::path& dir) {
  return std::size_t(std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

class Plot : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (fs::temp_directory_path() / "duet_plot_XXXXXX").string();
    ASSERT_TRUE(mkdtemp(pattern.data()));
    root = pattern;
  }
  void TearDown() override { fs::remove_all(root); }
  fs::path root;
  const std::string duet = DUET_CLI;
};

// Figure sizes: plots.py's figsize (inches) times figures.STYLE's savefig.dpi, 120.
TEST_F(Plot, TrialFiguresIntoDirAndUnderTheOutRule) {
  const fs::path trial = root / "trial", out = root / "figs";
  ASSERT_EQ(run(duet + " trial --signals HD --partner none --duration 2 --out " + trial.string()), 0);
  const std::size_t before = count(trial);
  ASSERT_EQ(run(duet + " plot " + trial.string()), 0);
  // The robot alone: hand forces 6 x 6.5 in, trajectories 6 x 8, torso 6 x 4; no follower figure.
  EXPECT_EQ(pngSize(trial / "hand_forces.png"), std::make_pair(720, 780));
  EXPECT_EQ(pngSize(trial / "trajectories.png"), std::make_pair(720, 960));
  EXPECT_EQ(pngSize(trial / "torso.png"), std::make_pair(720, 480));
  for (const char* f : {"hand_forces", "trajectories", "torso"}) {
    EXPECT_TRUE(isPdf(trial / (std::string(f) + ".pdf"))) << f;
    EXPECT_NE(slurp(trial / (std::string(f) + ".py")).find("plots." + std::string(f) + "(data)"), std::string::npos) << f;
  }
  EXPECT_FALSE(fs::exists(trial / "follower.png"));
  EXPECT_EQ(count(trial), before + 9);  // 3 figures x (PNG, PDF, script), no temporary left

  // --out: a folder of its own; its scripts name DIR relative to it, not to the temporary folder.
  ASSERT_EQ(run(duet + " plot " + trial.string() + " --out " + out.string()), 0);
  EXPECT_EQ(pngSize(out / "torso.png"), std::make_pair(720, 480));
  EXPECT_EQ(count(out), 9u);
  EXPECT_NE(slurp(out / "torso.py").find("'../trial'"), std::string::npos);
  // The --out rule: non-empty is refused, --force replaces it (no file of the earlier plot stays),
  // DIR itself is refused, --force without --out is refused.
  std::ofstream(out / "stale.txt") << "old";
  EXPECT_EQ(run(duet + " plot " + trial.string() + " --out " + out.string()), 2);
  EXPECT_TRUE(fs::exists(out / "stale.txt"));
  ASSERT_EQ(run(duet + " plot " + trial.string() + " --out " + out.string() + " --force"), 0);
  EXPECT_FALSE(fs::exists(out / "stale.txt"));
  EXPECT_EQ(count(out), 9u);
  EXPECT_EQ(run(duet + " plot " + trial.string() + " --out " + trial.string()), 2);
  EXPECT_EQ(run(duet + " plot " + trial.string() + " --force"), 2);
  for (const auto& e : fs::directory_iterator(root))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

TEST_F(Plot, SweepLinesOverOneKey) {
  const fs::path sweep = root / "sweep";
  ASSERT_EQ(run(duet + " sweep --signals HW --grid signal.f_d=0.5:1.5:2 --set trial.duration_s=1"
                       " --set trial.partner=none --jobs 2 --out " + sweep.string()),
            0);
  ASSERT_EQ(run(duet + " plot " + sweep.string()), 0);
  EXPECT_EQ(pngSize(sweep / "lines_peak_force_N.png"), std::make_pair(660, 456));  // 5.5 x 3.8 in
  EXPECT_TRUE(isPdf(sweep / "lines_peak_force_N.pdf"));
  EXPECT_TRUE(fs::exists(sweep / "lines_peak_force_N.py"));
}

TEST_F(Plot, BadDirExits2AndLeavesNothing) {
  fs::create_directories(root / "empty");
  EXPECT_EQ(run(duet + " plot " + (root / "empty").string()), 2);
  EXPECT_EQ(count(root / "empty"), 0u);
  EXPECT_EQ(run(duet + " plot " + (root / "absent").string()), 2);
  EXPECT_EQ(run(duet + " plot " + (root / "empty").string() + " --out " + (root / "o").string()), 2);
  EXPECT_FALSE(fs::exists(root / "o"));
  // A timeseries without the rest of a trial folder (columns.json, summary.json): exit 2.
  fs::create_directories(root / "broken");
  std::ofstream(root / "broken" / "timeseries.csv") << "t,left_hand_x\n0,0\n";
  EXPECT_EQ(run(duet + " plot " + (root / "broken").string()), 2);
  EXPECT_EQ(count(root / "broken"), 1u);
  for (const auto& e : fs::directory_iterator(root))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

}  // namespace
