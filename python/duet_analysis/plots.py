"""The figures of `duet plot` (docs/figures.md): one function per figure, each drawing a
matplotlib Figure from the loaders' DataFrames (folders.py, load.py) and returning it unsaved.

    import duet_analysis.plots as plots
    trial = plots.load_trial("out/trial")
    with plots.style():
        fig = plots.hand_forces(trial)
        plots.save(fig, "out/trial", "hand_forces")   # hand_forces.png and .pdf

Trial figures shade the robot's cue windows (cue onset to the step's measured landing: the cue
holds "for the step's duration", robot/leading.h) and mark the robot's and the follower's step
windows (lift-off to landing) as bands along the top of each panel, all from steps.csv; their
titles name the signals, the seed and the partner from summary.json. Units and frames on the axes
are columns.json's (sweep and protocol tables: units.py's, from the names).

Every function raises AnalysisInputError (one line naming the file and the column) when a column
it draws is missing. Figures are written with figures.py's style and metadata: the same folder
gives the same PNG and PDF bytes.
"""

from __future__ import annotations

import contextlib
import json
import os
import sys
from dataclasses import dataclass, field
from typing import Callable, Dict, Iterable, List, Optional

import matplotlib

matplotlib.use("Agg")
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from . import figures  # noqa: E402
from .folders import Sweep, Trial, load_sweep, load_trial  # noqa: E402
from .load import AnalysisInputError, Protocol, load_protocol  # noqa: E402

# Shading: cue windows span the panel; step windows are bands at the top (robot above follower).
CUE_COLOUR, ROBOT_COLOUR, FOLLOWER_COLOUR = "#fdd0a2", "#3182bd", "#31a354"
ROBOT_BAND, FOLLOWER_BAND = (0.94, 1.0), (0.88, 0.94)  # axes fraction (y)
SIDE_COLOURS = {"left": "#1f77b4", "right": "#d62728"}

# The sweep metrics drawn when sweep.csv has them with a value at some point (docs/metrics.md).
SWEEP_METRICS = ["peak_force_N", "comfort_proxy", "confidence_proxy", "cue_direction_agreement",
                 "cue_lead_time_s", "robot_hand_jerk_rms_m_s3", "work_on_human_J", "min_zmp_margin_m",
                 "min_feet_distance_m"]


@contextlib.contextmanager
def style(overrides: Optional[Dict] = None):
    """figures.py's rcParams (the report's), with `overrides` on top, for drawing and saving."""
    with matplotlib.rc_context({**figures.STYLE, **(overrides or {})}):
        yield


def save(fig: Figure, out_dir: str, name: str) -> List[str]:
    """Writes out_dir/NAME.png and NAME.pdf (each under a temporary name, then renamed);
    returns their paths."""
    return [os.path.join(out_dir, f) for f in figures._save(fig, out_dir, name)]


# --- helpers -----------------------------------------------------------------------------------

def _need(df: pd.DataFrame, path: str, columns: Iterable[str]) -> None:
    for c in columns:
        if c not in df.columns:
            raise AnalysisInputError(f"{path}: column '{c}': missing column")


def _ts_path(trial: Trial) -> str:
    return os.path.join(trial.dir, "timeseries.csv")


def _steps_path(trial: Trial) -> str:
    return os.path.join(trial.dir, "steps.csv")


def has_follower(trial: Trial) -> bool:
    """The trial ran with the follower (summary.json partner 'human' and its columns written)."""
    return trial.summary.get("partner") == "human" and "human_com_x" in trial.timeseries.columns


def _label(df: pd.DataFrame, column: str, what: str) -> str:
    """'what (unit, frame)' from columns.json's entries attached to df."""
    unit = df.attrs.get("units", {}).get(column)
    frame = df.attrs.get("frames", {}).get(column)
    inside = ", ".join(x for x in (unit, frame) if x and x != "-")
    return f"{what} ({inside})" if inside else what


