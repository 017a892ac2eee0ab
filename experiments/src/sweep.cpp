#include "duet/experiments/sweep.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "duet/experiments/config.h"
#include "duet/experiments/interrupt.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::experiments {

namespace fs = std::filesystem;

namespace {

std::string formatValue(double v) { return formatSignificant(v, kGridDigits); }

/// The points of DIR with their metrics.json: finished.
int countFinished(const fs::path& dir, const std::vector<SweepPoint>& points) {
  int n = 0;
  for (const auto& pt : points) n += fs::exists(dir / pt.name / "metrics.json");
  return n;
}

}  // namespace

std::vector<std::string> GridAxis::values() const {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(formatValue(n == 1 ? lo : lo + (hi - lo) * i / (n - 1)));
  return out;
}

GridAxis parseGridAxis(const std::string& spec) {
  const std::string what = "--grid: '" + spec + "'";
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(what + " is not KEY=LO:HI:N");
  GridAxis a;
  a.key = spec.substr(0, eq);
  std::vector<std::string> parts;
  std::stringstream ss(spec.substr(eq + 1));
  std::string part;
  while (std::getline(ss, part, ':')) parts.push_back(part);
  if (parts.size() != 3) throw InputError(what + " is not KEY=LO:HI:N");
  a.lo = parseNumber("--grid " + a.key + " LO", parts[0]);
  a.hi = parseNumber("--grid " + a.key + " HI", parts[1]);
  const double n = parseNumber("--grid " + a.key + " N", parts[2]);
  if (n != std::floor(n) || n < 1 || n > 10000) throw InputError(what + ": N must be an integer in [1, 10000]");
  a.n = int(n);
  return a;
}

Shard parseShard(const std::string& spec) {
  const auto slash = spec.find('/');
  if (slash == std::string::npos) throw InputError("--shard: '" + spec + "' is not I/N");
  const double i = parseNumber("--shard I", spec.substr(0, slash));
  const double n = parseNumber("--shard N", spec.substr(slash + 1));
  // N at most a grid's 100000 points (expandSweep): also keeps int(n) defined.
  if (n != std::floor(n) || i != std::floor(i) || n < 1 || n > 100000 || i < 0 || i >= n)
    throw InputError("--shard: '" + spec + "' needs integers 0 <= I < N <= 100000");
  return {int(i), int(n)};
}

std::vector<SweepPoint> expandSweep(const SweepSpec& spec) {
  if (spec.grid.empty()) throw InputError("--grid: at least one KEY=LO:HI:N is required");
  std::size_t total = 1;
  for (const auto& a : spec.grid) {
    for (const auto& b : spec.grid)
      if (&a != &b && a.key == b.key) throw InputError("--grid: key '" + a.key + "' given twice");
    total *= std::size_t(a.n);
    if (total > 100000) throw InputError("--grid: more than 100000 points");
  }
  if (spec.jobs < 1) throw InputError("--jobs: must be >= 1");
  for (const auto& set : spec.sets)
    for (const auto& a : spec.grid)
      if (set.substr(0, set.find('=')) == a.key)
        throw InputError("--set " + a.key + ": the key is also a --grid key");
  std::vector<SweepPoint> points;
  for (std::size_t i = 0; i < total; ++i) {
    SweepPoint pt;
    pt.index = int(i);
    char name[32];
    std::snprintf(name, sizeof name, "point_%04zu", i);
    pt.name = name;
    std::size_t rest = i;
    std::vector<std::size_t> idx(spec.grid.size());
    for (std::size_t a = spec.grid.size(); a-- > 0;) {
      idx[a] = rest % std::size_t(spec.grid[a].n);
      rest /= std::size_t(spec.grid[a].n);
    }
    for (std::size_t a = 0; a < spec.grid.size(); ++a)
      pt.values.emplace_back(spec.grid[a].key, spec.grid[a].values()[idx[a]]);
    pt.params = buildTrialParams(spec.signals, spec.config_file, spec.sets, pt.values);
    points.push_back(std::move(pt));
  }
  return points;
}

namespace {

nlohmann::json sweepDefinition(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  nlohmann::json grid = nlohmann::json::array();
  for (const auto& a : spec.grid) grid.push_back({{"key", a.key}, {"values", a.values()}});
  // The base configuration (the first point without its grid keys) pins everything else.
  auto base = resolvedConfig(points.front().params);
  for (const auto& a : spec.grid) base.erase(a.key);
  return {{"signals", points.front().params.leading->signals.name()}, {"grid", grid}, {"base_config", base}};
}

}  // namespace

namespace {

/// Checks that DIR holds this sweep (or nothing yet) and writes its definition, under DIR's lock.
void writeDefinition(const SweepSpec& spec, const std::vector<SweepPoint>& points) {
  const fs::path dir(spec.out), def_path = dir / "sweep.json";
  const nlohmann::json definition = sweepDefinition(spec, points);
  if (fs::exists(def_path)) {
    nlohmann::json old;
    old = readSweepDefinition(def_path.string());
    if (old != definition)
      throw InputError("--out: '" + spec.out + "' holds a different sweep (" + def_path.string() + ")");
  } else if (!holdsOnlyLocks(spec.out)) {
    throw InputError("--out: '" + spec.out + "' exists and is not a sweep folder");
  } else {
    writeSharedFile(def_path.string(), definition.dump(2) + "\n");
  }
}

}  // namespace

