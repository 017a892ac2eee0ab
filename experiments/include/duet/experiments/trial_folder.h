#pragma once
// A trial folder (docs/outputs.md): one trial run with its robot frames recorded, its metrics
// computed, and its files written (summary.json, config.yaml, timeseries.csv, columns.json,
// events.csv, steps.csv, metrics.json). duet trial, walk, render, sweep and protocol all make
// their trials' folders this way. And the --out rule of the commands that write one folder.

#include <nlohmann/json.hpp>

#include <functional>
#include <memory>
#include <string>

#include "duet/experiments/metrics.h"
#include "duet/experiments/trial.h"

namespace duet::experiments {

struct TrialRecord {
  TrialResult result;  ///< with its comfort and confidence proxies set from `metrics`
  TrialMetrics metrics;
};

/// Runs `p` (built by buildTrialParams) and writes its folder `dir` (created). `metrics_extra`
/// (an object) is merged into metrics.json beside "metrics". @throws duet::InputError.
TrialRecord runTrialFolder(std::shared_ptr<const robot::RobotModel> model, TrialParams p, const std::string& dir,
                           const nlohmann::json& metrics_extra = {},
                           const std::function<void(double)>& progress = {});

/// Writes the trial folder's files into `dir` (created); metrics.json only with `metrics`
/// (`metrics_extra` merged beside its "metrics"); summary.json's provenance names `model`'s
/// file and hash (null model: null).
void writeTrialFolder(const TrialResult& r, const TrialParams& p, const robot::RobotModel* model,
                      const TrialMetrics* metrics, const nlohmann::json& metrics_extra, const std::string& dir);

/// config.yaml: every key of `p` as resolvedConfig writes it, one `key: value` line each (what
/// --config reads back), after a comment naming the signals.
std::string formatConfigYaml(const TrialParams& p);

/// The --out rule of trial, walk, render and plot, checked before any work: `dir` must be
/// writable (requireWritableOutput) and absent or empty, unless `force`.
/// @throws duet::InputError("--out: 'DIR' is not empty (--force replaces it)").
void requireOutputFolder(const std::string& dir, bool force);

/// Makes `dir` by `fill(tmp)` writing into a fresh temporary sibling (".NAME.tmp.PID"), then
/// putting it in place: renamed onto an absent or empty `dir`; with `force`, swapped with a
/// non-empty one (renameat2 RENAME_EXCHANGE: readers see the old folder or the new, never a
/// mix or none) and the old removed, so that no file of an earlier run stays. A failed `fill`
/// leaves `dir` as it was. Inside, SIGINT and SIGTERM stop the run (InterruptScope, interrupt.h):
/// tmp is removed and Interrupted("interrupted by SIGINT: nothing written to DIR; ...") thrown.
/// The temporaries of killed earlier runs (their PID gone) are removed first. @throws duet::InputError as requireOutputFolder when `dir` became
/// non-empty meanwhile without `force`.
void replaceFolder(const std::string& dir, bool force, const std::function<void(const std::string& tmp)>& fill);

}  // namespace duet::experiments
