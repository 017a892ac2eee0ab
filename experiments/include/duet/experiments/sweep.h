#pragma once
// Parameter sweeps over any configuration key (config.h), run in parallel child processes,
// resumable (each point's folder appears atomically; a rerun skips finished points) and
// shardable. DIR/sweep.csv is rebuilt from the finished points only, so its content depends on
// which points exist, never on how or when they ran.

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "duet/experiments/metrics.h"
#include "duet/experiments/trial.h"
#include "duet/robot/robot.h"

namespace duet::experiments {

/// One grid axis "KEY=LO:HI:N": N values LO + i (HI - LO) / (N - 1) (N = 1: LO).
struct GridAxis {
  std::string key;
  double lo = 0, hi = 0;
  int n = 1;
  std::vector<std::string> values() const;  ///< as the text given to applySetting
};
/// @throws duet::InputError ("--grid: 'SPEC' ...") for a malformed spec, N < 1 or non-finite bounds.
GridAxis parseGridAxis(const std::string& spec);

struct Shard {
  int index = 0, count = 1;  ///< this shard runs the points with point % count == index
};
/// "I/N" with 0 <= I < N. @throws duet::InputError naming --shard.
Shard parseShard(const std::string& spec);

/// Runs tasks in forked child processes, at most `jobs` at once (the parent only waits). A
/// child's return value is its exit status; an exception in it exits 1 (2 for InputError). The
/// children die with the parent (PR_SET_PDEATHSIG). `progress(done, total, running)` after each
/// change. Returns the exit statuses in task order.
std::vector<int> runInChildren(const std::vector<std::function<int()>>& tasks, int jobs,
                               const std::function<void(int, int, int)>& progress = {});

/// Writes `dir` atomically: `fill` writes into a fresh sibling temporary directory, which is
/// then renamed to `dir`. Returns false (and removes the temporary) if `dir` appeared meanwhile.
bool writeDirectoryAtomically(const std::string& dir, const std::function<void(const std::string&)>& fill);

struct SweepSpec {
  std::string signals;
  std::vector<GridAxis> grid;
  std::string config_file;
  std::vector<std::string> sets;
  int jobs = 1;
  Shard shard;
  std::string out;
};

struct SweepPoint {
  int index = 0;
  std::string name;  ///< "point_0007"
  std::vector<std::pair<std::string, std::string>> values;  ///< grid KEY, VALUE
  TrialParams params;
};

/// Every point of the grid (first axis slowest), each checked. @throws duet::InputError.
std::vector<SweepPoint> expandSweep(const SweepSpec& spec);

struct SweepReport {
  int total = 0;      ///< points in the grid
  int in_shard = 0;   ///< of those, this shard's
  int skipped = 0;    ///< already finished
  int ran = 0, failed = 0;
  int finished = 0;   ///< folders present at the end (any shard)
};

/// Runs the shard's missing points and rewrites DIR/sweep.csv. DIR/sweep.json records the
/// sweep's definition; a DIR holding a different sweep is an InputError.
SweepReport runSweep(std::shared_ptr<const robot::RobotModel> model, const SweepSpec& spec,
                     const std::function<void(int, int, int)>& progress = {});

/// The sweep definition a folder records (DIR/sweep.json), to compare with the one asked for.
/// @throws duet::InputError naming the file when it is not JSON.
nlohmann::json readSweepDefinition(const std::string& path);
/// A finished point's metrics (POINT/metrics.json "metrics"), flattened as flattenMetrics.
/// @throws duet::InputError naming the file when it is not such a file.
std::vector<std::pair<std::string, std::string>> readPointMetrics(const std::string& path);

/// DIR/sweep.csv from the finished point folders: point, the grid keys, then the metrics.
void writeSweepCsv(const std::string& dir, const std::vector<SweepPoint>& points);

}  // namespace duet::experiments