std::vector<SweepPoint> prepareSweep(const SweepSpec& spec) {
  if (spec.out.empty()) throw InputError("--out: an output directory is required");
  std::vector<SweepPoint> points = expandSweep(spec);
  createOutputFolder(spec.out);
  const FolderLock lock(spec.out, FolderLock::Mode::shared);
  writeDefinition(spec, points);
  return points;
}

SweepReport runSweep(std::shared_ptr<const robot::RobotModel> model, const SweepSpec& spec,
                     const std::function<void(int, int, int)>& progress) {
  if (spec.out.empty()) throw InputError("--out: an output directory is required");
  const InterruptScope interrupts;  // from here a signal unwinds: temporaries removed, lock released
  const std::vector<SweepPoint> points = expandSweep(spec);
  const fs::path dir(spec.out);
  createOutputFolder(spec.out);
  const FolderLock lock(spec.out, spec.merge_only ? FolderLock::Mode::shared : lockModeFor(spec.shard), spec.shard);
  writeDefinition(spec, points);
  // Leftovers of killed runs: temporary folders that never got their final name.
  removeStaleTemporaries(spec.out);

  SweepReport rep;
  rep.total = int(points.size());
  std::vector<std::function<int()>> tasks;
  std::vector<std::string> task_names;
  for (const auto& pt : points) {
    if (spec.merge_only || pt.index % spec.shard.count != spec.shard.index) continue;
    ++rep.in_shard;
    if (fs::exists(dir / pt.name / "metrics.json")) {
      ++rep.skipped;
      continue;
    }
    task_names.push_back(pt.name);
    tasks.push_back([&model, &pt, dir] {
      nlohmann::json extra;
      extra["point"] = pt.index;
      for (const auto& [k, v] : pt.values) extra["values"][k] = v;
      try {
        writeDirectoryAtomically((dir / pt.name).string(), [&](const std::string& tmp) {
          runTrialFolder(model, pt.params, tmp, extra);
        });
      } catch (const coupling::SimulationDiverged& e) {  // no folder: a rerun tries it again
        std::cerr << "duet: " << pt.name << ": " << e.what() << "\n";
        return 1;
      }
      return 0;
    });
  }
  std::vector<int> status;
  try {
    status = runInChildren(tasks, spec.jobs, progress);
  } catch (const Interrupted& e) {  // sweep.csv stays as it was; the rerun writes it
    removeStaleTemporaries(spec.out);
    throw Interrupted(e.signal(), std::to_string(countFinished(dir, points)) + " of " + std::to_string(points.size()) +
                                      " points finished; run the same command again to resume");
  }
  for (int s : status) (s == 0 ? rep.ran : rep.failed)++;
  for (std::size_t t = 0; t < status.size(); ++t)  // the failed points by name
    if (status[t] != 0) std::cerr << "duet: sweep: " << task_names[t] << " failed (exit " << status[t] << "); no folder\n";
  removeStaleTemporaries(spec.out);  // again: a killed run's child may have outlived the first look
  throwIfInterrupted();  // a signal after the last point: the table is the rerun's
  writeSweepCsv(spec.out, points);
  for (const auto& pt : points) {
    if (fs::exists(dir / pt.name / "metrics.json")) ++rep.finished;
    else rep.missing.push_back(pt.name);
  }
  return rep;
}

nlohmann::json readSweepDefinition(const std::string& path) {
  try {
    return nlohmann::json::parse(readFile(path));
  } catch (const std::exception&) {
    throw InputError("--out: '" + path + "' is not a sweep definition");
  }
}

std::vector<std::pair<std::string, std::string>> readPointMetrics(const std::string& path) {
  try {
    const nlohmann::json j = nlohmann::json::parse(readFile(path));
    if (!j.is_object() || !j.contains("metrics") || !j["metrics"].is_object())
      throw InputError("has no \"metrics\" map");
    return flattenMetrics(j["metrics"]);
  } catch (const std::exception& e) {
    throw InputError(path + ": not a point's metrics.json (" + e.what() + ")");
  }
}

void writeSweepCsv(const std::string& dir, const std::vector<SweepPoint>& points) {
  std::ostringstream csv;
  std::vector<std::string> metric_names;
  bool header = false;
  for (const auto& pt : points) {
    const fs::path m = fs::path(dir) / pt.name / "metrics.json";
    if (!fs::exists(m)) continue;
    const auto flat = readPointMetrics(m.string());
    if (!header) {
      csv << "point";
      for (const auto& [k, v] : pt.values) csv << "," << csvField(k);
      for (const auto& [k, v] : flat) csv << "," << csvField(k), metric_names.push_back(k);
      csv << "\n";
      header = true;
    }
    csv << pt.index;
    for (const auto& [k, v] : pt.values) csv << "," << csvField(v);
    std::map<std::string, std::string> by_name(flat.begin(), flat.end());
    for (const auto& k : metric_names) csv << "," << csvField(by_name.count(k) ? by_name[k] : "");
    csv << "\n";
  }
  if (!header) {  // nothing finished yet: the header of the grid keys only
    csv << "point";
    if (!points.empty())
      for (const auto& [k, v] : points.front().values) csv << "," << csvField(k);
    csv << "\n";
  }
  writeSharedFile((fs::path(dir) / "sweep.csv").string(), csv.str());
}

}  // namespace duet::experiments
