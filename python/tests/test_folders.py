"""load_trial, load_sweep, load_protocol on folders the built duet writes: DataFrames with units
attached, agreeing with the files they come from; and `pip install ./python`."""

import json
import os
import shutil
import subprocess
import sys

import numpy as np
import pytest

import duet_analysis as da


def test_trial_tables_carry_units_frames_and_meanings(duet_outputs):
    t = da.load_trial(duet_outputs["trial"])
    ts = t.timeseries
    with open(os.path.join(duet_outputs["trial"], "columns.json")) as f:
        columns = json.load(f)["files"]
    assert list(ts.columns) == [c["name"] for c in columns["timeseries.csv"]]
    # every column has a unit, a frame and a meaning; some spot checks against the C++ table
    for attr in ("units", "frames", "meanings"):
        assert set(ts.attrs[attr]) == set(ts.columns)
    assert ts.attrs["units"]["left_ft_fx"] == "N" and ts.attrs["frames"]["left_ft_fx"] == "base"
    assert ts.attrs["units"]["human_com_x"] == "m" and ts.attrs["frames"]["human_com_x"] == "world"
    assert t.unit("lag_s") == "s" and t.unit("kind") == "-"
    # 100 Hz samples (trial.sample_rate default) over the whole run, holds included
    assert np.allclose(np.diff(ts["t"]), 0.01, atol=1e-6)
    assert ts["t"].iloc[-1] == pytest.approx(t.summary["duration_s"], abs=0.011)
    assert t.config["trial.duration_s"] == 4 and t.summary["signals"] == "HW+SC"


def test_trial_events_and_steps_are_typed(duet_outputs):
    t = da.load_trial(duet_outputs["trial"])
    ev, st = t.events, t.steps
    assert str(ev["step"].dtype) == "Int64" and ev["t"].dtype == float
    cues = ev[(ev["actor"] == "robot") & (ev["kind"] == "cue")]
    assert len(cues) >= 1 and cues["hand"].isin(["left", "right"]).all()
    assert ev.loc[ev["kind"] == "liftoff", "foot"].notna().all()
    # steps.csv: the mean lag and the missed count are the summary's
    answered = st[st["outcome"] != "missed"]
    assert len(answered) >= 1
    assert answered["lag_s"].mean() == pytest.approx(t.summary["follower_mean_lag_s"], abs=1e-8)
    assert (st["outcome"] == "missed").sum() == t.summary["follower_missed_steps"]
    # each answered step's decision is a decision event of the follower
    decisions = set(ev.loc[(ev["actor"] == "human") & (ev["kind"] == "decision"), "t"])
    assert set(answered["follower_decision_t"]) <= decisions


def test_robot_alone_trial_has_no_follower_columns(duet_outputs):
    t = da.load_trial(duet_outputs["alone"])
    assert not any(c.startswith("human_") for c in t.timeseries.columns)
    assert t.steps["outcome"].isna().all()  # no follower: no outcome
    assert t.summary["partner"] == "none"


def test_sweep_table_and_points(duet_outputs):
    s = da.load_sweep(duet_outputs["sweep"])
    assert list(s.table["signal.f_d"]) == [0.5, 1.5]
    assert s.table.attrs["units"]["signal.f_d"] == "N"  # from a point's config.yaml
    assert s.table.attrs["units"]["peak_force_N"] == "N"
    assert s.table.attrs["units"]["comfort_proxy"] == "1"
    assert len(s.points) == 2
    p = s.point(1)
    assert p.config["signal.f_d"] == 1.5 and p.summary["partner"] == "none"


def test_protocol_frames_carry_units(duet_outputs):
    p = da.load_protocol(duet_outputs["protocol"])
    assert p.n_subjects == 2 and len(p.trials) == 2 * 13
    u = p.trials.attrs["units"]
    assert u["comfort_rating"] == "1" and u["peak_force_N"] == "N" and u["cue_lead_time_s"] == "s"
    assert p.participants.attrs["units"]["height_m"] == "m"
    # each run folder of the protocol is a trial folder
    runs = sorted(os.listdir(os.path.join(duet_outputs["protocol"], "runs")))
    run = da.load_trial(os.path.join(duet_outputs["protocol"], "runs", runs[0]))
    assert run.metrics["confidence_proxy"] is not None


def test_units_from_names():
    from duet_analysis.units import unit_of
    assert unit_of("hand.left.peak_force_rate_N_per_s") == "N/s"
    assert unit_of("ground.normal_damping_N_s_per_m") == "N s/m"
    assert unit_of("comfort_terms.timing.impulse_per_step_Ns") == "N s"
    assert unit_of("human_hand_jerk_rms_m_s3") == "m/s^3"
    assert unit_of("cue.visual_sway.magnitude") is None  # the name does not say


def test_pip_installs_the_package(tmp_path):
    """`pip install ./python` works (offline: Debian's setuptools, no build isolation)."""
    if subprocess.run([sys.executable, "-m", "pip", "--version"], capture_output=True).returncode != 0:
        pytest.skip("pip is not installed")
    src = tmp_path / "src"
    shutil.copytree(os.path.join(os.path.dirname(__file__), ".."), src,
                    ignore=shutil.ignore_patterns("__pycache__", "tests"))
    target = tmp_path / "site"
    r = subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--no-build-isolation", "--no-index",
                        "--target", str(target), str(src)], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    assert (target / "duet_analysis" / "folders.py").is_file()
    r = subprocess.run([sys.executable, "-c", "import duet_analysis, sys; print(duet_analysis.__file__)"],
                       capture_output=True, text=True, cwd=str(tmp_path), env=dict(os.environ, PYTHONPATH=str(target)))
    assert r.returncode == 0 and str(target) in r.stdout, r.stderr