def trial_title(trial: Trial, what: str) -> str:
    """'WHAT: signals S, seed N, with the follower | robot alone' from summary.json."""
    partner = "with the follower" if trial.summary.get("partner") == "human" else "robot alone"
    return f"{what}: signals {trial.summary.get('signals')}, seed {trial.summary.get('seed')}, {partner}"


def _end_time(trial: Trial) -> float:
    return float(trial.timeseries["t"].iloc[-1]) if len(trial.timeseries) else 0.0


def windows(trial: Trial) -> Dict[str, List[tuple]]:
    """steps.csv's windows as (t0, t1) in s: 'cue' (cue onset to the robot's landing), 'robot_step'
    (lift-off to landing), 'follower_step' (the answering step's lift-off to landing). A window
    still open when the trial ended runs to its last sample."""
    s = trial.steps
    _need(s, _steps_path(trial), ["cue_onset_t", "liftoff_t", "landing_t", "follower_liftoff_t",
                                  "follower_landing_t"])
    end = _end_time(trial)
    out: Dict[str, List[tuple]] = {}
    for kind, start, stop in (("cue", "cue_onset_t", "landing_t"), ("robot_step", "liftoff_t", "landing_t"),
                              ("follower_step", "follower_liftoff_t", "follower_landing_t")):
        out[kind] = [(float(a), float(b) if pd.notna(b) else end)
                     for a, b in zip(s[start], s[stop]) if pd.notna(a)]
    return out


def _shade(ax, trial: Trial, wins: Dict[str, List[tuple]]) -> None:
    """Cue windows over the whole panel, step windows as bands at its top; speech onsets dotted."""
    tr = ax.get_xaxis_transform()  # x in data (s), y in axes fraction
    for t0, t1 in wins["cue"]:
        ax.add_patch(Rectangle((t0, 0), t1 - t0, 1, transform=tr, color=CUE_COLOUR, alpha=0.5, lw=0,
                               zorder=0, gid="cue"))
    for kind, colour, (y0, y1) in (("robot_step", ROBOT_COLOUR, ROBOT_BAND),
                                   ("follower_step", FOLLOWER_COLOUR, FOLLOWER_BAND)):
        for t0, t1 in wins[kind]:
            ax.add_patch(Rectangle((t0, y0), t1 - t0, y1 - y0, transform=tr, color=colour, alpha=0.7, lw=0,
                                   zorder=1, gid=kind))
    if "speech_onset_t" in trial.steps.columns:
        for t in trial.steps["speech_onset_t"].dropna():
            ax.axvline(float(t), color="grey", ls=":", lw=0.8, gid="speech")


def _legend(ax, trial: Trial) -> None:
    """The panel's own lines and the shading's meaning, in one row above the panel."""
    handles, _ = ax.get_legend_handles_labels()
    handles += [Patch(color=CUE_COLOUR, alpha=0.5, label="robot cue"),
                Patch(color=ROBOT_COLOUR, alpha=0.7, label="robot step")]
    if has_follower(trial):
        handles.append(Patch(color=FOLLOWER_COLOUR, alpha=0.7, label="follower's step"))
    if "speech_onset_t" in trial.steps.columns and trial.steps["speech_onset_t"].notna().any():
        handles.append(Line2D([], [], color="grey", ls=":", label="speech onset"))
    ax.legend(handles=handles, loc="lower left", bbox_to_anchor=(0, 1.12), ncol=3, fontsize=7, frameon=False)


def _series(ax, trial: Trial, column: str, label: str, colour: str, ls: str = "-") -> None:
    ts = trial.timeseries
    ax.plot(ts["t"].to_numpy(), ts[column].to_numpy(), color=colour, ls=ls, lw=1.0, label=label, gid=column)


# --- trial figures -----------------------------------------------------------------------------

