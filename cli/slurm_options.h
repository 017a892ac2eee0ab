#pragma once
// The options that duet sweep and duet protocol share for Slurm (--slurm, docs/cluster.md), the
// command line that the array's tasks and the merge job run, and the submission's report.

#include <CLI/CLI.hpp>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "duet/experiments/slurm.h"
#include "duet/io.h"

namespace duet::cli {

struct SlurmCliOptions {
  bool slurm = false;
  experiments::SlurmOptions options;
};

inline void addSlurmOptions(CLI::App* cmd, const std::shared_ptr<SlurmCliOptions>& o) {
  cmd->add_flag("--slurm", o->slurm, "submit a job array (task i = shard i/N) and a merge job with sbatch, and return");
  cmd->add_option("--partition", o->options.partition, "--slurm: the partition (default: the cluster's)");
  cmd->add_option("--time", o->options.time, "--slurm: time limit per task (default: from the measured trial time)");
  cmd->add_option("--mem", o->options.mem, "--slurm: memory per task, e.g. 512M (default: from the measured peak)");
  cmd->add_option("--tasks", o->options.tasks, "--slurm: N, the array's size (default: tasks of about 10 min)");
  cmd->add_option("--array-throttle", o->options.throttle, "--slurm: K, tasks running at once (default: no limit)");
  cmd->add_option("--account", o->options.account, "--slurm: the account to charge (default: yours)");
}

/// An absolute path for the jobs, which may start in another folder.
inline std::string absolutePath(const std::string& p) {
  return p.empty() ? p : std::filesystem::absolute(p).lexically_normal().string();
}

/// This executable's path, for the job scripts.
inline std::string selfExecutable() {
  std::error_code ec;
  const auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("duet") : p.string();
}

/// A number as the command line gives it back exactly: the fewest of 15..17 significant digits
/// that read back to the same double (0.3, not 0.29999999999999999).
inline std::string exactNumber(double v) {
  for (int digits = 15; digits < 17; ++digits) {
    const std::string s = formatSignificant(v, digits);
    if (std::stod(s) == v) return s;
  }
  return formatSignificant(v, 17);
}

/// Submits `work` and prints the job ids (or that nothing is missing). Returns the exit code.
inline int submitAndReport(const experiments::SlurmWork& work, const experiments::SlurmOptions& options,
                           const std::function<int()>& merge_here) {
  const auto sub = experiments::submitToSlurm(work, options);
  const std::string what = work.kind == "sweep" ? "points" : "runs";
  if (sub.array_job.empty()) {
    if (!sub.still_active.empty()) {
      std::cout << "slurm: nothing to submit: the missing " << what << " are all in array job "
                << sub.still_active.front() << " (still queued or running); duet status " << work.dir << "\n";
      return 0;
    }
    std::cout << "slurm: nothing to submit: every one of the " << what << " is finished; the tables here:\n";
    return merge_here();
  }
  std::cout << "slurm: array job " << sub.array_job << " (" << sub.submitted.size() << " of " << sub.tasks
            << " tasks, " << sub.missing << " " << what << " missing; --time " << sub.time << ", --mem " << sub.mem
            << "), merge job " << sub.merge_job << " after it; duet status " << work.dir << "\n";
  return 0;
}

}  // namespace duet::cli
