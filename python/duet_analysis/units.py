"""Units of duet's output columns that have no columns.json entry (sweep.csv, the protocol's
tables): from the name's unit suffix, the convention every duet key and metric follows
(docs/outputs.md, "Units from names")."""

from __future__ import annotations

from typing import Dict, Iterable, Optional

# Longest suffix first: "_N_per_s" before "_s", "_N_s_per_m" before "_m".
SUFFIX_UNITS = [
    ("_N_s_per_m", "N s/m"), ("_N_per_m", "N/m"), ("_N_per_s", "N/s"), ("_m_s3", "m/s^3"),
    ("_m_s2", "m/s^2"), ("_Nm", "N m"), ("_Ns", "N s"), ("_N", "N"), ("_J", "J"), ("_kg", "kg"),
    ("_rad", "rad"), ("_hz", "Hz"), ("_Hz", "Hz"), ("_s", "s"), ("_m", "m"),
]
# Dimensionless by name: the proxies, their terms' values, ratings, scores, shares and counts.
DIMENSIONLESS_WORDS = ("proxy", "rating", "agreement", "fraction", "posterior", "value", "score",
                       "chosen_", "steps", "ldlj", "confidence", "discount", "factor", "scale")


def unit_of(name: str) -> Optional[str]:
    """The unit a column's name states ("1" dimensionless), or None when the name does not say."""
    last = name.split(".")[-1]
    for suffix, unit in SUFFIX_UNITS:
        if last.endswith(suffix):
            return unit
    if any(w in last for w in DIMENSIONLESS_WORDS) or last == "x":
        return "1"
    return None


def units_of(names: Iterable[str], known: Optional[Dict[str, str]] = None) -> Dict[str, Optional[str]]:
    """{name: unit} for every name: `known` first (e.g. a configuration key's unit), else unit_of."""
    known = known or {}
    return {n: known.get(n, unit_of(n)) for n in names}
