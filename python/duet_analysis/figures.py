"""The report's figures, through matplotlib's Agg backend, byte-for-byte reproducible:
PNG without its 'Software' text chunk, PDF without a creation date; each file is written under a
temporary name and renamed."""

from __future__ import annotations

import os
from typing import Dict, List

import matplotlib

matplotlib.use("Agg")
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
import numpy as np  # noqa: E402

STYLE = {"font.family": "DejaVu Sans", "font.size": 8, "axes.titlesize": 9, "savefig.dpi": 120,
         "pdf.fonttype": 42, "svg.hashsalt": "duet", "path.simplify": True}
METADATA = {"png": {"Software": None}, "pdf": {"CreationDate": None, "ModDate": None}}


def _save(fig: Figure, out_dir: str, name: str) -> List[str]:
    FigureCanvasAgg(fig)
    written = []
    for ext in ("png", "pdf"):
        final = os.path.join(out_dir, f"{name}.{ext}")
        tmp = os.path.join(out_dir, f".{name}.{ext}.tmp")
        fig.savefig(tmp, format=ext, metadata=METADATA[ext])
        os.replace(tmp, final)
        written.append(os.path.basename(final))
    return written


def _block_edges(trials: List[Dict]) -> List[float]:
    edges = []
    for i in range(1, len(trials)):
        if trials[i]["block"] != trials[i - 1]["block"]:
            edges.append(i - 0.5)
    return edges


def draw_ratings_by_trial(res: Dict) -> Figure:
    """Per trial: mean comfort, confidence and P with SD bars and bootstrap 95% CIs."""
    d = res["descriptives"]
    x = np.arange(len(d))
    fig = Figure(figsize=(7.5, 7), layout="constrained")
    axes = fig.subplots(3, 1, sharex=True)
    for ax, (name, ylabel, lim) in zip(axes, [("comfort", "comfort (1-5)", (1, 5)),
                                              ("confidence", "confidence (1-5)", (1, 5)),
                                              ("P", "P (1-5)", (1, 5))]):
        m = np.array([r[f"{name}_mean"] for r in d], dtype=float)
        sd = np.array([np.nan if r[f"{name}_sd"] is None else r[f"{name}_sd"] for r in d], dtype=float)
        lo = np.array([np.nan if r[f"{name}_ci_low"] is None else r[f"{name}_ci_low"] for r in d], dtype=float)
        hi = np.array([np.nan if r[f"{name}_ci_high"] is None else r[f"{name}_ci_high"] for r in d], dtype=float)
        ax.bar(x, m - lim[0], bottom=lim[0], color="#9ecae1", edgecolor="#3182bd", label="mean")
        ax.errorbar(x, m, yerr=np.nan_to_num(sd), fmt="none", ecolor="black", capsize=3, label="± SD")
        ax.errorbar(x + 0.25, m, yerr=[np.nan_to_num(m - lo), np.nan_to_num(hi - m)], fmt="none",
                    ecolor="#d95f02", capsize=2, label="95% bootstrap CI")
        for e in _block_edges(d):
            ax.axvline(e, color="grey", lw=0.8, ls="--")
        ax.set_ylim(lim[0] - 0.2, lim[1] + 0.2)
        ax.set_ylabel(ylabel)
        ax.grid(axis="y", lw=0.3)
    axes[0].legend(loc="lower left", bbox_to_anchor=(0, 1.08), fontsize=7, ncol=3, frameon=False)
    axes[0].set_title(f"Ratings and preference per trial ({res['subjects']} virtual participants)")
    axes[-1].set_xticks(x)
    axes[-1].set_xticklabels([r["label"] for r in d], rotation=45, ha="right")
    return fig


def draw_picks_by_position(res: Dict, proto) -> Figure:
    """Mean best and worst pick weight at each position within its block."""
    t = proto.trials
    blocks = [b for b in sorted(t["block"].unique()) if t.loc[t["block"] == b, "trial"].nunique() > 1]
    fig = Figure(figsize=(7.5, 2.8), layout="constrained")
    widths = [int(t.loc[t["block"] == b, "position_in_block"].max()) + 1 for b in blocks] or [1]
    axes = fig.subplots(1, len(widths), squeeze=False, gridspec_kw={"width_ratios": widths})[0]
    for ax, b in zip(axes, blocks):
        g = t[t["block"] == b].groupby("position_in_block")[["chosen_best", "chosen_worst"]].mean()
        pos = g.index.to_numpy()
        ax.bar(pos - 0.2, g["chosen_best"], width=0.4, color="#1b9e77", label="best")
        ax.bar(pos + 0.2, g["chosen_worst"], width=0.4, color="#d95f02", label="worst")
        ax.set_xticks(pos)
        ax.set_xlabel(f"position in block {b}")
        ax.set_ylim(0, 1)
        ax.grid(axis="y", lw=0.3)
    if len(blocks):
        axes[0].set_ylabel("mean pick weight")
        axes[0].legend(fontsize=7)
    fig.suptitle("Best/worst picks by trial position (weights 1/n; the block's final picks)")
    return fig


def draw_background_heatmaps(res: Dict) -> Figure:
    """Mean comfort, confidence and P per dance (robot) experience level x trial."""
    h = res["heatmaps"]
    fig = Figure(figsize=(11, 7), layout="constrained")
    axes = fig.subplots(2, 3)
    for i, f in enumerate(("dance_experience", "robot_experience")):
        for j, name in enumerate(("comfort", "confidence", "P")):
            ax = axes[i, j]
            m = h[f"{f}/{name}"]
            v = np.array([[np.nan if c is None else c for c in row] for row in m["values"]], dtype=float)
            im = ax.imshow(v, vmin=1, vmax=5, cmap="viridis", aspect="auto", origin="lower")
            for (r, c), val in np.ndenumerate(v):
                if np.isfinite(val):
                    ax.text(c, r, f"{val:.1f}", ha="center", va="center", fontsize=5,
                            color="white" if val < 3 else "black")
            ax.set_yticks(range(len(m["levels"])))
            ax.set_yticklabels(m["levels"])
            ax.set_xticks(range(len(m["labels"])))
            ax.set_xticklabels(m["labels"], rotation=90, fontsize=6)
            ax.set_title(f"{name} by {f.replace('_', ' ')}")
            if j == 0:
                ax.set_ylabel(f"{f.split('_')[0]} level (1-5)")
    fig.colorbar(im, ax=axes, shrink=0.6, label="mean (1-5)")
    fig.suptitle("Background x trial: mean ratings and P per experience level (blank: no participant)")
    return fig


# The report's names: each draws its figure and writes it as out_dir/NAME.png and NAME.pdf.
def ratings_by_trial(res: Dict, out_dir: str) -> List[str]:
    return _save(draw_ratings_by_trial(res), out_dir, "ratings_by_trial")


def picks_by_position(res: Dict, proto, out_dir: str) -> List[str]:
    return _save(draw_picks_by_position(res, proto), out_dir, "picks_by_position")


def background_heatmaps(res: Dict, out_dir: str) -> List[str]:
    return _save(draw_background_heatmaps(res), out_dir, "background_heatmaps")


def write_figures(res: Dict, proto, out_dir: str) -> List[str]:
    with matplotlib.rc_context(STYLE):
        return (ratings_by_trial(res, out_dir) + picks_by_position(res, proto, out_dir)
                + background_heatmaps(res, out_dir))
