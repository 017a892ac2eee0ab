"""Fixtures: small synthetic protocol folders in `duet protocol`'s format (generated into
tmp_path by a seeded numpy Generator; no simulation output is committed)."""

import csv
import json
import os
import sys

import numpy as np
import pytest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))

# method.md section 6: trial id -> (block, signals); the study's repeated HW+HD is trials 5 and 6.
STUDY_TRIALS = [(1, "NS"), (1, "HW"), (1, "HD"), (1, "TR"), (1, "HW+HD"), (1, "HW+HD"), (1, "HW+TR"),
                (1, "HW+HD+TR"), (2, "SC"), (2, "SD"), (3, "HW+SC"), (3, "HD+SC"), (3, "TR+SC")]

# The header `duet protocol` (b5c420b) writes.
TRIALS_HEADER = ["participant", "position", "trial", "block", "signals", "run", "comfort_proxy",
                 "confidence_proxy", "comfort_rating", "confidence_rating", "chosen_best", "chosen_worst",
                 "peak_force_N", "cue_lead_time_s", "haptic_displacement_m", "visual_torso_rad",
                 "cue_direction_agreement", "safety_stop", "fell", "human_fell"]
PARTICIPANTS_HEADER = ["participant", "sex", "age", "height_m", "mass_kg", "dance_experience",
                       "robot_experience", "force_threshold_factor", "displacement_threshold_factor",
                       "torso_threshold_factor", "arm_stiffness_scale", "reaction_time_scale", "order"]


