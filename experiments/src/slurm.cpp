// duet on Slurm (slurm.h): the array and merge scripts, their defaults, and the submission that
// sends only what is missing.
#include "duet/experiments/slurm.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "duet/experiments/sweep.h"
#include "duet/input_error.h"
#include "duet/io.h"
#include "slurm_process.h"

namespace duet::experiments {

namespace fs = std::filesystem;
using slurm_detail::capture;
using slurm_detail::firstLine;

namespace {

// The defaults (docs/cluster.md "Defaults" has the same reasons and the measurements).
/// Wall time per second of trial.duration_s, s: `duet protocol --participants 1 --jobs 1
/// --no-report` ran 13 trials of 30 s in 74 s on this project's 2-core machine (0.19 s/s,
/// holds and the model's load included, with other builds running beside it).
constexpr double kWallPerTrialSecond = 0.2;
/// A task's target length, s: long against Slurm's cost per task (scheduling and launch, about
/// 1 s here, and the model's load) and short enough that a preempted task loses little.
constexpr double kTaskTarget_s = 600;
/// Time limit over the estimate: a cluster core may be slower and shared; a task past its
/// limit is killed (its finished points stay, the rerun redoes the rest), a generous limit only
/// makes backfill later.
constexpr double kTimeMargin = 4;
constexpr int kMinTime_min = 10;  ///< Slurm's limits are minutes; below 10 min nothing is gained
/// Peak RSS 64 MB of a point (/usr/bin/time -v duet sweep, one HW+SC point of 30 s: 64228 kB),
/// the parent and its one child each: 128 MB, times 4 for longer trials' recordings and other
/// configurations. Slurm with cgroups kills a task that passes it.
constexpr const char* kDefaultMem = "512M";
/// Slurm's default MaxArraySize is 1001: task ids 0..1000.
constexpr int kMaxTasks = 1000;

std::string quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string joinCommand(const std::vector<std::string>& argv) {
  std::string s;
  for (const auto& a : argv) s += (s.empty() ? "" : " ") + quote(a);
  return s;
}

std::string formatTime(int minutes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%d-%02d:%02d:00", minutes / 1440, minutes / 60 % 24, minutes % 60);
  return buf;
}

/// "0-3,5,7-8": ids sorted and unique.
std::string arraySpec(const std::vector<int>& ids) {
  std::string s;
  for (std::size_t i = 0; i < ids.size();) {
    std::size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(ids[i]) + (j > i ? "-" + std::to_string(ids[j]) : "");
    i = j + 1;
  }
  return s;
}

/// The recorded jobs of DIR/slurm/jobs.tsv: "array ID N" and "merge ID" lines.
struct Recorded {
  std::vector<std::pair<std::string, int>> arrays;
  std::vector<std::string> merges;
};

Recorded readRecorded(const fs::path& file) {
  Recorded r;
  std::ifstream in(file);
  std::string kind, id;
  for (std::string line; std::getline(in, line);) {
    std::stringstream ss(line);
    int n = 0;
    if (!(ss >> kind >> id)) continue;
    if (kind == "array" && ss >> n) r.arrays.emplace_back(id, n);
    if (kind == "merge") r.merges.push_back(id);
  }
  return r;
}

/// The task ids of array job `id` still queued or running (squeue -r lists them one a line).
std::set<int> activeTasks(const std::string& id) {
  std::set<int> out;
  const auto c = capture({"squeue", "-h", "-r", "-j", id, "-o", "%K %T"});
  if (c.code != 0) return out;
  std::stringstream ss(c.out);
  std::string task, state;
  while (ss >> task >> state)
    if (!slurm_detail::jobStateEnded(state) && std::isdigit(static_cast<unsigned char>(task[0])))
      out.insert(std::stoi(task));
  return out;
}

std::string submit(const fs::path& script) {
  const auto c = capture({"sbatch", "--parsable", script.string()});
  if (c.code != 0)
    throw std::runtime_error("sbatch " + script.string() + ": " + firstLine(c.err.empty() ? c.out : c.err));
  const std::string id = firstLine(c.out).substr(0, firstLine(c.out).find(';'));  // "ID" or "ID;CLUSTER"
  if (id.empty()) throw std::runtime_error("sbatch " + script.string() + " printed no job id");
  return id;
}

std::string header(const SlurmWork& w, const SlurmOptions& o, const std::string& name) {
  std::ostringstream s;
  s << "#SBATCH --job-name=" << name << "\n"
    << "# One process on one core: a task runs its points one after another (--jobs 1).\n"
    << "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --mem=" << o.mem << "\n#SBATCH --time=" << o.time << "\n";
  if (!o.partition.empty()) s << "#SBATCH --partition=" << o.partition << "\n";
  if (!o.account.empty()) s << "#SBATCH --account=" << o.account << "\n";
  s << "#SBATCH --chdir=" << w.dir << "\n";
  return s.str();
}

}  // namespace

void SlurmOptions::validate() const {
  static const std::regex time_re(R"(^(\d+-)?\d+(:\d{1,2}){0,2}$)"), mem_re(R"(^\d+[KMGT]?$)");
  if (!time.empty() && !std::regex_match(time, time_re))
    failInput("--time", "'" + time + "' is not a Slurm time (MM, HH:MM:SS or D-HH:MM:SS)");
  if (!mem.empty() && !std::regex_match(mem, mem_re)) failInput("--mem", "'" + mem + "' is not a size like 512M or 2G");
  if (tasks < 0 || tasks > kMaxTasks) failInput("--tasks", std::to_string(tasks) + " must be in 1.." + std::to_string(kMaxTasks));
  if (throttle < 0) failInput("--array-throttle", std::to_string(throttle) + " must be >= 1");
}

std::string arrayScript(const SlurmWork& w, const SlurmOptions& o, int tasks, const std::string& array_spec) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# duet " << w.kind << " as a Slurm job array, written by `duet " << w.kind << " --slurm` (docs/cluster.md).\n"
    << "# Task i runs the ordinary shard i/" << tasks << " into " << w.dir << ": it skips what is\n"
    << "# finished there, so a requeued or resubmitted task runs only what is missing.\n"
    << header(w, o, "duet-" + w.kind)
    << "# The shards that hold missing points" << (o.throttle ? ", at most " + std::to_string(o.throttle) + " at once" : "")
    << ".\n#SBATCH --array=" << array_spec << (o.throttle ? "%" + std::to_string(o.throttle) : "") << "\n"
    << "# Preempted or its node failed: Slurm runs the task again, and it resumes.\n#SBATCH --requeue\n"
    << "#SBATCH --open-mode=append\n#SBATCH --output=" << w.dir << "/slurm/logs/array-%A_%a.out\n"
    << "set -eu\n"
    << "exec " << joinCommand(w.shard_command) << " --shard \"${SLURM_ARRAY_TASK_ID}/" << tasks << "\"\n";
  return s.str();
}

