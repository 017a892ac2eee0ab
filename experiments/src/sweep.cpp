#include "duet/experiments/sweep.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "duet/experiments/config.h"
#include "duet/experiments/trial_folder.h"
#include "duet/input_error.h"
#include "duet/io.h"

namespace duet::experiments {

namespace fs = std::filesystem;

namespace {

std::string formatValue(double v) { return formatSignificant(v, kGridDigits); }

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

std::vector<int> runInChildren(const std::vector<std::function<int()>>& tasks, int jobs,
                               const std::function<void(int, int, int)>& progress) {
  jobs = std::max(1, jobs);
  std::vector<int> status(tasks.size(), -1);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  int done = 0;
  const pid_t parent = getpid();
  auto report = [&] {
    if (progress) progress(done, int(tasks.size()), int(running.size()));
  };
  report();
  while (next < tasks.size() || !running.empty()) {
    while (next < tasks.size() && int(running.size()) < jobs) {
      std::cout.flush();
      std::cerr.flush();
      const pid_t pid = fork();
      if (pid < 0) throw std::runtime_error("fork failed");
      if (pid == 0) {
        prctl(PR_SET_PDEATHSIG, SIGKILL);
        if (getppid() != parent) _exit(1);  // the parent died before prctl
        int code = 1;
        try {
          code = tasks[next]();
        } catch (const InputError& e) {
          std::cerr << "duet: " << e.what() << "\n";
          code = 2;
        } catch (const std::exception& e) {
          std::cerr << "duet: internal error: " << e.what() << "\n";
          code = 1;
        }
        std::cout.flush();
        std::cerr.flush();
        _exit(code);
      }
      running[pid] = next++;
      report();
    }
    int ws = 0;
    const pid_t pid = waitpid(-1, &ws, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("waitpid failed");
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    status[it->second] = WIFEXITED(ws) ? WEXITSTATUS(ws) : 128 + (WIFSIGNALED(ws) ? WTERMSIG(ws) : 0);
    running.erase(it);
    ++done;
    report();
  }
  return status;
}

bool writeDirectoryAtomically(const std::string& dir, const std::function<void(const std::string&)>& fill) {
  const fs::path target(dir);
  const fs::path parent = target.has_parent_path() ? target.parent_path() : fs::path(".");
  const fs::path tmp = parent / ("." + target.filename().string() + ".tmp." + std::to_string(getpid()));
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  try {
    fill(tmp.string());
  } catch (...) {
    std::error_code ec;
    fs::remove_all(tmp, ec);
    throw;
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);  // fails if target exists and is not empty
  if (ec) {
    fs::remove_all(tmp, ec);
    if (fs::exists(target)) return false;
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + target.string());
  }
  return true;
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

/// Whether pid names a running process. A killed point's child can stay a zombie (dead, not yet
/// reaped: an init that does not reap in a container) and kill(pid, 0) still succeeds on it.
bool isRunning(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(stat, line)) return true;  // no /proc: trust kill()
  const auto paren = line.rfind(')');  // "pid (comm) state ...": comm may hold spaces
  const char state = paren != std::string::npos && paren + 2 < line.size() ? line[paren + 2] : '?';
  return state != 'Z' && state != 'X';
}

/// Leftovers of killed runs: temporary point folders that never got their final name. A running
/// process's (another shard writing into the same folder) is left alone.
void removeStaleTemporaries(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    const auto dot = name.rfind('.');
    if (name.rfind(".point_", 0) != 0 || dot == std::string::npos) continue;
    const long pid = std::atol(name.c_str() + dot + 1);
    if (pid > 0 && isRunning(pid_t(pid))) continue;
    fs::remove_all(e.path(), ec);
  }
}

}  // namespace

SweepReport runSweep(std::shared_ptr<const robot::RobotModel> model, const SweepSpec& spec,
                     const std::function<void(int, int, int)>& progress) {
  if (spec.out.empty()) throw InputError("--out: an output directory is required");
  const std::vector<SweepPoint> points = expandSweep(spec);
  const fs::path dir(spec.out);
  const nlohmann::json definition = sweepDefinition(spec, points);
  const fs::path def_path = dir / "sweep.json";
  std::error_code ec;
  if (fs::exists(dir)) {
    if (!fs::is_directory(dir)) throw InputError("--out: '" + spec.out + "' is not a directory");
    if (fs::exists(def_path)) {
      if (readSweepDefinition(def_path.string()) != definition)
        throw InputError("--out: '" + spec.out + "' holds a different sweep (" + def_path.string() + ")");
    } else if (!fs::is_empty(dir)) {
      throw InputError("--out: '" + spec.out + "' exists and is not a sweep folder");
    }
  }
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError("--out: cannot create '" + spec.out + "'");
  if (access(dir.c_str(), W_OK) != 0) throw InputError("--out: '" + spec.out + "' is not writable");
  if (!fs::exists(def_path)) writeFileAtomically(def_path, definition.dump(2) + "\n");
  // Leftovers of killed runs: temporary folders that never got their final name.
  removeStaleTemporaries(dir);

  SweepReport rep;
  rep.total = int(points.size());
  std::vector<std::function<int()>> tasks;
  std::vector<std::string> task_names;
  for (const auto& pt : points) {
    if (pt.index % spec.shard.count != spec.shard.index) continue;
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
  const auto status = runInChildren(tasks, spec.jobs, progress);
  for (int s : status) (s == 0 ? rep.ran : rep.failed)++;
  for (std::size_t t = 0; t < status.size(); ++t)  // the failed points by name
    if (status[t] != 0) std::cerr << "duet: sweep: " << task_names[t] << " failed (exit " << status[t] << "); no folder\n";
  removeStaleTemporaries(dir);  // again: a killed run's child may have outlived the first look
  writeSweepCsv(spec.out, points);
  for (const auto& pt : points) rep.finished += fs::exists(dir / pt.name / "metrics.json") ? 1 : 0;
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
  writeFileAtomically(fs::path(dir) / "sweep.csv", csv.str());
}

}  // namespace duet::experiments
