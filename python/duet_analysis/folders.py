"""Loading a `duet trial` (or walk, render) folder and a `duet sweep` folder into pandas
DataFrames with their units attached: `df.attrs["units"]` maps every column to its unit ("1"
dimensionless, "-" a word; None where the files do not say), and for a trial's tables also
`df.attrs["frames"]` and `df.attrs["meanings"]`, all from the folder's columns.json
(docs/outputs.md defines every file, key and column)."""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Dict, List, Optional

import pandas as pd

from .load import AnalysisInputError
from .units import units_of

# events.csv and steps.csv columns that hold words; every other column is a number (empty: none).
_WORD_COLUMNS = {"actor", "kind", "foot", "hand", "channel", "text", "outcome"}
_COUNT_COLUMNS = {"step", "box_step", "follower_box_step"}


def _read_json(path: str) -> dict:
    if not os.path.isfile(path):
        raise AnalysisInputError(f"{path}: missing file")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise AnalysisInputError(f"{path}: not JSON: {e}") from None


def _read_config(path: str) -> Dict[str, object]:
    """config.yaml's `key: value  # unit` lines as {key: value}; numbers as numbers."""
    config: Dict[str, object] = {}
    if not os.path.isfile(path):
        return config
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.split("#", 1)[0].strip()
            if not line or ":" not in line:
                continue
            key, value = (s.strip() for s in line.split(":", 1))
            try:
                config[key] = int(value) if value.lstrip("-").isdigit() else float(value)
            except ValueError:
                config[key] = value
    return config


def _config_units(path: str) -> Dict[str, str]:
    """config.yaml's unit comments: {key: unit}."""
    units: Dict[str, str] = {}
    if os.path.isfile(path):
        with open(path, encoding="utf-8") as f:
            for line in f:
                if line.startswith("#") or "#" not in line or ":" not in line:
                    continue
                body, unit = line.split("#", 1)
                units[body.split(":", 1)[0].strip()] = unit.strip()
    return units


def _table(path: str, described: Optional[List[dict]]) -> pd.DataFrame:
    """A CSV of the trial folder, typed by its columns and described by columns.json's entries."""
    if not os.path.isfile(path):
        raise AnalysisInputError(f"{path}: missing file")
    # Only an empty field is missing (a word such as "none" is a value).
    df = pd.read_csv(path, dtype={c: str for c in _WORD_COLUMNS}, keep_default_na=False, na_values=[""])
    for c in df.columns:
        if c in _COUNT_COLUMNS:
            df[c] = df[c].astype("Int64")
    described = described or []
    names = [d["name"] for d in described]
    if names and names != list(df.columns):
        raise AnalysisInputError(f"{path}: columns {list(df.columns)} differ from columns.json's {names}")
    df.attrs["units"] = {d["name"]: d["unit"] for d in described}
    df.attrs["frames"] = {d["name"]: d["frame"] for d in described}
    df.attrs["meanings"] = {d["name"]: d["meaning"] for d in described}
    return df


@dataclass
class Trial:
    """One trial folder: its three tables (DataFrames with units), summary, metrics, configuration."""

    dir: str
    timeseries: pd.DataFrame  # one row per sample
    events: pd.DataFrame      # one row per event, typed columns (empty: not applicable)
    steps: pd.DataFrame       # one row per robot step, with the follower's answer
    summary: dict
    metrics: dict             # metrics.json's "metrics" ({} if the folder has none)
    config: Dict[str, object] = field(default_factory=dict)  # config.yaml, key -> value

    def unit(self, column: str) -> Optional[str]:
        """The unit of a column of any of the three tables."""
        for df in (self.timeseries, self.events, self.steps):
            if column in df.attrs.get("units", {}):
                return df.attrs["units"][column]
        raise KeyError(column)


def load_trial(directory: str) -> Trial:
    """Load a trial folder (duet trial, walk, render; a sweep point; a protocol run)."""
    directory = os.path.abspath(directory)
    if not os.path.isdir(directory):
        raise AnalysisInputError(f"{directory}: not a directory")
    columns = _read_json(os.path.join(directory, "columns.json")).get("files", {})
    tables = {name: _table(os.path.join(directory, name), columns.get(name))
              for name in ("timeseries.csv", "events.csv", "steps.csv")}
    mpath = os.path.join(directory, "metrics.json")
    metrics = _read_json(mpath).get("metrics", {}) if os.path.isfile(mpath) else {}
    return Trial(directory, tables["timeseries.csv"], tables["events.csv"], tables["steps.csv"],
                 _read_json(os.path.join(directory, "summary.json")), metrics,
                 _read_config(os.path.join(directory, "config.yaml")))


@dataclass
class Sweep:
    """One sweep folder: sweep.csv (one row per point) with units, sweep.json, the point folders."""

    dir: str
    table: pd.DataFrame
    info: dict
    points: List[str]  # the point folders, in point order

    def point(self, i: int) -> Trial:
        return load_trial(self.points[i])


def load_sweep(directory: str) -> Sweep:
    """Load a `duet sweep --out DIR` folder. The grid keys' units come from a point's config.yaml,
    the metrics' from their names (units.py)."""
    directory = os.path.abspath(directory)
    path = os.path.join(directory, "sweep.csv")
    if not os.path.isfile(path):
        raise AnalysisInputError(f"{path}: missing file")
    table = pd.read_csv(path, dtype={"partner": str, "signals": str})
    info = _read_json(os.path.join(directory, "sweep.json"))
    points = sorted(os.path.join(directory, d) for d in os.listdir(directory)
                    if d.startswith("point_") and os.path.isdir(os.path.join(directory, d)))
    known = _config_units(os.path.join(points[0], "config.yaml")) if points else {}
    known.update({"point": "1", "signals": "-", "partner": "-"})
    table.attrs["units"] = units_of(table.columns, known)
    return Sweep(directory, table, info, points)
