// Configuration keys: --set, YAML files (nested and dotted), errors naming the key.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "duet/experiments/config.h"
#include "duet/input_error.h"
#include "duet/io.h"

#include "support/duet_test_support.h"

namespace {

using namespace duet::experiments;

std::string expectError(TrialParams& p, const std::string& assignment) {
  try {
    applySetting(p, assignment);
  } catch (const duet::InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "accepted " << assignment;
  return "";
}

TEST(Config, SetAndResolve) {
  TrialParams p = defaultTrialParams();
  applySetting(p, "signal.f_d=2.5");
  applySetting(p, "timing.mode=concurrent");
  applySetting(p, "controller.K_PT_angular=12");
  applySetting(p, "trial.seed=7");
  EXPECT_DOUBLE_EQ(p.leading->f_d_N, 2.5);
  EXPECT_EQ(p.leading->mode, duet::robot::TimingMode::Concurrent);
  EXPECT_DOUBLE_EQ(p.controller.K_PT[3], 12);
  EXPECT_DOUBLE_EQ(p.controller.K_PT[0], 40);  // the linear block untouched
  EXPECT_EQ(p.seed, 7);
  const auto c = resolvedConfig(p);
  EXPECT_EQ(c.at("signal.f_d"), "2.5");
  EXPECT_EQ(c.at("timing.mode"), "concurrent");
  EXPECT_EQ(c.at("safety.deflection_m"), "0.15");  // the study's default
}

TEST(Config, ErrorsNameTheKey) {
  TrialParams p = defaultTrialParams();
  EXPECT_NE(expectError(p, "no.such=1").find("no.such"), std::string::npos);
  EXPECT_NE(expectError(p, "signal.f_d=abc").find("signal.f_d"), std::string::npos);
  EXPECT_NE(expectError(p, "signal.f_d=nan").find("signal.f_d"), std::string::npos);
  EXPECT_NE(expectError(p, "signal.f_d=1.5x").find("signal.f_d"), std::string::npos);
  EXPECT_NE(expectError(p, "timing.mode=parallel").find("timing.mode"), std::string::npos);
  EXPECT_NE(expectError(p, "trial.seed=1.5").find("trial.seed"), std::string::npos);
  EXPECT_NE(expectError(p, "signal.f_d").find("KEY=VALUE"), std::string::npos);
}

TEST(Config, YamlNestedAndDotted) {
  const std::string path = ::testing::TempDir() + "duet_config_test.yaml";
  std::ofstream(path) << "signal:\n  f_d: 3\n  delta_d: 0.04\nsafety.deflection_m: 0.2\n";
  TrialParams p = defaultTrialParams();
  applyConfigFile(p, path);
  EXPECT_DOUBLE_EQ(p.leading->f_d_N, 3);
  EXPECT_DOUBLE_EQ(p.leading->delta_d_m, 0.04);
  EXPECT_DOUBLE_EQ(p.safety_deflection_m, 0.2);
  std::ofstream(path) << "signal:\n  f_dd: 3\n";
  try {
    applyConfigFile(p, path);
    ADD_FAILURE() << "accepted an unknown key";
  } catch (const duet::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("signal.f_dd"), std::string::npos) << what;
  }
  EXPECT_THROW(applyConfigFile(p, path + ".missing"), duet::InputError);
}

TEST(Config, KeyNamesAreUnique) {
  const std::vector<std::string> names = configKeyNames();
  const std::set<std::string> unique(names.begin(), names.end());
  EXPECT_EQ(unique.size(), names.size());
}

/// A value for `key` that it accepts and that changes its resolved value, or "" if none of
/// the candidates does.
std::string findOtherValue(const std::string& key) {
  const std::string current = resolvedConfig(defaultTrialParams()).at(key);
  for (const char* v : {"0.5", "0.3", "0.7", "1.3", "2", "3", "1", "0", "1.1", "1.7", "150", "2500", "5e4", "0.005", "0.001",
                        "on", "off", "human", "none", "male", "female", "sequential", "concurrent"}) {
    TrialParams p = defaultTrialParams();
    try {
      applySetting(p, key, v);
    } catch (const duet::InputError&) {
      continue;
    }
    if (resolvedConfig(p).at(key) != current) return v;
  }
  return "";
}

TEST(Config, EachKeySetsItsOwnField) {
  // Setting one key changes that key's resolved value and no other's: two keys bound to one
  // field would both change.
  const auto base = resolvedConfig(defaultTrialParams());
  for (const std::string& key : configKeyNames()) {
    const std::string v = findOtherValue(key);
    ASSERT_FALSE(v.empty()) << "no test value changes " << key;
    TrialParams p = defaultTrialParams();
    applySetting(p, key, v);
    const auto changed = resolvedConfig(p);
    for (const auto& [k, value] : changed) {
      if (k == key) continue;
      EXPECT_EQ(value, base.at(k)) << "setting " << key << "=" << v << " also changed " << k;
    }
  }
}

// ---- the key table: what `duet config` lists ----------------------------------------------

TEST(ConfigTable, EveryKeyHasDefaultUnitRangeAndMeaning) {
  const auto defaults = resolvedConfig(defaultTrialParams());
  const auto info = configKeyInfo();
  ASSERT_EQ(info.size(), configKeyNames().size());
  for (const ConfigKeyInfo& k : info) {
    SCOPED_TRACE(k.key);
    EXPECT_EQ(k.default_value, defaults.at(k.key));
    EXPECT_FALSE(k.unit.empty());
    EXPECT_FALSE(k.meaning.empty());
    EXPECT_EQ(k.meaning.find('\n'), std::string::npos);
    EXPECT_FALSE(k.rangeText().empty());
    if (!k.choices.empty()) {
      EXPECT_EQ(k.unit, "-");  // a choice of words has no unit
      EXPECT_NE(std::find(k.choices.begin(), k.choices.end(), k.default_value), k.choices.end());
    } else {
      EXPECT_NE(k.unit, "-");
      // The default lies inside the range the key enforces.
      const double v = duet::parseNumber(k.key, k.default_value);
      EXPECT_TRUE(k.min_exclusive ? v > k.min : v >= k.min) << v << " vs " << k.rangeText();
      EXPECT_LE(v, k.max) << k.rangeText();
      if (k.integer) {
        EXPECT_EQ(v, std::floor(v));
      }
    }
  }
}

/// Whether `key=value` is accepted (an InputError must name the key).
bool accepts(const std::string& key, double value) {
  TrialParams p = defaultTrialParams();
  try {
    applySetting(p, key, duet::formatSignificant(value, 17));
  } catch (const duet::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(key + ": ", 0), 0u) << e.what();
    return false;
  }
  return true;
}