def _both_hands(axes_xyz, trial: Trial, pattern: str, quantity: str) -> None:
    """The left and right hands' x, y, z columns of `pattern` ("{side}...{a}"), one axis each,
    labelled quantity + axis with the column's unit."""
    for ax, a in zip(axes_xyz, "xyz"):
        for side in ("left", "right"):
            _series(ax, trial, pattern.format(side=side, a=a), f"{side} hand", SIDE_COLOURS[side])
        ax.set_ylabel(_label(trial.timeseries, pattern.format(side="left", a=a), f"{quantity}{a}"))


def hand_forces(trial: Trial) -> Figure:
    """Force on each hand, x/y/z: the robot's wrist F/T (external force on the hand, base frame)
    and, with a follower, the robot's force on the follower's hands (world frame)."""
    follower = has_follower(trial)
    cols = [(f"{side}_ft_f{a}") for side in ("left", "right") for a in "xyz"]
    if follower:
        cols += [f"human_{side}_f{a}" for side in ("left", "right") for a in "xyz"]
    _need(trial.timeseries, _ts_path(trial), ["t"] + cols)
    wins = windows(trial)
    fig = Figure(figsize=(9 if follower else 6, 6.5), layout="constrained")
    axes = fig.subplots(3, 2 if follower else 1, sharex=True, squeeze=False)
    parts = [("robot wrist F/T", "{side}_ft_f{a}", "robot")] + (
        [("follower's hands", "human_{side}_f{a}", "follower")] if follower else [])
    for j, (what, pattern, who) in enumerate(parts):
        _both_hands(axes[:, j], trial, pattern, "F")
        for ax in axes[:, j]:
            _shade(ax, trial, wins)
            ax.grid(lw=0.3)
        axes[0, j].set_title(what)
        axes[-1, j].set_xlabel("t (s)")
    axes[-1, 0].set_xlim(0, _end_time(trial))
    _legend(axes[0, 0], trial)
    fig.suptitle(trial_title(trial, "Hand forces"))
    return fig


def trajectories(trial: Trial) -> Figure:
    """Hands (x, y, z) and centre of mass (x, y) over time: the robot's (hands in its base frame,
    COM in the world) beside the follower's (world frame)."""
    follower = has_follower(trial)
    parts = [("robot", "{side}_hand_{a}", "robot_com_{a}")]
    if follower:
        parts.append(("follower", "human_{side}_hand_{a}", "human_com_{a}"))
    cols = ["t"] + [p.format(side=s, a=a) for _, p, _ in parts for s in ("left", "right") for a in "xyz"] + \
        [c.format(a=a) for _, _, c in parts for a in "xy"]
    _need(trial.timeseries, _ts_path(trial), cols)
    wins = windows(trial)
    fig = Figure(figsize=(9 if follower else 6, 8), layout="constrained")
    axes = fig.subplots(4, len(parts), sharex=True, squeeze=False)
    for j, (who, hand, com) in enumerate(parts):
        _both_hands(axes[:3, j], trial, hand, "hand ")
        ax = axes[3, j]
        _series(ax, trial, com.format(a="x"), "COM x", "black")
        _series(ax, trial, com.format(a="y"), "COM y", "black", ls="--")
        ax.set_ylabel(_label(trial.timeseries, com.format(a="x"), "COM"))
        ax.legend(fontsize=7, loc="upper left")
        for ax in axes[:, j]:
            _shade(ax, trial, wins)
            ax.grid(lw=0.3)
        axes[0, j].set_title(f"{who}'s hands and centre of mass")
        axes[-1, j].set_xlabel("t (s)")
    axes[-1, 0].set_xlim(0, _end_time(trial))
    _legend(axes[0, 0], trial)
    fig.suptitle(trial_title(trial, "Hand and COM trajectories"))
    return fig