def write_protocol(directory, n=8, seed=1, proposed=False, trials=STUDY_TRIALS):
    """A protocol folder of n participants: ratings 1-5 drawn per (participant, trial) with a per-trial
    offset, picks of the block's best/worst by rating sum with ties named together (weights 1/n)
    and abstention when every trial of the block ties. proposed=True adds the proposed columns
    (abstained_*, comfort_pre/post, best_block/worst_block, dance_again)."""
    rng = np.random.default_rng(seed)
    os.makedirs(directory, exist_ok=True)
    offs_c = rng.normal(0, 1, len(trials))
    offs_k = rng.normal(0, 1, len(trials))
    trows, prows = [], []
    for pid in range(1, n + 1):
        order = []
        for b in sorted({b for b, _ in trials}):
            ids = [i + 1 for i, (bb, _) in enumerate(trials) if bb == b]
            order += list(rng.permutation(ids))
        rows = []
        for k, tid in enumerate(order):
            b, sig = trials[tid - 1]
            c = int(np.clip(np.rint(3.5 + offs_c[tid - 1] + rng.normal(0, 0.8)), 1, 5))
            f = int(np.clip(np.rint(3.0 + offs_k[tid - 1] + 0.1 * k + rng.normal(0, 0.8)), 1, 5))
            rows.append({"participant": pid, "position": k + 1, "trial": tid, "block": b, "signals": sig,
                         "run": f"run_{tid:03d}", "comfort_proxy": f"{(c - 1) / 4 + rng.normal(0, 0.05):.9g}",
                         "confidence_proxy": f"{(f - 1) / 4:.9g}", "comfort_rating": c, "confidence_rating": f,
                         "chosen_best": 0, "chosen_worst": 0, "peak_force_N": f"{rng.uniform(15, 30):.9g}",
                         "cue_lead_time_s": "" if sig == "NS" else "0.5", "haptic_displacement_m": "",
                         "visual_torso_rad": "", "cue_direction_agreement": "", "safety_stop": 0, "fell": 0,
                         "human_fell": 0})
        for b in sorted({r["block"] for r in rows}):
            blk = [r for r in rows if r["block"] == b]
            s = np.array([r["comfort_rating"] + r["confidence_rating"] for r in blk])
            if s.max() > s.min():
                best = [r for r, v in zip(blk, s) if v == s.max()]
                worst = [r for r, v in zip(blk, s) if v == s.min()]
                for r in best:
                    r["chosen_best"] = 1.0 / len(best)
                for r in worst:
                    r["chosen_worst"] = 1.0 / len(worst)
            for r in blk:
                r["abstained_best"] = int(s.max() == s.min())
                r["abstained_worst"] = int(s.max() == s.min())
        trows += rows
        p = {"participant": pid, "sex": "female" if pid % 2 else "male", "age": int(rng.integers(21, 45)),
             "height_m": f"{rng.normal(1.7, 0.07):.9g}", "mass_kg": f"{rng.normal(75, 12):.9g}",
             "dance_experience": int(rng.integers(1, 6)), "robot_experience": int(rng.integers(1, 6)),
             "force_threshold_factor": 1, "displacement_threshold_factor": 1, "torso_threshold_factor": 1,
             "arm_stiffness_scale": 1, "reaction_time_scale": 1, "order": " ".join(map(str, order))}
        if proposed:
            pre = int(rng.integers(3, 6))
            p.update(comfort_pre=pre, comfort_post=int(np.clip(pre + rng.integers(-1, 2), 1, 5)),
                     best_block=" ".join(map(str, sorted(rng.choice([1, 2, 3], size=int(rng.integers(0, 3)),
                                                                    replace=False)))),
                     worst_block=str(int(rng.integers(1, 4))), dance_again=int(rng.integers(0, 2)))
        prows.append(p)
    th = TRIALS_HEADER + (["abstained_best", "abstained_worst"] if proposed else [])
    ph = PARTICIPANTS_HEADER + (["comfort_pre", "comfort_post", "best_block", "worst_block", "dance_again"]
                                if proposed else [])
    with open(os.path.join(directory, "trials.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, th, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        for r in trows:
            w.writerow({k: (f"{v:.9g}" if isinstance(v, float) else v) for k, v in r.items()})
    with open(os.path.join(directory, "participants.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, ph, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        w.writerows(prows)
    # signals.csv as the C++ protocol writes it (P per signal: mean of its trials' P; proxies over all rows)
    with open(os.path.join(directory, "signals.csv"), "w") as f:
        f.write("signals,trials,ratings,comfort_mean,comfort_sd,confidence_mean,confidence_sd,P\n")
        for sig in dict.fromkeys(s for _, s in trials):
            g = [r for r in trows if r["signals"] == sig]
            c = np.array([float(r["comfort_proxy"]) for r in g])
            k = np.array([float(r["confidence_proxy"]) for r in g])
            P = np.mean([3 + 2 * (r["chosen_best"] - r["chosen_worst"]) for r in g])
            ntr = len({r["trial"] for r in g})
            f.write(f"{sig},{ntr},{len(g)},{c.mean():.9g},{c.std(ddof=1):.9g},{k.mean():.9g},"
                    f"{k.std(ddof=1):.9g},{P:.9g}\n")
    with open(os.path.join(directory, "protocol.json"), "w") as f:
        json.dump({"participants": n, "seed": seed, "partner": "human", "runs": n * len(trials)}, f)
    return directory


@pytest.fixture
def proto_dir(tmp_path):
    return write_protocol(str(tmp_path / "proto"), n=8, seed=3)


@pytest.fixture
def proto_dir_proposed(tmp_path):
    return write_protocol(str(tmp_path / "proto_p"), n=10, seed=5, proposed=True)


# --- Folders written by the built duet (python/CMakeLists.txt passes DUET_CLI, the executable;
# outside ctest, set DUET_CLI or build into ../../build). Each is made once per test session.

import subprocess

_DEFAULT_CLI = os.path.join(os.path.dirname(__file__), "..", "..", "build", "cli", "duet")


def duet_cli():
    """The built duet executable, or None."""
    path = os.environ.get("DUET_CLI") or _DEFAULT_CLI
    return path if os.path.isfile(path) and os.access(path, os.X_OK) else None


def run_duet(*args):
    cli = duet_cli()
    if cli is None:
        pytest.skip("no built duet (set DUET_CLI)")
    r = subprocess.run([cli, "--quiet", *args], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return r


@pytest.fixture(scope="session")
def duet_outputs(tmp_path_factory):
    """A coupled trial (HW+SC, 4 s), a robot-alone trial, a 2-point sweep and a 2-participant
    protocol of 3-s trials (the shortest in which every follower steps), made by the built duet."""
    root = tmp_path_factory.mktemp("duet_outputs")
    out = {k: str(root / k) for k in ("trial", "alone", "sweep", "protocol")}
    run_duet("trial", "--signals", "HW+SC", "--duration", "4", "--out", out["trial"])
    run_duet("trial", "--signals", "HD", "--partner", "none", "--duration", "2", "--out", out["alone"])
    run_duet("sweep", "--signals", "HW", "--grid", "signal.f_d=0.5:1.5:2", "--set", "trial.duration_s=1",
             "--set", "trial.partner=none", "--jobs", "2", "--out", out["sweep"])
    run_duet("protocol", "--participants", "2", "--set", "trial.duration_s=3", "--jobs", "2", "--no-report",
             "--out", out["protocol"])
    return out