TEST(ConfigTable, NumbersAreCheckedAgainstTheirListedRange) {
  // At a finite bound the key accepts (or, exclusive, rejects) the bound itself, and rejects a
  // value 1% of the bound's magnitude (at least 1e-3) beyond it: the listed range is the one enforced.
  for (const ConfigKeyInfo& k : configKeyInfo()) {
    if (!k.choices.empty()) continue;
    SCOPED_TRACE(k.key);
    const auto beyond = [&](double bound) { return std::max(0.01 * std::abs(bound), k.integer ? 1.0 : 1e-3); };
    if (std::isfinite(k.min)) {
      EXPECT_EQ(accepts(k.key, k.min), !k.min_exclusive);
      EXPECT_FALSE(accepts(k.key, k.min - beyond(k.min)));
    }
    if (std::isfinite(k.max)) {
      EXPECT_TRUE(accepts(k.key, k.max));
      EXPECT_FALSE(accepts(k.key, k.max + beyond(k.max)));
    }
    if (k.integer) {
      EXPECT_FALSE(accepts(k.key, std::stod(k.default_value) + 0.5));
    }
  }
}

TEST(ConfigTable, ARenamedKeyNamesItsReplacement) {
  const auto renamed = renamedConfigKeys();
  ASSERT_FALSE(renamed.empty());
  const auto names = configKeyNames();
  for (const auto& [old_name, new_name] : renamed) {
    EXPECT_EQ(std::find(names.begin(), names.end(), old_name), names.end()) << old_name << " is still a key";
    EXPECT_NE(std::find(names.begin(), names.end(), new_name), names.end()) << new_name << " is no key";
    TrialParams p = defaultTrialParams();
    const std::string what = expectError(p, old_name + "=1000");
    EXPECT_NE(what.find(old_name), std::string::npos) << what;
    EXPECT_NE(what.find(new_name), std::string::npos) << what;
  }
}

TEST(ConfigTable, YamlTemplateSetsEveryKeyToItsDefault) {
  // Start from a configuration where every key differs from its default: applying the template
  // must bring every one back, so it names every key, in a form --config reads.
  TrialParams p = defaultTrialParams();
  for (const std::string& key : configKeyNames()) {
    const std::string v = findOtherValue(key);
    ASSERT_FALSE(v.empty()) << key;
    applySetting(p, key, v);
  }
  const auto defaults = resolvedConfig(defaultTrialParams());
  ASSERT_NE(resolvedConfig(p), defaults);
  duet::test::TempDir dir("config_yaml");
  const std::string path = (dir.path() / "defaults.yaml").string();
  {
    std::ofstream f(path);
    writeConfigKeys(f, ConfigListFormat::Yaml);
  }
  applyConfigFile(p, path);
  EXPECT_EQ(resolvedConfig(p), defaults);
  // And through the trial's own setup, as `duet trial --config FILE` builds it.
  EXPECT_EQ(resolvedConfig(buildTrialParams("HW", path, {})), resolvedConfig(buildTrialParams("HW", "", {})));
}

TEST(ConfigTable, DocsConfigurationMdIsTheGeneratedTable) {
  const std::string path = std::string(DUET_TEST_DATA) + "/../../docs/configuration.md";
  std::ostringstream generated;
  writeConfigKeys(generated, ConfigListFormat::Markdown);
  EXPECT_EQ(duet::test::readText(path), generated.str())
      << "docs/configuration.md is stale: regenerate it with `duet config --markdown > docs/configuration.md`";
}

TEST(ConfigTable, TextListingHasOneLinePerKey) {
  std::ostringstream text;
  writeConfigKeys(text, ConfigListFormat::Text);
  std::istringstream lines(text.str());
  std::string line;
  std::getline(lines, line);
  EXPECT_EQ(line.rfind("key ", 0), 0u) << line;  // the header
  for (const ConfigKeyInfo& k : configKeyInfo()) {
    ASSERT_TRUE(std::getline(lines, line));
    EXPECT_EQ(line.rfind(k.key + " ", 0), 0u) << line;
    EXPECT_NE(line.find(k.meaning), std::string::npos) << line;
  }
  EXPECT_FALSE(std::getline(lines, line)) << "extra line: " << line;
}

}  // namespace