std::string mergeScript(const SlurmWork& w, const SlurmOptions& o, const std::vector<std::string>& after) {
  std::string dep;
  for (const auto& id : after) dep += ":" + id;
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# The tables of " << w.dir << " rebuilt from the finished points once the array\n"
    << "# has ended (afterany: also when tasks failed), with a line per point still missing;\n"
    << "# exit 1 while any is. Written by `duet " << w.kind << " --slurm` (docs/cluster.md).\n"
    << header(w, o, "duet-" + w.kind + "-merge") << "#SBATCH --dependency=afterany" << dep << "\n"
    << "#SBATCH --open-mode=append\n#SBATCH --output=" << w.dir << "/slurm/logs/merge-%j.out\n"
    << "set -eu\n"
    << "exec " << joinCommand(w.merge_command) << "\n";
  return s.str();
}

SlurmSubmission submitToSlurm(const SlurmWork& work, const SlurmOptions& given) {
  requireSbatch();
  given.validate();
  const fs::path dir(work.dir), slurm_dir = dir / "slurm";
  const FolderLock lock(work.dir, FolderLock::Mode::shared);  // no whole local run meanwhile
  removeStaleTemporaries(work.dir);
  const FolderStatus st = folderStatus(work.dir);
  const int units = int(st.units.size());

  // Units an earlier array still covers (its task queued or running) are not sent again.
  Recorded rec = readRecorded(slurm_dir / "jobs.tsv");
  SlurmSubmission sub;
  std::set<int> covered;
  for (const auto& [id, n] : rec.arrays) {
    const auto active = activeTasks(id);
    if (active.empty()) continue;
    sub.still_active.push_back(id);
    for (const auto& u : st.units)
      if (active.count(u.index % n)) covered.insert(u.index);
  }
  std::vector<int> missing;
  for (const auto& u : st.units)
    if (u.state == UnitStatus::State::missing && !covered.count(u.index)) missing.push_back(u.index);
  sub.missing = int(missing.size());

  // N: tasks of about kTaskTarget_s each, unless given.
  const double unit_wall_s = std::max(1.0, work.longest_trial_s * kWallPerTrialSecond);
  sub.tasks = given.tasks ? given.tasks
                          : std::clamp(int(std::ceil(units * unit_wall_s / kTaskTarget_s)), 1, std::max(1, std::min(units, kMaxTasks)));
  SlurmOptions o = given;
  const int per_task = (units + sub.tasks - 1) / sub.tasks;
  if (o.time.empty())
    o.time = formatTime(std::max(kMinTime_min, int(std::ceil(per_task * unit_wall_s * kTimeMargin / 60))));
  if (o.mem.empty()) o.mem = kDefaultMem;
  sub.time = o.time, sub.mem = o.mem;
  if (missing.empty()) return sub;

  std::set<int> shard_ids;
  for (int i : missing) shard_ids.insert(i % sub.tasks);
  sub.submitted.assign(shard_ids.begin(), shard_ids.end());
  fs::create_directories(slurm_dir / "logs");
  const fs::path array_file = slurm_dir / "array.sbatch", merge_file = slurm_dir / "merge.sbatch";
  writeSharedFile(array_file.string(), arrayScript(work, o, sub.tasks, arraySpec(sub.submitted)));
  sub.array_job = submit(array_file);
  appendToFile(slurm_dir / "jobs.tsv", "array " + sub.array_job + " " + std::to_string(sub.tasks) + "\n");
  // The merge waits for every array still active; the merges that waited before are superseded.
  std::vector<std::string> after = sub.still_active;
  after.push_back(sub.array_job);
  for (const auto& m : rec.merges)
    if (slurmJobActive(m).value_or(false)) capture({"scancel", m});
  writeSharedFile(merge_file.string(), mergeScript(work, o, after));
  sub.merge_job = submit(merge_file);
  appendToFile(slurm_dir / "jobs.tsv", "merge " + sub.merge_job + "\n");
  return sub;
}

}  // namespace duet::experiments