def torso(trial: Trial) -> Figure:
    """The robot's torso yaw (the TR cue) and pitch joint angles."""
    _need(trial.timeseries, _ts_path(trial), ["t", "torso_yaw", "torso_pitch"])
    wins = windows(trial)
    fig = Figure(figsize=(6, 4), layout="constrained")
    axes = fig.subplots(2, 1, sharex=True)
    for ax, c, what in zip(axes, ("torso_yaw", "torso_pitch"), ("torso yaw", "torso pitch")):
        _series(ax, trial, c, what, "black")
        _shade(ax, trial, wins)
        ax.set_ylabel(_label(trial.timeseries, c, what))
        ax.grid(lw=0.3)
    axes[-1].set_xlabel("t (s)")
    axes[-1].set_xlim(0, _end_time(trial))
    _legend(axes[0], trial)
    fig.suptitle(trial_title(trial, "Robot torso"))
    return fig


def follower(trial: Trial) -> Figure:
    """The follower's reading of the lead, per robot step (steps.csv) and per decision
    (events.csv): a timeline of the robot's cue and step and the follower's answering step with
    its first percept and decision; the posterior of the chosen step at decision, commitment and
    review; the lag of its lift-off behind the planned one, by outcome."""
    if not has_follower(trial):
        raise AnalysisInputError(f"{os.path.join(trial.dir, 'summary.json')}: partner "
                                 f"'{trial.summary.get('partner')}' (this figure needs the follower)")
    s, e = trial.steps, trial.events
    _need(s, _steps_path(trial), ["step", "box_step", "follower_first_percept_t", "follower_decision_t",
                                  "follower_box_step", "lag_s", "planned_liftoff_t", "outcome"])
    _need(e, os.path.join(trial.dir, "events.csv"), ["t", "actor", "kind", "box_step", "confidence"])
    wins = windows(trial)
    fig = Figure(figsize=(8, 6.5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True, gridspec_kw={"height_ratios": [1.2, 1, 0.8]})
    ax = axes[0]
    rows = {"cue": 2, "robot_step": 1, "follower_step": 0}
    colours = {"cue": CUE_COLOUR, "robot_step": ROBOT_COLOUR, "follower_step": FOLLOWER_COLOUR}
    for kind, y in rows.items():
        for t0, t1 in wins[kind]:
            ax.add_patch(Rectangle((t0, y - 0.35), t1 - t0, 0.7, color=colours[kind], alpha=0.8, lw=0, gid=kind))
    for _, r in s.iterrows():  # box step numbers: the robot's led step, the follower's committed one
        if pd.notna(r["liftoff_t"]) and pd.notna(r["box_step"]):
            ax.text(float(r["liftoff_t"]), 1, f" {int(r['box_step'])}", va="center", fontsize=7, color="white")
        if pd.notna(r["follower_liftoff_t"]) and pd.notna(r["follower_box_step"]):
            ax.text(float(r["follower_liftoff_t"]), 0, f" {int(r['follower_box_step'])}", va="center",
                    fontsize=7, color="white")
    ax.plot(s["follower_first_percept_t"].to_numpy(), np.full(len(s), 0.5), "|", color="black", ms=10,
            label="first percept", gid="follower_first_percept_t")
    ax.plot(s["follower_decision_t"].to_numpy(), np.full(len(s), 0.5), "v", color="black", ms=5,
            label="decision", gid="follower_decision_t")
    ax.set_yticks(list(rows.values()))
    ax.set_yticklabels(["robot cue", "robot step", "follower step"])
    ax.set_ylim(-0.6, 2.6)
    ax.legend(fontsize=7, loc="upper left", ncol=2)
    ax.set_title("box step numbers: the robot's led step and the follower's committed step")

    ax = axes[1]
    human = e[e["actor"] == "human"]
    for kind, marker in (("decision", "o"), ("commit", "s"), ("review", "^")):
        k = human[human["kind"] == kind]
        ax.plot(k["t"].to_numpy(), k["confidence"].to_numpy(), marker, ls="none", ms=5, label=kind, gid=kind)
        for t, c, b in zip(k["t"], k["confidence"], k["box_step"]):
            if pd.notna(c) and pd.notna(b):
                ax.annotate(str(int(b)), (float(t), float(c)), textcoords="offset points", xytext=(3, 3), fontsize=6)
    ax.set_ylim(0, 1.1)
    ax.set_ylabel(_label(e, "confidence", "posterior of the chosen step"))
    ax.legend(fontsize=7, loc="lower right", ncol=3)
    ax.grid(lw=0.3)

    ax = axes[2]
    for outcome, colour in (("right", FOLLOWER_COLOUR), ("wrong", "#d62728"), ("missed", "grey")):
        k = s[s["outcome"] == outcome]
        if k.empty:
            continue
        if outcome == "missed":
            ax.plot(k["planned_liftoff_t"].to_numpy(), np.zeros(len(k)), "x", color=colour, label="missed", gid=outcome)
        else:
            ax.bar(k["planned_liftoff_t"].to_numpy(), k["lag_s"].to_numpy(), width=0.15, color=colour,
                   label=outcome, gid=outcome)
    ax.axhline(0, color="black", lw=0.5)
    ax.set_ylabel(_label(s, "lag_s", "lift-off lag"))
    ax.set_xlabel("t (s); lag bars at the robot's planned lift-off")
    ax.legend(fontsize=7, loc="upper left", ncol=3)
    ax.grid(lw=0.3)
    for ax in axes[1:]:
        _shade(ax, trial, wins)
    axes[-1].set_xlim(0, _end_time(trial))
    fig.suptitle(trial_title(trial, "Follower: percepts, decisions, steps"))
    return fig


# --- sweep figures -----------------------------------------------------------------------------

def _grid_keys(sweep: Sweep) -> List[str]:
    path = os.path.join(sweep.dir, "sweep.json")
    try:
        keys = [str(g["key"]) for g in sweep.info["grid"]]
    except (KeyError, TypeError):
        raise AnalysisInputError(f"{path}: key 'grid': missing or not a list of {{key, values}}") from None
    if not keys:
        raise AnalysisInputError(f"{path}: key 'grid': empty")
    _need(sweep.table, os.path.join(sweep.dir, "sweep.csv"), keys)
    return keys


def _axis_label(df: pd.DataFrame, column: str) -> str:
    unit = df.attrs.get("units", {}).get(column)
    return f"{column} ({unit})" if unit and unit != "-" else column


def sweep_title(sweep: Sweep, what: str) -> str:
    seed = sweep.info.get("base_config", {}).get("trial.seed")
    return f"{what}: signals {sweep.info.get('signals')}, seed {seed}"


def sweep_metrics(sweep: Sweep) -> List[str]:
    """SWEEP_METRICS that sweep.csv has with a value at some point."""
    t = sweep.table
    return [m for m in SWEEP_METRICS if m in t.columns and pd.to_numeric(t[m], errors="coerce").notna().any()]


def heatmap_values(sweep: Sweep, metric: str) -> tuple:
    """(x values, y values, values[y, x]) of `metric` over the first two grid keys, in sweep.csv's
    order of first appearance; with more keys, the mean over the others (NaN: no point)."""
    keys = _grid_keys(sweep)
    if len(keys) < 2:
        raise AnalysisInputError(f"{os.path.join(sweep.dir, 'sweep.json')}: key 'grid': a heatmap needs two "
                                 "grid keys")
    _need(sweep.table, os.path.join(sweep.dir, "sweep.csv"), [metric])
    t = sweep.table
    xs, ys = list(pd.unique(t[keys[0]])), list(pd.unique(t[keys[1]]))
    m = t.groupby([keys[1], keys[0]])[metric].mean()
    v = np.full((len(ys), len(xs)), np.nan)
    for (y, x), val in m.items():
        v[ys.index(y), xs.index(x)] = val
    return xs, ys, v


def sweep_heatmap(sweep: Sweep, metric: str) -> Figure:
    """`metric` over the first two grid keys, one cell per grid point, with a colour bar in the
    metric's unit (NaN cells blank)."""
    keys = _grid_keys(sweep)
    xs, ys, v = heatmap_values(sweep, metric)
    fig = Figure(figsize=(5.5, 4.5), layout="constrained")
    ax = fig.subplots()
    im = ax.imshow(v, origin="lower", aspect="auto", cmap="viridis", interpolation="nearest")
    for (r, c), val in np.ndenumerate(v):
        if np.isfinite(val):
            ax.text(c, r, f"{val:.3g}", ha="center", va="center", fontsize=7, color="white")
    ax.set_xticks(range(len(xs)))
    ax.set_xticklabels([f"{x:g}" if isinstance(x, (int, float, np.number)) else str(x) for x in xs])
    ax.set_yticks(range(len(ys)))
    ax.set_yticklabels([f"{y:g}" if isinstance(y, (int, float, np.number)) else str(y) for y in ys])
    ax.set_xlabel(_axis_label(sweep.table, keys[0]))
    ax.set_ylabel(_axis_label(sweep.table, keys[1]))
    fig.colorbar(im, ax=ax, label=_axis_label(sweep.table, metric))
    extra = f" (mean over {', '.join(keys[2:])})" if len(keys) > 2 else ""
    fig.suptitle(sweep_title(sweep, f"{metric}{extra}"))
    return fig


def sweep_lines(sweep: Sweep, metric: str) -> Figure:
    """`metric` over the first grid key, one line per combination of the other keys' values."""
    keys = _grid_keys(sweep)
    _need(sweep.table, os.path.join(sweep.dir, "sweep.csv"), [metric])
    t = sweep.table
    fig = Figure(figsize=(5.5, 3.8), layout="constrained")
    ax = fig.subplots()
    groups = [((), t)] if len(keys) == 1 else list(t.groupby(keys[1:], sort=False))
    for name, g in groups:
        name = name if isinstance(name, tuple) else (name,)
        g = g.sort_values(keys[0])
        label = ", ".join(f"{k} = {v:g}" for k, v in zip(keys[1:], name)) or metric
        ax.plot(g[keys[0]].to_numpy(), g[metric].to_numpy(), "o-", lw=1.2, ms=4, label=label, gid=label)
    ax.set_xlabel(_axis_label(t, keys[0]))
    ax.set_ylabel(_axis_label(t, metric))
    ax.grid(lw=0.3)
    if len(keys) > 1:
        ax.legend(fontsize=7)
    fig.suptitle(sweep_title(sweep, metric))
    return fig


# --- protocol figures --------------------------------------------------------------------------

@dataclass
class ProtocolFolder:
    """A protocol folder: its trials and participants (load.py), signals.csv and protocol.json;
    `results` runs the report's analyses (analyses.py, the report's bootstrap seed) on first use."""

    dir: str
    protocol: Protocol
    signals: pd.DataFrame
    info: dict
    _results: Optional[Dict] = field(default=None, repr=False)

    @property
    def results(self) -> Dict:
        if self._results is None:
            from .analyses import analyse
            from .report import _jsonable
            self._results = _jsonable(analyse(self.protocol))
        return self._results


def load_protocol_folder(directory: str) -> ProtocolFolder:
    directory = os.path.abspath(directory)
    spath = os.path.join(directory, "signals.csv")
    if not os.path.isfile(spath):
        raise AnalysisInputError(f"{spath}: missing file")
    signals = pd.read_csv(spath, dtype={"signals": str}, keep_default_na=False, na_values=[""])
    _need(signals, spath, ["signals", "comfort_mean", "comfort_sd", "confidence_mean", "confidence_sd", "P"])
    info: dict = {}
    jpath = os.path.join(directory, "protocol.json")
    if os.path.isfile(jpath):
        with open(jpath, encoding="utf-8") as f:
            try:
                info = json.load(f)
            except json.JSONDecodeError as e:
                raise AnalysisInputError(f"{jpath}: not JSON: {e}") from None
    return ProtocolFolder(directory, load_protocol(directory), signals, info)


def protocol_signals(pf: ProtocolFolder) -> Figure:
    """signals.csv per signal set: the comfort and confidence proxies (mean ± SD over the rows)
    and the preference P (method.md section 6)."""
    s = pf.signals
    x = np.arange(len(s))
    fig = Figure(figsize=(7.5, 6.5), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for ax, (col, sd, what, colour, lim) in zip(axes, [
            ("comfort_mean", "comfort_sd", "comfort proxy (1)", "#4c72b0", (0, 1)),
            ("confidence_mean", "confidence_sd", "confidence proxy (1)", "#55a868", (0, 1)),
            ("P", None, "preference P (1-5)", "#c44e52", (1, 5))]):
        if sd:
            ax.bar(x, s[col].to_numpy(), yerr=s[sd].fillna(0).to_numpy(), color=colour, capsize=3, gid=col)
        else:
            ax.bar(x, s[col].to_numpy() - lim[0], bottom=lim[0], color=colour, gid=col)
        ax.set_ylim(*lim)
        ax.set_ylabel(what)
        ax.grid(axis="y", lw=0.3)
    axes[-1].set_xticks(x)
    axes[-1].set_xticklabels(list(s["signals"]), rotation=45, ha="right")
    fig.suptitle(f"Per signal set (signals.csv): seed {pf.info.get('seed')}, "
                 f"{pf.info.get('participants')} participants (mean ± SD over their trials)")
    return fig


def ratings_by_trial(pf: ProtocolFolder) -> Figure:
    """The report's figure (figures.py): per trial, mean ratings and P with SD and bootstrap CIs."""
    return figures.draw_ratings_by_trial(pf.results)


def picks_by_position(pf: ProtocolFolder) -> Figure:
    """The report's figure (figures.py): best/worst pick weight by position in the block."""
    return figures.draw_picks_by_position(pf.results, pf.protocol)


def background_heatmaps(pf: ProtocolFolder) -> Figure:
    """The report's figure (figures.py): mean ratings and P per experience level and trial."""
    return figures.draw_background_heatmaps(pf.results)


# --- which figures a folder gets --------------------------------------------------------------

@dataclass
class FigureSpec:
    """One figure: its file name (no extension), the loader and drawing function's names in this
    module and the drawing function's extra arguments (the kept script calls the same)."""

    name: str
    loader: str
    function: str
    args: tuple = ()

    def draw(self, data) -> Figure:
        return globals()[self.function](data, *self.args)


def folder_kind(directory: str) -> str:
    """'protocol' (signals.csv), 'sweep' (sweep.csv and sweep.json) or 'trial' (timeseries.csv),
    by the files present. @raises AnalysisInputError naming DIR when none is there."""
    if not os.path.isdir(directory):
        raise AnalysisInputError(f"{directory}: not a directory")
    has = lambda f: os.path.isfile(os.path.join(directory, f))  # noqa: E731
    if has("signals.csv"):
        return "protocol"
    if has("sweep.csv") and has("sweep.json"):
        return "sweep"
    if has("timeseries.csv"):
        return "trial"
    raise AnalysisInputError(f"{directory}: holds no trial (timeseries.csv), sweep (sweep.csv + sweep.json) "
                             "or protocol (signals.csv)")


LOADERS: Dict[str, Callable] = {"load_trial": load_trial, "load_sweep": load_sweep,
                                "load_protocol_folder": load_protocol_folder}


def figure_specs(kind: str, data) -> List[FigureSpec]:
    """The figures `duet plot` draws for a folder of `kind` loaded as `data`."""
    if kind == "trial":
        names = ["hand_forces", "trajectories", "torso"] + (["follower"] if has_follower(data) else [])
        return [FigureSpec(n, "load_trial", n) for n in names]
    if kind == "sweep":
        keys = _grid_keys(data)
        fn, prefix = ("sweep_heatmap", "heatmap_") if len(keys) >= 2 else ("sweep_lines", "lines_")
        return [FigureSpec(prefix + m.replace(".", "_"), "load_sweep", fn, (m,)) for m in sweep_metrics(data)]
    return [FigureSpec(n, "load_protocol_folder", n)
            for n in ("protocol_signals", "ratings_by_trial", "picks_by_position", "background_heatmaps")]


SCRIPT = '''#!{python}
"""{name}: {doc}

Drawn by `duet plot` (docs/figures.md). Edit and run `python3 {name}.py` to redraw {name}.png and
{name}.pdf beside this script, headless (matplotlib's Agg backend). The data folder is found
relative to this script, so the two can move together."""

import os
import sys

try:
    import duet_analysis.plots as plots
except ImportError:  # not installed: the copy `duet plot` used
    sys.path.insert(0, {package!r})
    import duet_analysis.plots as plots

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.normpath(os.path.join(HERE, {data!r}))
STYLE = {{}}  # matplotlib rcParams over the paper style (figures.STYLE), e.g. {{"font.size": 10}}

data = plots.{loader}(DATA)
with plots.style(STYLE):
    fig = plots.{function}(data{args})
    # Restyle here, e.g. fig.axes[0].set_ylim(-20, 20) or fig.suptitle("...").
    plots.save(fig, HERE, {name!r})
'''


def script_text(spec: FigureSpec, data_rel: str) -> str:
    """The standalone script that redraws `spec`'s figure from the folder at data_rel (relative to
    the script's own folder)."""
    doc = (globals()[spec.function].__doc__ or "").strip().split("\n\n")[0]
    doc = " ".join(doc.split())
    package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    args = "".join(f", {a!r}" for a in spec.args)
    return SCRIPT.format(python=sys.executable or "/usr/bin/python3", name=spec.name, doc=doc, package=package, data=data_rel, loader=spec.loader,
                         function=spec.function, args=args)


def _write_text(path: str, text: str) -> None:
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp")
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    os.chmod(tmp, 0o755)
    os.replace(tmp, path)


def plot_folder(directory: str, out_dir: Optional[str] = None, data_rel: Optional[str] = None) -> List[str]:
    """Draws every figure of the trial, sweep or protocol folder `directory` into out_dir (default:
    the folder itself; made if absent) as NAME.png, NAME.pdf and the script NAME.py; returns the paths written.
    data_rel: the folder as the scripts name it, relative to where they will live (default: its
    path relative to out_dir). Every figure is drawn before the first file is written, so bad
    input leaves nothing behind. @raises AnalysisInputError."""
    kind = folder_kind(directory)
    out_dir = out_dir or directory
    if data_rel is None:
        data_rel = os.path.relpath(os.path.abspath(directory), os.path.abspath(out_dir))
    written: List[str] = []
    with style():
        loader = {"trial": "load_trial", "sweep": "load_sweep", "protocol": "load_protocol_folder"}[kind]
        data = LOADERS[loader](directory)
        specs = figure_specs(kind, data)
        drawn = [(spec, spec.draw(data)) for spec in specs]
        if os.path.isdir(out_dir) and not os.access(out_dir, os.W_OK | os.X_OK):
            raise AnalysisInputError(f"{out_dir}: not writable")
        os.makedirs(out_dir, exist_ok=True)
        for spec, fig in drawn:
            written += save(fig, out_dir, spec.name)
            path = os.path.join(out_dir, spec.name + ".py")
            _write_text(path, script_text(spec, data_rel))
            written.append(path)
    return written
