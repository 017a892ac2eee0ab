#pragma once
// Running Slurm's client programs (squeue, sbatch, scancel) and reading what they print.

#include <string>
#include <vector>

namespace duet::experiments::slurm_detail {

struct Captured {
  int code = -1;  ///< exit status; 127 when the program could not be run
  std::string out, err;
};

/// Runs argv[0] (searched on PATH) with stdin from /dev/null; stdout and stderr captured.
Captured capture(const std::vector<std::string>& argv);

/// Whether a job state that squeue prints is final (squeue(1) JOB STATE CODES): the job will not
/// run (again) by itself.
bool jobStateEnded(const std::string& state);

/// The first line of `text` (for one-line messages).
std::string firstLine(const std::string& text);

}  // namespace duet::experiments::slurm_detail
