"""`python3 -m duet_analysis.report DIR [DIR ...] [--out OUT]`: the study's analyses of one or
several `duet protocol` folders as OUT/report.md, OUT/report.json and figures (PNG and PDF).
With one DIR, OUT defaults to DIR. Every file is written under a temporary name and renamed."""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from typing import Dict, List, Optional, Sequence

import numpy as np

from .analyses import BOOTSTRAP_SEED, analyse
from .load import AnalysisInputError, Protocol, combine, load_protocol

DIGITS = 7  # significant digits of every number in report.md (test_report parses them back)


def fmt(v) -> str:
    if v is None:
        return "—"
    if isinstance(v, (bool, np.bool_)):
        return "yes" if v else "no"
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            return "—"
        return f"{float(v):.{DIGITS}g}"
    return str(v).replace("|", "/")


def table(header: Sequence[str], rows: Sequence[Sequence]) -> List[str]:
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(fmt(c) for c in r) + " |" for r in rows]
    return out + [""]


def _jsonable(o):
    if isinstance(o, dict):
        return {str(k): _jsonable(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_jsonable(v) for v in o]
    if isinstance(o, (np.integer,)):
        return int(o)
    if isinstance(o, (np.floating, float)):
        return float(o) if math.isfinite(o) else None
    if isinstance(o, np.bool_):
        return bool(o)
    return o


def render_markdown(res: Dict, figures: List[str]) -> str:
    L: List[str] = []
    ds = res["datasets"]
    L += ["# duet virtual study: report", "",
          f"Data: {', '.join(d['name'] + ' (' + str(d['participants']) + ' participants, ' + d['dir'] + ')' for d in ds)}; "
          f"{res['subjects']} subjects in all, {len(res['trials'])} trials each.",
          "Ratings are the questionnaire's Likert answers (1-5). P per trial = 3 + (2/n_p) Σ(best − worst) "
          "(method.md §6), the mean of each subject's term 3 + 2(best − worst); its SD is that term's. "
          f"SDs use n − 1. CIs: {int(res['bootstrap']['confidence'] * 100)}% bootstrap ({res['bootstrap']['method']}, "
          f"{res['bootstrap']['n_resamples']} resamples of the subjects, seed {res['bootstrap']['seed']}). "
          f"Significance level α = {res['alpha']}.", ""]

    L += ["## Summary", ""]
    for r in res["anova"]:
        if r["scope"] in ("all trials", "trial order"):
            what = "between the trials" if r["scope"] == "all trials" else "with trial order"
            L.append(f"- {r['rating']} {what}: " + (
                f"F({fmt(r['df1'])}, {fmt(r['df2'])}) = {fmt(r['F'])}, p = {fmt(r['p'])}, "
                f"partial η² = {fmt(r['eta_p2'])}" if r["F"] is not None else f"not tested ({r['note']})"))
    for name, rows in res["posthoc"].items():
        sig = sum(1 for r in rows if r["reject"])
        const = sum(1 for r in rows if r["reject"] and r["t"] is None)
        L.append(f"- {name}: {sig} of {len(rows)} pairs of trials differ after Benjamini–Hochberg (α = {res['alpha']})"
                 + (f", {const} of them by the same difference in every subject (t infinite, p = 0)" if const else ""))
    for r in res["picks_chisquare"]:
        if r["chi2"] is not None:
            L.append(f"- block {r['block']} {r['kind']} picks vs equal shares: χ²({r['df']}) = {fmt(r['chi2'])}, "
                     f"p = {fmt(r['p'])}")
    skipped = [k for k in ("block_question", "general_comfort", "dance_again") if k in res["absent"]]
    if skipped:
        L.append("- not in the data, skipped: " + ", ".join(k.replace("_", " ") for k in skipped))
    L += ["", "## Per trial: mean ± SD", ""]
    rows = [[r["trial"], r["block"], r["label"], r["n"],
             r["comfort_mean"], r["comfort_sd"], r["comfort_ci_low"], r["comfort_ci_high"],
             r["confidence_mean"], r["confidence_sd"], r["confidence_ci_low"], r["confidence_ci_high"],
             r["P_mean"], r["P_sd"], r["P_ci_low"], r["P_ci_high"], r["best"], r["worst"]]
            for r in res["descriptives"]]
    L += table(["trial", "block", "signals", "n", "comfort mean", "comfort SD", "comfort CI low", "comfort CI high",
                "confidence mean", "confidence SD", "confidence CI low", "confidence CI high",
                "P", "P SD", "P CI low", "P CI high", "best picks", "worst picks"], rows)
    if "comfort_proxy_mean" in res["descriptives"][0]:
        L += ["The simulation's proxies behind the ratings (0-1, docs/metrics.md):", ""]
        L += table(["trial", "signals", "comfort proxy mean", "comfort proxy SD", "confidence proxy mean",
                    "confidence proxy SD"],
                   [[r["trial"], r["label"], r["comfort_proxy_mean"], r["comfort_proxy_sd"],
                     r.get("confidence_proxy_mean"), r.get("confidence_proxy_sd")] for r in res["descriptives"]])

    L += ["## Per signal set", "", "HW+HD's two trials averaged per subject first; P the mean of its trials' P.", ""]
    L += table(["signals", "trials", "n", "comfort mean", "comfort SD", "confidence mean", "confidence SD", "P"],
               [[r["signals"], r["trials"], r["n"], r["comfort_mean"], r["comfort_sd"], r["confidence_mean"],
                 r["confidence_sd"], r["P"]] for r in res["per_signal"]])

    L += ["## Repeated-measures ANOVA", "",
          "One-way, statsmodels AnovaRM (sphericity assumed, no correction); partial η² = F·df1/(F·df1 + df2).", ""]
    L += table(["rating", "over", "levels", "subjects", "F", "df1", "df2", "p", "partial eta2", "note"],
               [[r["rating"], r["scope"], r["levels"], r["subjects"], r["F"], r["df1"], r["df2"], r["p"],
                 r["eta_p2"], r["note"]] for r in res["anova"]])

    L += ["## Post-hoc pairwise paired t-tests (Benjamini–Hochberg)", "",
          "All pairs of trials, one family per rating; p_BH from statsmodels multipletests(fdr_bh).", ""]
    for name, rows in res["posthoc"].items():
        L += [f"### {name}", ""]
        L += table(["a", "b", "n", "mean diff (a − b)", "t", "df", "p", "p_BH", "significant", "note"],
                   [[r["a"], r["b"], r["n"], r["mean_diff"], r["t"], r["df"], r["p"], r["p_bh"], r["reject"],
                     r["note"]] for r in rows])

    L += ["## Chi-square goodness of fit of best/worst picks per block", "",
          "Against equal shares over the block's trials; picks are weights (1/n each of n named trials), "
          "abstentions count nothing. Fractional counts make the χ² approximation rougher.", ""]
    L += table(["block", "picks", "total", "chi2", "df", "p", "observed"],
               [[r["block"], r["kind"], r["total"], r["chi2"], r["df"], r["p"],
                 "; ".join(f"{c}: {fmt(o)}" for c, o in zip(r["categories"], r["observed"]))]
                for r in res["picks_chisquare"]])

    L += ["## The best/worst block question", ""]
    bq = res["block_question"]
    if "absent" in bq:
        L += [f"Skipped: {bq['absent']}.", ""]
    else:
        L += table(["picks", "total", "chi2", "df", "p", "abstained", "observed"],
                   [[k, bq[k]["total"], bq[k]["chi2"], bq[k]["df"], bq[k]["p"], bq[k]["abstained"],
                     "; ".join(f"block {b}: {fmt(o)}" for b, o in zip(bq["blocks"], bq[k]["observed"]))]
                    for k in ("best", "worst")])

    ab = res["abstentions"]
    L += ["## Abstentions", "",
          ("From the abstained_best/abstained_worst columns." if ab["source"] == "column" else
           "Derived: a block in which the subject's picks sum to 0 (trials.csv has no abstained_best/"
           "abstained_worst columns: a folder written before the questionnaire; there a block's worst pick is missing only when "
           "every trial tied)."), ""]
    L += table(["block", "subjects", "abstained best", "abstained worst"],
               [[r["block"], r["subjects"], r["abstained_best"], r["abstained_worst"]] for r in ab["rows"]])

    L += ["## Pearson correlations", "", "scipy.stats.pearsonr; 95% CI by Fisher's z.", ""]
    L += table(["correlation", "over", "n", "r", "p", "CI low", "CI high", "note"],
               [[r["what"], r["level"], r["n"], r["r"], r["p"], r["ci_low"], r["ci_high"], r["note"]]
                for r in res["correlations"]])

    L += ["## SD vs SC preference by dance experience", ""]
    sd = res["sd_vs_sc_by_dance"]
    if "absent" in sd:
        L += [f"Skipped: {sd['absent']}.", ""]
    else:
        L += [f"Measure: {sd['measure']}. One-way ANOVA (scipy f_oneway): F = {fmt(sd['F'])}, "
              f"df = ({sd['df1']}, {sd['df2']}), p = {fmt(sd['p'])}, η² = {fmt(sd['eta2'])}. {sd['note']}", ""]
        L += table(["dance level", "n", "mean margin", "SD"],
                   [[k, g["n"], g["mean"], g["sd"]] for k, g in sd["groups"].items()])

    L += ["## Ratings by background", "",
          "One-way ANOVA of each subject's mean rating over its background level (scipy f_oneway), "
          "Tukey HSD (scipy tukey_hsd) in report.json.", ""]
    L += table(["rating", "factor", "groups", "F", "df1", "df2", "p", "eta2", "note"],
               [[r["rating"], r["factor"], len(r["groups"]), r["F"], r["df1"], r["df2"], r["p"], r["eta2"],
                 r["note"]] for r in res["background"]])

    L += ["## General comfort with a robot, before vs after", ""]
    gc = res["general_comfort"]
    if "absent" in gc:
        L += [f"Skipped: {gc['absent']}.", ""]
    else:
        L += table(["n", "mean before", "mean after", "mean diff", "t", "df", "p", "note"],
                   [[gc["n"], gc["mean_before"], gc["mean_after"], gc["mean_diff"], gc["t"], gc["df"], gc["p"],
                     gc["note"]]])
    da = res["dance_again"]
    L += ["## Would dance again", ""]
    L += [f"Skipped: {da['absent']}." if "absent" in da else
          f"{da['yes']} of {da['n']} ({fmt(da['share'])}).", ""]

    pdset = res["per_dataset"]
    if "absent" not in pdset:
        L += ["## Across folders (seeds)", "", "Each folder's mean, then the mean and SD across folders.", ""]
        names = pdset["datasets"]
        hdr = ["signals"] + [f"P {n}" for n in names] + ["P mean", "P SD across", "comfort mean", "comfort SD across",
                                                         "confidence mean", "confidence SD across"]
        L += table(hdr, [[r["label"]] + [r["P"][n] for n in names] +
                         [r["P_mean"], r["P_sd"], r["comfort_mean"], r["comfort_sd"], r["confidence_mean"],
                          r["confidence_sd"]] for r in pdset["rows"]])

    sc = res["signals_csv_check"]
    L += ["## Cross-check with the protocol's signals.csv", ""]
    if "absent" in sc:
        L += [f"Skipped: {sc['absent']}.", ""]
    else:
        L += ["signals.csv (the C++ protocol's own per-signal summary: P, and the proxies' mean and SD over "
              "all the signal's rows) recomputed here from trials.csv; the largest absolute differences "
              "(signals.csv prints 9 significant digits):", ""]
        keys = ["P", "comfort_mean", "comfort_sd", "confidence_mean", "confidence_sd"]
        L += table(["folder", "signals"] + [f"max diff {k}" for k in keys],
                   [[r["dataset"], r["signals"]] + [r.get(f"max_abs_diff_{k}") for k in keys] for r in sc["rows"]])

    L += ["## Figures", ""]
    for f in figures:
        if f.endswith(".png"):
            L += [f"![{f[:-4]}]({f})", ""]
    return "\n".join(L).rstrip() + "\n"


def _write_text(path: str, text: str) -> None:
    tmp = os.path.join(os.path.dirname(path), "." + os.path.basename(path) + ".tmp")
    with open(tmp, "w", encoding="utf-8", newline="\n") as f:
        f.write(text)
    os.replace(tmp, path)


def write_report(proto: Protocol, out_dir: str, seed: int = BOOTSTRAP_SEED, n_resamples: int = 9999,
                 figures: bool = True) -> Dict:
    """Analyse `proto` and write out_dir/report.md, report.json and (figures=True) the figures."""
    from .figures import write_figures

    os.makedirs(out_dir, exist_ok=True)
    res = _jsonable(analyse(proto, seed=seed, n_resamples=n_resamples))
    figs = write_figures(res, proto, out_dir) if figures else []
    res["figures"] = figs
    _write_text(os.path.join(out_dir, "report.json"), json.dumps(res, indent=1, sort_keys=True) + "\n")
    _write_text(os.path.join(out_dir, "report.md"), render_markdown(res, figs))
    return res


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m duet_analysis.report", description=__doc__.split("\n")[0])
    ap.add_argument("dirs", nargs="+", metavar="DIR", help="duet protocol --out folder(s)")
    ap.add_argument("--out", help="where to write (default: DIR when only one)")
    ap.add_argument("--seed", type=int, default=BOOTSTRAP_SEED, help="bootstrap seed")
    ap.add_argument("--resamples", type=int, default=9999, help="bootstrap resamples")
    ap.add_argument("--no-figures", action="store_true")
    a = ap.parse_args(argv)
    if len(a.dirs) > 1 and not a.out:
        ap.error("--out is required with several folders")
    try:
        proto = load_protocol(a.dirs[0]) if len(a.dirs) == 1 else combine(a.dirs)
        out = a.out or a.dirs[0]
        write_report(proto, out, seed=a.seed, n_resamples=a.resamples, figures=not a.no_figures)
    except AnalysisInputError as e:
        print(f"duet_analysis.report: {e}", file=sys.stderr)
        return 2
    print(f"duet_analysis.report: wrote {os.path.join(out, 'report.md')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
