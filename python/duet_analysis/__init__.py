"""duet_analysis: duet's output folders as pandas DataFrames with units, and the study's analyses
(method.md section 6) on duet protocol output.

    import duet_analysis as da
    trial = da.load_trial("/tmp/t")                  # trial.timeseries, .events, .steps (DataFrames)
    trial.timeseries.attrs["units"]["left_ft_fx"]    # "N" (columns.json: unit, frame, meaning)
    sweep = da.load_sweep("/tmp/sweep")              # sweep.table, sweep.point(i)
    proto = da.load_protocol("/tmp/proto")          # or da.combine([dir1, dir2, ...])
    res = da.analyse(proto)                          # a JSON-able dict of every table
    da.write_report(proto, "/tmp/proto")             # report.md, report.json, figures

    import duet_analysis.plots as plots              # duet plot's figures (docs/figures.md)
    fig = plots.hand_forces(trial)                   # a matplotlib Figure; plots.save(fig, dir, name)

The statistics are scipy's and statsmodels' (no hand-written distributions); see README.md.
"""

from .load import (AnalysisInputError, Protocol, combine, load_protocol, REQUIRED_TRIAL_COLUMNS,
                   REQUIRED_PARTICIPANT_COLUMNS)
from .folders import Sweep, Trial, load_sweep, load_trial
from .stats import (benjamini_hochberg, bootstrap_mean_ci, chisquare_uniform, one_way_anova,
                    paired_posthoc, pearson, rm_anova)
from .analyses import analyse


def write_report(proto, out_dir, **kwargs):
    """report.write_report (imported on use, so `python3 -m duet_analysis.report` runs cleanly)."""
    from .report import write_report as _write_report
    return _write_report(proto, out_dir, **kwargs)


__all__ = [
    "AnalysisInputError", "Protocol", "combine", "load_protocol", "Trial", "Sweep", "load_trial", "load_sweep", "REQUIRED_TRIAL_COLUMNS",
    "REQUIRED_PARTICIPANT_COLUMNS", "benjamini_hochberg", "bootstrap_mean_ci", "chisquare_uniform",
    "one_way_anova", "paired_posthoc", "pearson", "rm_anova", "analyse", "write_report",
]
