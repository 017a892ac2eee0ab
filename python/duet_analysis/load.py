"""Loading a `duet protocol` output folder into tidy pandas DataFrames.

The data contract (file, column, unit, meaning) is README.md's "Data contract". Every problem
with the input raises AnalysisInputError with one line naming the file and the column.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Dict, Iterable, List, Optional

import numpy as np
import pandas as pd

from .units import units_of


class AnalysisInputError(ValueError):
    """A missing or malformed input: the message is one line naming the file and the column."""


# column -> kind: "int" (integer), "num" (real number), "str" (text)
REQUIRED_TRIAL_COLUMNS: Dict[str, str] = {
    "participant": "int",
    "position": "int",
    "trial": "int",
    "block": "int",
    "signals": "str",
    "comfort_rating": "num",
    "confidence_rating": "num",
    "chosen_best": "num",
    "chosen_worst": "num",
}
# Read when present (numbers; an empty field is a missing value).
OPTIONAL_TRIAL_COLUMNS: Dict[str, str] = {
    "comfort_proxy": "num",
    "confidence_proxy": "num",
    "peak_force_N": "num",
    "cue_lead_time_s": "num",
    "haptic_displacement_m": "num",
    "visual_torso_rad": "num",
    "cue_direction_agreement": "num",
    "safety_stop": "int",
    "fell": "int",
    "human_fell": "int",
    # the questionnaire's (README "Data contract"): 1 on every row of a block in which the participant
    # named no best (worst) trial.
    "abstained_best": "int",
    "abstained_worst": "int",
}
REQUIRED_PARTICIPANT_COLUMNS: Dict[str, str] = {
    "participant": "int",
    "dance_experience": "int",
    "robot_experience": "int",
}
OPTIONAL_PARTICIPANT_COLUMNS: Dict[str, str] = {
    "age": "num",
    "height_m": "num",
    "mass_kg": "num",
    "sex": "str",
    # the questionnaire's (README "Data contract")
    "comfort_pre": "num",
    "comfort_post": "num",
    "best_block": "blocks",
    "worst_block": "blocks",
    "dance_again": "int",
}

# Units of the protocol's columns whose names state none (units.py reads the rest from the name):
# ratings on the 1-5 scale and the 1-5 experience answers are scale points ("1").
PROTOCOL_UNITS: Dict[str, str] = {
    "participant": "1", "position": "1", "trial": "1", "block": "1", "signals": "-", "label": "-",
    "dataset": "-", "subject": "-", "run": "-", "sex": "-", "age": "year", "order": "-",
    "dance_experience": "1", "robot_experience": "1", "comfort_pre": "1", "comfort_post": "1",
    "best_block": "-", "worst_block": "-", "dance_again": "1", "position_in_block": "1",
    "safety_stop": "1", "fell": "1", "human_fell": "1", "abstained_best": "1", "abstained_worst": "1",
}

RATING_RANGE = (1.0, 5.0)
PICK_TOLERANCE = 1e-6


@dataclass
class Protocol:
    """One protocol folder, or several combined (see combine())."""

    trials: pd.DataFrame            # one row per subject x trial
    participants: pd.DataFrame      # one row per subject
    block_picks: Optional[pd.DataFrame]  # subject x block: best, worst weights (None: not in data)
    abstentions: pd.DataFrame       # subject x block: abstained_best, abstained_worst, source
    datasets: List[dict]            # name, dir, seed, participants
    absent: Dict[str, str] = field(default_factory=dict)  # section -> why it cannot be computed

    @property
    def n_subjects(self) -> int:
        return int(self.participants["subject"].nunique())

    def trial_table(self) -> pd.DataFrame:
        """trial id, block, signals, label: one row per trial, in trial-id order."""
        return (self.trials[["trial", "block", "signals", "label"]].drop_duplicates()
                .sort_values("trial").reset_index(drop=True))


def _err(path: str, column: Optional[str], message: str) -> AnalysisInputError:
    where = f"{path}: column '{column}': " if column else f"{path}: "
    return AnalysisInputError(where + message)


def _read_csv(path: str) -> pd.DataFrame:
    if not os.path.isfile(path):
        raise _err(path, None, "missing file")
    try:
        df = pd.read_csv(path, dtype=str, keep_default_na=False, na_filter=False)
    except pd.errors.EmptyDataError:
        raise _err(path, None, "empty file (no header)") from None
    except pd.errors.ParserError as e:
        raise _err(path, None, "not a CSV table: " + str(e).replace("\n", " ")) from None
    df.columns = [c.strip() for c in df.columns]
    return df


def _convert(df: pd.DataFrame, path: str, column: str, kind: str, required: bool) -> pd.Series:
    raw = df[column].astype(str).str.strip()
    if kind == "str":
        if required and (raw == "").any():
            row = int(np.flatnonzero((raw == "").to_numpy())[0]) + 2
            raise _err(path, column, f"line {row}: empty value")
        return raw
    if kind == "blocks":
        out = []
        for i, v in enumerate(raw):
            try:
                out.append(tuple(int(x) for x in v.split()))
            except ValueError:
                raise _err(path, column, f"line {i + 2}: '{v}' is not a space-separated list of "
                                         "block numbers") from None
        return pd.Series(out, index=df.index, dtype=object)
    values = pd.to_numeric(raw.where(raw != "", None), errors="coerce")
    bad = values.isna() & (raw != "")
    if bad.any():
        i = int(np.flatnonzero(bad.to_numpy())[0])
        raise _err(path, column, f"line {i + 2}: '{raw.iloc[i]}' is not a number")
    if required and values.isna().any():
        i = int(np.flatnonzero(values.isna().to_numpy())[0])
        raise _err(path, column, f"line {i + 2}: empty value")
    if not np.isfinite(values.dropna().to_numpy(dtype=float)).all():
        i = int(np.flatnonzero(~np.isfinite(values.fillna(0).to_numpy(dtype=float)))[0])
        raise _err(path, column, f"line {i + 2}: '{raw.iloc[i]}' is not finite")
    if kind == "int":
        nonint = values.notna() & (values != values.round())
        if nonint.any():
            i = int(np.flatnonzero(nonint.to_numpy())[0])
            raise _err(path, column, f"line {i + 2}: '{raw.iloc[i]}' is not an integer")
        return values.astype("Int64") if values.isna().any() else values.astype("int64")
    return values.astype(float)


def _typed(df: pd.DataFrame, path: str, required: Dict[str, str], optional: Dict[str, str]) -> pd.DataFrame:
    for c in required:
        if c not in df.columns:
            raise _err(path, c, "missing column")
    out = pd.DataFrame(index=df.index)
    for c, kind in required.items():
        out[c] = _convert(df, path, c, kind, True)
    for c, kind in optional.items():
        if c in df.columns:
            out[c] = _convert(df, path, c, kind, False)
    return out


def _check_range(s: pd.Series, path: str, column: str, lo: float, hi: float) -> None:
    bad = s.notna() & ((s < lo - PICK_TOLERANCE) | (s > hi + PICK_TOLERANCE))
    if bad.any():
        i = int(np.flatnonzero(bad.to_numpy())[0])
        raise _err(path, column, f"line {i + 2}: {s.iloc[i]} is outside [{lo:g}, {hi:g}]")


def _labels(trials: pd.DataFrame, path: str) -> Dict[int, str]:
    per = trials[["trial", "block", "signals"]].drop_duplicates()
    dup = per["trial"].duplicated(keep=False)
    if dup.any():
        t = int(per.loc[dup, "trial"].iloc[0])
        raise _err(path, "signals", f"trial {t} has different signals or blocks in different rows")
    per = per.sort_values("trial")
    labels = {}
    for sig, g in per.groupby("signals", sort=False):
        ids = list(g["trial"])
        for k, t in enumerate(ids):
            labels[int(t)] = sig if len(ids) == 1 else f"{sig} #{k + 1}"
    return labels


def load_protocol(directory: str, name: Optional[str] = None) -> Protocol:
    """Load one `duet protocol --out DIR` folder: trials.csv, participants.csv (both required),
    protocol.json (optional: its seed names the dataset)."""
    directory = os.path.abspath(directory)
    if not os.path.isdir(directory):
        raise _err(directory, None, "not a directory")
    tpath = os.path.join(directory, "trials.csv")
    ppath = os.path.join(directory, "participants.csv")
    jpath = os.path.join(directory, "protocol.json")
    seed = None
    if os.path.isfile(jpath):
        try:
            with open(jpath, encoding="utf-8") as f:
                info = json.load(f)
        except json.JSONDecodeError as e:
            raise _err(jpath, None, f"not JSON: {e}") from None
        seed = info.get("seed") if isinstance(info, dict) else None
    if name is None:
        name = f"seed{seed}" if seed is not None else os.path.basename(directory)

    t = _typed(_read_csv(tpath), tpath, REQUIRED_TRIAL_COLUMNS, OPTIONAL_TRIAL_COLUMNS)
    if t.empty:
        raise _err(tpath, None, "no rows")
    for c in ("comfort_rating", "confidence_rating"):
        _check_range(t[c], tpath, c, *RATING_RANGE)
    for c in ("chosen_best", "chosen_worst"):
        _check_range(t[c], tpath, c, 0.0, 1.0)
    _check_range(t["position"], tpath, "position", 1, np.inf)
    key = t.duplicated(["participant", "trial"])
    if key.any():
        i = int(np.flatnonzero(key.to_numpy())[0])
        raise _err(tpath, "trial", f"line {i + 2}: participant {t['participant'].iloc[i]} has trial "
                                   f"{t['trial'].iloc[i]} twice")
    if t.duplicated(["participant", "position"]).any():
        i = int(np.flatnonzero(t.duplicated(["participant", "position"]).to_numpy())[0])
        raise _err(tpath, "position", f"line {i + 2}: participant {t['participant'].iloc[i]} has "
                                      f"position {t['position'].iloc[i]} twice")
    all_trials = set(t["trial"])
    for pid, g in t.groupby("participant"):
        lack = sorted(all_trials - set(g["trial"]))
        if lack:
            raise _err(tpath, "trial", f"participant {pid} lacks trial(s) {lack} (the analyses need "
                                       "every participant in every trial)")
    labels = _labels(t, tpath)
    t["label"] = t["trial"].map(labels)
    # Picks: weights 1/n over the n trials named; per participant and block they sum to 1 or 0.
    sums = t.groupby(["participant", "block"])[["chosen_best", "chosen_worst"]].sum()
    for c in ("chosen_best", "chosen_worst"):
        bad = sums[c] > 1 + PICK_TOLERANCE
        if bad.any():
            pid, blk = bad[bad].index[0]
            raise _err(tpath, c, f"participant {pid} block {blk}: picks sum to {sums.loc[(pid, blk), c]:g} "
                                 "> 1 (each of n named trials weighs 1/n)")
    first = t.groupby(["participant", "block"])["position"].transform("min")
    t["position_in_block"] = t["position"] - first + 1
    t["score"] = 3.0 + 2.0 * (t["chosen_best"] - t["chosen_worst"])  # one participant's P term

    p = _typed(_read_csv(ppath), ppath, REQUIRED_PARTICIPANT_COLUMNS, OPTIONAL_PARTICIPANT_COLUMNS)
    if p["participant"].duplicated().any():
        i = int(np.flatnonzero(p["participant"].duplicated().to_numpy())[0])
        raise _err(ppath, "participant", f"line {i + 2}: participant {p['participant'].iloc[i]} twice")
    missing = sorted(set(t["participant"]) - set(p["participant"]))
    if missing:
        raise _err(ppath, "participant", f"participant(s) {missing} of trials.csv are not listed")
    p = p[p["participant"].isin(set(t["participant"]))].copy()
    for c in ("dance_experience", "robot_experience"):
        _check_range(p[c], ppath, c, 1, 5)
    for c in ("comfort_pre", "comfort_post"):
        if c in p:
            _check_range(p[c], ppath, c, *RATING_RANGE)
    blocks = sorted(set(t["block"]))
    for c in ("best_block", "worst_block"):
        if c in p:
            for i, v in enumerate(p[c]):
                if any(b not in blocks for b in v) or len(set(v)) != len(v):
                    raise _err(ppath, c, f"line {i + 2}: '{' '.join(map(str, v))}' names a block not "
                                         f"in {blocks} or one twice")

    for df in (t, p):
        df.insert(0, "dataset", name)
        df.insert(1, "subject", name + ":" + df["participant"].astype(str))
    absent: Dict[str, str] = {}

    # Abstention: the abstained_* columns when present, otherwise derived (no pick in the block).
    ab = t.groupby(["dataset", "subject", "block"]).agg(
        best=("chosen_best", "sum"), worst=("chosen_worst", "sum")).reset_index()
    if "abstained_best" in t and "abstained_worst" in t:
        flags = t.groupby(["dataset", "subject", "block"])[["abstained_best", "abstained_worst"]].max()
        ab = ab.merge(flags.reset_index(), on=["dataset", "subject", "block"])
        ab["source"] = "column"
    else:
        ab["abstained_best"] = (ab["best"] <= PICK_TOLERANCE).astype(int)
        ab["abstained_worst"] = (ab["worst"] <= PICK_TOLERANCE).astype(int)
        ab["source"] = "derived"
    ab = ab.drop(columns=["best", "worst"])

    if "best_block" in p and "worst_block" in p:
        rows = []
        for _, r in p.iterrows():
            for b in blocks:
                nb, nw = len(r["best_block"]), len(r["worst_block"])
                rows.append({"dataset": name, "subject": r["subject"], "block": b,
                             "best": (1.0 / nb if b in r["best_block"] else 0.0) if nb else 0.0,
                             "worst": (1.0 / nw if b in r["worst_block"] else 0.0) if nw else 0.0})
        block_picks: Optional[pd.DataFrame] = pd.DataFrame(rows)
    else:
        block_picks = None
        absent["block_question"] = ("participants.csv has no best_block/worst_block columns (the "
                                    "protocol does not ask the best/worst block question yet)")
    if not ("comfort_pre" in p and "comfort_post" in p):
        absent["general_comfort"] = ("participants.csv has no comfort_pre/comfort_post columns (the "
                                     "protocol does not ask the general-comfort question yet)")
    if "dance_again" not in p:
        absent["dance_again"] = "participants.csv has no dance_again column"
    datasets = [{"name": name, "dir": directory, "seed": seed, "participants": int(p.shape[0])}]
    for df in (t, p):  # units attached (df.attrs["units"]), as load_trial's and load_sweep's frames
        df.attrs["units"] = units_of(df.columns, PROTOCOL_UNITS)
    return Protocol(t.reset_index(drop=True), p.reset_index(drop=True), block_picks, ab, datasets, absent)


def combine(directories_or_protocols: Iterable) -> Protocol:
    """Pool several protocol folders (e.g. seeds 1-3) into one Protocol: each folder's participants
    are distinct subjects ('seed1:4', 'seed2:4', ...); the trial sets must be the same."""
    protos = [x if isinstance(x, Protocol) else load_protocol(x) for x in directories_or_protocols]
    if not protos:
        raise AnalysisInputError("combine: no protocol folders given")
    names = [d["name"] for pr in protos for d in pr.datasets]
    if len(set(names)) != len(names):
        # rename by position so subjects stay distinct (two folders with the same seed)
        renamed = []
        for k, pr in enumerate(protos):
            new = f"{pr.datasets[0]['name']}#{k + 1}"
            t, p = pr.trials.copy(), pr.participants.copy()
            for df in (t, p):
                df["dataset"] = new
                df["subject"] = new + ":" + df["participant"].astype(str)
            ab = pr.abstentions.copy()
            ab["dataset"] = new
            ab["subject"] = new + ":" + ab["subject"].str.split(":").str[-1]
            bp = None
            if pr.block_picks is not None:
                bp = pr.block_picks.copy()
                bp["dataset"] = new
                bp["subject"] = new + ":" + bp["subject"].str.split(":").str[-1]
            renamed.append(Protocol(t, p, bp, ab, [dict(pr.datasets[0], name=new)], dict(pr.absent)))
        protos = renamed
    ref = protos[0].trial_table()
    for pr in protos[1:]:
        other = pr.trial_table()
        if not ref.equals(other):
            raise AnalysisInputError(f"{pr.datasets[0]['dir']}/trials.csv: column 'trial': its trials "
                                     "(id, block, signals) differ from the first folder's")
    trials = pd.concat([pr.trials for pr in protos], ignore_index=True)
    parts = pd.concat([pr.participants for pr in protos], ignore_index=True)
    ab = pd.concat([pr.abstentions for pr in protos], ignore_index=True)
    absent: Dict[str, str] = {}
    for pr in protos:
        absent.update(pr.absent)
    bps = [pr.block_picks for pr in protos]
    bp = pd.concat(bps, ignore_index=True) if all(b is not None for b in bps) else None
    if bp is None and "block_question" not in absent:
        absent["block_question"] = "not every folder has best_block/worst_block"
    return Protocol(trials, parts, bp, ab, [d for pr in protos for d in pr.datasets], absent)
