#pragma once
// Parameter sweeps over any configuration key (config.h), run in parallel child processes,
// resumable (each point's folder appears atomically; a rerun skips finished points) and
// shardable. DIR/sweep.csv is rebuilt from the finished points only, so its content depends on
// which points exist, never on how or when they ran.

#include <functional>
#include <memory>
#include <optional>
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
/// child's return value is its exit status; an exception in it exits 1 (2 for InputError; an
/// OutputError, a full disk, prints its one line and exits 1). The children die with the parent
/// (PR_SET_PDEATHSIG). `progress(done, total, running)` after each change. Returns the exit
/// statuses in task order. Inside an InterruptScope (interrupt.h): on SIGINT or SIGTERM it starts
/// no more tasks, passes the signal on to the running children, waits for them (a child's trial
/// stops at its next control period and removes its temporary) and throws Interrupted.
std::vector<int> runInChildren(const std::vector<std::function<int()>>& tasks, int jobs,
                               const std::function<void(int, int, int)>& progress = {});

/// Writes `dir` atomically: `fill` writes into a fresh sibling temporary directory, which is
/// then renamed to `dir`. Returns false (and removes the temporary) if `dir` appeared meanwhile.
/// The temporary is named temporaryName(dir) so that others can tell whether its owner lives.
bool writeDirectoryAtomically(const std::string& dir, const std::function<void(const std::string&)>& fill);

/// Writes `path` through a temporary named temporaryName(path) and a rename, so that concurrent
/// writers of the same table (array tasks) each replace it whole and never share a temporary.
/// @throws OutputError (io.h) naming the file and the reason; `path` stays as it was.
void writeSharedFile(const std::string& path, const std::string& text);

/// The owner of a temporary file or folder, recorded in its name: ".NAME.tmp~HOST~PID~JOB"
/// (JOB: $SLURM_JOB_ID, empty outside Slurm). A pid alone cannot tell on a cluster, where the
/// folder is shared by processes on several nodes.
struct TemporaryOwner {
  std::string target;  ///< NAME: what the temporary becomes
  std::string host, job;
  long pid = 0;
  std::string describe() const;  ///< "host H, pid P[, job J]"
};
/// The sibling temporary of `path` owned by this process.
std::string temporaryName(const std::string& path);
/// The owner recorded in a directory entry's name; nullopt for anything else.
std::optional<TemporaryOwner> parseTemporaryName(const std::string& filename);
/// Whether `pid` names a running process on this host: not a zombie, which kill(pid, 0) still
/// reaches (a killed child an init in a container does not reap).
bool processRunning(long pid);
/// Whether the owner may still be writing: its Slurm job is still queued or running (squeue),
/// or it is this host's live process. A process on another host with no job cannot be asked,
/// and counts as alive (its temporary is left alone).
bool temporaryOwnerAlive(const TemporaryOwner& owner);
/// Removes the temporaries in `dir` whose owner is dead (leftovers of killed runs).
void removeStaleTemporaries(const std::string& dir);

/// Keeps two runs on one folder apart with flock(2) on DIR/.lock, held until destruction (the
/// parent holds it; its children inherit it). A whole run (shard 0/1) takes it exclusively; a
/// shard, a merge or a submission to Slurm shares it, and a shard takes DIR/.lock.I-of-N
/// exclusively too, so array tasks run side by side but never twice the same shard, and never
/// beside a whole run. @throws duet::InputError naming --out and the folder when it is taken.
class FolderLock {
 public:
  enum class Mode { whole, shard, shared };
  FolderLock(const std::string& dir, Mode mode, const Shard& shard = {});
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::vector<int> fds_;
};
/// The mode for a run of `shard`: whole for 0/1, else shard.
FolderLock::Mode lockModeFor(const Shard& shard);

/// Creates the output folder `out` (and its parents). @throws duet::InputError naming --out if
/// it is not a directory, cannot be created or is not writable.
void createOutputFolder(const std::string& out);
/// Whether `dir` holds nothing but FolderLock's files (a folder a refused or new run made).
bool holdsOnlyLocks(const std::string& dir);

struct SweepSpec {
  std::string signals;
  std::vector<GridAxis> grid;
  std::string config_file;
  std::vector<std::string> sets;
  int jobs = 1;
  Shard shard;
  std::string out;
  bool merge_only = false;  ///< run nothing: rebuild sweep.csv from the finished points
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
  std::vector<std::string> missing;  ///< points not finished at the end (any shard)
};

/// Checks the sweep, creates DIR and writes DIR/sweep.json (the definition) unless there;
/// returns the points. A DIR holding a different sweep, or something else, is an InputError.
std::vector<SweepPoint> prepareSweep(const SweepSpec& spec);

/// Runs the shard's missing points (none with merge_only) and rewrites DIR/sweep.csv, holding
/// DIR's FolderLock. prepareSweep() first.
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
