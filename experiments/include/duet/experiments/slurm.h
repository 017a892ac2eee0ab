#pragma once
// Sweeps and protocols on a Slurm cluster (docs/cluster.md): a job array whose task i runs the
// ordinary shard i/N into the folder, and a merge job after it that rebuilds the tables. Nothing
// is scheduled inside a job: the array task is a shard, and resuming is the shard's own skipping
// of finished points. Also the folder's status (duet status) from its definition alone.

#include <optional>
#include <string>
#include <vector>

namespace duet::experiments {

/// One unit of work of a sweep or protocol folder (a point, or a distinct trial under runs/).
struct UnitStatus {
  enum class State { finished, running, missing };
  int index = 0;        ///< the shard of the unit is index % N
  std::string name;     ///< "point_0007", "run_0003_HW-SC"
  std::string folder;   ///< where it appears when finished
  State state = State::missing;
  std::string owner;    ///< running: TemporaryOwner::describe() of its temporary
};

struct FolderStatus {
  std::string kind;  ///< "sweep" or "protocol"
  std::string dir;
  std::vector<UnitStatus> units;
  int count(UnitStatus::State s) const;
};

/// The units of DIR from DIR/sweep.json or DIR/protocol.json and what became of each: finished
/// (its metrics.json is there), running (a temporary whose owner is alive), missing.
/// @throws duet::InputError naming DIR when it is neither.
FolderStatus folderStatus(const std::string& dir);

/// The path of `program` on PATH, or "" when it is not there.
std::string findOnPath(const std::string& program);
/// @throws duet::InputError ("--slurm: sbatch is not on PATH ...") without sbatch.
void requireSbatch();

/// Whether Slurm job `job` (an id as in $SLURM_JOB_ID) is still queued or running, by squeue;
/// nullopt when squeue is missing or cannot reach the controller.
std::optional<bool> slurmJobActive(const std::string& job);

/// sbatch's resources. Empty or 0: the defaults of slurm.cpp (each with its reason).
struct SlurmOptions {
  std::string partition, account;  ///< empty: the cluster's default partition, the user's default account
  std::string time;   ///< a Slurm time limit per task: "MM", "HH:MM:SS" or "D-HH:MM:SS"
  std::string mem;    ///< memory per task: "512M", "2G"
  int tasks = 0;      ///< N, the array's size (0: tasks of about 10 min each)
  int throttle = 0;   ///< K of --array=...%K: tasks running at once (0: no limit)
  /// @throws duet::InputError naming --time, --mem, --tasks or --array-throttle.
  void validate() const;
};

/// What to submit: the command of one shard and of the merge, already checked and with DIR
/// prepared (its definition written), so a task can only fail for reasons of its own.
struct SlurmWork {
  std::string dir;   ///< absolute
  std::string kind;  ///< "sweep" or "protocol"
  /// duet's argv for a shard, without --shard (the script adds "--shard $SLURM_ARRAY_TASK_ID/N").
  std::vector<std::string> shard_command;
  std::vector<std::string> merge_command;  ///< duet's argv that rebuilds the tables
  double longest_trial_s = 0;  ///< the longest trial's stepping time (trial.duration_s), s
};

struct SlurmSubmission {
  std::string array_job, merge_job;  ///< empty: nothing submitted
  int tasks = 0;                     ///< N
  std::vector<int> submitted;        ///< the array's task ids (shards holding missing units)
  int missing = 0;                   ///< units neither finished, running nor queued before
  std::vector<std::string> still_active;  ///< earlier array jobs still queued or running
  std::string time, mem;             ///< as written to the scripts
};

/// Writes DIR/slurm/array.sbatch (only the shards with missing units) and DIR/slurm/merge.sbatch
/// (afterany the array and any earlier array still active, whose superseded merge job it
/// cancels), submits both with `sbatch --parsable` and records the ids in DIR/slurm/jobs.tsv.
/// Submits nothing when nothing is missing. @throws duet::InputError (no sbatch, bad options),
/// std::runtime_error (sbatch refused: its message).
SlurmSubmission submitToSlurm(const SlurmWork& work, const SlurmOptions& options);

/// The scripts' text (for the tests and docs): `array_spec` as in --array=.
std::string arrayScript(const SlurmWork& work, const SlurmOptions& resolved, int tasks, const std::string& array_spec);
std::string mergeScript(const SlurmWork& work, const SlurmOptions& resolved, const std::vector<std::string>& after);

}  // namespace duet::experiments
