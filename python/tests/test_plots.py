"""duet plot's figures (plots.py) and their kept scripts, on folders the built duet writes
(conftest.duet_outputs) and on the synthetic protocol folder: every line equals its CSV column,
every shaded span a steps.csv window (read here with the csv module, not through the package),
titles name the signals and seed, axes carry the units; the entry point writes PNG + PDF + script
per figure and the scripts redraw the same bytes headless, from wherever the folder moves."""

import csv
import json
import os
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

from conftest import run_duet

import duet_analysis.plots as plots
from duet_analysis import AnalysisInputError
from duet_analysis.plot import main as plot_main

PACKAGE_PARENT = os.path.join(os.path.dirname(__file__), "..")


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def column(rows, name):
    return np.array([float(r[name]) if r[name] != "" else np.nan for r in rows])


# pandas' C parser (the loaders') may round a 9-digit field one ulp off Python's float(): 2 ulp.
ULP2 = 4.5e-16


def assert_same(actual, expected, **kw):
    np.testing.assert_allclose(actual, expected, rtol=ULP2, atol=0, **kw)


def lines_by_gid(fig):
    return {ln.get_gid(): ln for ax in fig.axes for ln in ax.get_lines() if ln.get_gid()}


def spans(ax, gid):
    """(x0, x1) of the axes' rectangles with this gid, in time order."""
    return sorted((p.get_x(), p.get_x() + p.get_width()) for p in ax.patches if p.get_gid() == gid)


def expected_windows(folder):
    """steps.csv's windows as the figures should shade them (an open window ends at the last sample)."""
    steps = read_csv(os.path.join(folder, "steps.csv"))
    end = float(read_csv(os.path.join(folder, "timeseries.csv"))[-1]["t"])
    out = {}
    for kind, a, b in (("cue", "cue_onset_t", "landing_t"), ("robot_step", "liftoff_t", "landing_t"),
                       ("follower_step", "follower_liftoff_t", "follower_landing_t")):
        out[kind] = sorted((float(r[a]), float(r[b]) if r[b] else end) for r in steps if r[a])
    return out


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and head[12:16] == b"IHDR", path
    return struct.unpack(">II", head[16:24])


def assert_pdf(path):
    with open(path, "rb") as f:
        data = f.read()
    assert data.startswith(b"%PDF-") and b"%%EOF" in data[-32:], path


@pytest.fixture(scope="session")
def sweep2(tmp_path_factory):
    """A 2 x 2 robot-alone sweep over two grid keys (the heatmaps)."""
    out = str(tmp_path_factory.mktemp("sweep2") / "sweep")
    run_duet("sweep", "--signals", "HW", "--grid", "signal.f_d=0.5:1.5:2", "--grid", "signal.delta_d=0:0.05:2",
             "--set", "trial.duration_s=1", "--set", "trial.partner=none", "--jobs", "2", "--out", out)
    return out


# --- trial figures -------------------------------------------------------------------------------

def test_trial_figures_draw_the_csv_columns_with_units(duet_outputs):
    folder = duet_outputs["trial"]
    ts = read_csv(os.path.join(folder, "timeseries.csv"))
    t = column(ts, "t")
    trial = plots.load_trial(folder)
    with plots.style():
        figs = {name: getattr(plots, name)(trial) for name in ("hand_forces", "trajectories", "torso", "follower")}
    expect = {
        "hand_forces": [f"{s}_ft_f{a}" for s in ("left", "right") for a in "xyz"]
        + [f"human_{s}_f{a}" for s in ("left", "right") for a in "xyz"],
        "trajectories": [f"{p}{s}_hand_{a}" for p in ("", "human_") for s in ("left", "right") for a in "xyz"]
        + ["robot_com_x", "robot_com_y", "human_com_x", "human_com_y"],
        "torso": ["torso_yaw", "torso_pitch"],
    }
    for name, cols in expect.items():
        lines = lines_by_gid(figs[name])
        for c in cols:
            assert c in lines, (name, c)
            assert_same(lines[c].get_xdata(), t)
            assert_same(lines[c].get_ydata(), column(ts, c))
    # Units and frames from columns.json: the robot's wrist F/T in its base frame, the follower's in the world.
    labels = [ax.get_ylabel() for ax in figs["hand_forces"].axes]
    assert "Fx (N, base)" in labels and "Fx (N, world)" in labels
    assert "torso yaw (rad, joint)" in [ax.get_ylabel() for ax in figs["torso"].axes]
    assert "COM (m, world)" in [ax.get_ylabel() for ax in figs["trajectories"].axes]
    # Two columns side by side: robot and follower.
    assert figs["trajectories"].axes[0].get_title() == "robot's hands and centre of mass"
    assert figs["trajectories"].axes[1].get_title() == "follower's hands and centre of mass"
    with open(os.path.join(folder, "summary.json")) as f:
        summary = json.load(f)
    for fig in figs.values():
        title = fig._suptitle.get_text()
        assert f"signals {summary['signals']}" in title and f"seed {summary['seed']}" in title, title
        assert "with the follower" in title


def test_trial_figures_shade_the_steps_csv_windows(duet_outputs):
    folder = duet_outputs["trial"]
    want = expected_windows(folder)
    assert want["cue"] and want["robot_step"] and want["follower_step"]  # a 4-s HW+SC trial steps twice
    trial = plots.load_trial(folder)
    with plots.style():
        for name in ("hand_forces", "trajectories", "torso"):
            for ax in getattr(plots, name)(trial).axes:
                for kind, w in want.items():
                    np.testing.assert_allclose(spans(ax, kind), w, rtol=0, atol=1e-12, err_msg=f"{name} {kind}")
        fol = plots.follower(trial)
    # The follower's timeline: one row per kind, each window once.
    for kind, w in want.items():
        np.testing.assert_allclose(spans(fol.axes[0], kind), w, rtol=0, atol=1e-12)
    # Its decisions at events.csv's times and posteriors.
    ev = [r for r in read_csv(os.path.join(folder, "events.csv")) if r["actor"] == "human"]
    lines = lines_by_gid(fol)
    for kind in ("decision", "commit"):
        rows = [r for r in ev if r["kind"] == kind]
        assert rows, kind
        assert_same(lines[kind].get_xdata(), column(rows, "t"))
        assert_same(lines[kind].get_ydata(), column(rows, "confidence"))
    steps = read_csv(os.path.join(folder, "steps.csv"))
    assert_same(lines["follower_decision_t"].get_xdata(), column(steps, "follower_decision_t"))


def test_robot_alone_has_one_column_and_no_follower_figure(duet_outputs):
    trial = plots.load_trial(duet_outputs["alone"])
    with plots.style():
        fig = plots.trajectories(trial)
        assert len(fig.axes) == 4  # x, y, z, COM of the robot only
        assert "robot alone" in fig._suptitle.get_text() and "signals HD" in fig._suptitle.get_text()
        assert not any(g.startswith("human_") for g in lines_by_gid(fig))
        with pytest.raises(AnalysisInputError, match="summary.json: partner 'none'"):
            plots.follower(trial)
    assert [s.name for s in plots.figure_specs("trial", trial)] == ["hand_forces", "trajectories", "torso"]


# --- sweep figures -------------------------------------------------------------------------------

def test_sweep_lines_over_one_key(duet_outputs):
    folder = duet_outputs["sweep"]
    rows = read_csv(os.path.join(folder, "sweep.csv"))
    sweep = plots.load_sweep(folder)
    with plots.style():
        fig = plots.sweep_lines(sweep, "peak_force_N")
    (ln,) = fig.axes[0].get_lines()
    order = np.argsort(column(rows, "signal.f_d"))
    assert_same(ln.get_xdata(), column(rows, "signal.f_d")[order])
    assert_same(ln.get_ydata(), column(rows, "peak_force_N")[order])
    assert fig.axes[0].get_xlabel() == "signal.f_d (N)"  # the key's unit from config.yaml
    assert fig.axes[0].get_ylabel() == "peak_force_N (N)"
    assert "signals HW" in fig._suptitle.get_text() and "seed 1" in fig._suptitle.get_text()
    names = [s.name for s in plots.figure_specs("sweep", sweep)]
    assert "lines_peak_force_N" in names and not any(n.startswith("heatmap_") for n in names)


def test_sweep_heatmap_over_two_keys_with_colour_bar(sweep2):
    rows = read_csv(os.path.join(sweep2, "sweep.csv"))
    sweep = plots.load_sweep(sweep2)
    metric = "robot_hand_jerk_rms_m_s3"  # nonzero at every point of a 1-s trial (the hands' hold)
    with plots.style():
        fig = plots.sweep_heatmap(sweep, metric)
    ax, cbar = fig.axes
    img = ax.get_images()[0].get_array()
    want = {(float(r["signal.delta_d"]), float(r["signal.f_d"])): float(r[metric]) for r in rows}
    ys = [float(t.get_text()) for t in ax.get_yticklabels()]
    xs = [float(t.get_text()) for t in ax.get_xticklabels()]
    assert sorted(xs) == [0.5, 1.5] and sorted(ys) == [0.0, 0.05]
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            assert_same(img[i, j], want[(y, x)], err_msg=str((x, y)))
    assert ax.get_xlabel() == "signal.f_d (N)" and ax.get_ylabel() == "signal.delta_d (m)"
    assert cbar.get_ylabel() == f"{metric} (m/s^3)"
    # A 1-s trial's metrics are alike at every point; the point number is not: each cell holds its own.
    with plots.style():
        img = plots.sweep_heatmap(sweep, "point").axes[0].get_images()[0].get_array()
    points = {(float(r["signal.delta_d"]), float(r["signal.f_d"])): int(r["point"]) for r in rows}
    assert sorted(points.values()) == [0, 1, 2, 3]
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            assert img[i, j] == points[(y, x)], (x, y)
    assert "heatmap_" + metric in [s.name for s in plots.figure_specs("sweep", sweep)]


# --- protocol figures ----------------------------------------------------------------------------

def test_protocol_figures(proto_dir):
    sig = read_csv(os.path.join(proto_dir, "signals.csv"))
    pf = plots.load_protocol_folder(proto_dir)
    with plots.style():
        fig = plots.protocol_signals(pf)
        for ax, c in zip(fig.axes, ("comfort_mean", "confidence_mean")):
            heights = [p.get_height() for p in ax.patches if p.get_gid() == c]
            assert_same(heights, column(sig, c))
        P = [p.get_y() + p.get_height() for p in fig.axes[2].patches if p.get_gid() == "P"]
        np.testing.assert_allclose(P, column(sig, "P"), rtol=0, atol=1e-12)  # bars from 1 up
        assert [t.get_text() for t in fig.axes[2].get_xticklabels()] == [r["signals"] for r in sig]
        assert "seed 3, 8 participants" in fig._suptitle.get_text()
        # The report's figures, reused: the same drawing functions as report.py's.
        for name in ("ratings_by_trial", "picks_by_position", "background_heatmaps"):
            assert getattr(plots, name)(pf).axes


# --- the entry point and the kept scripts --------------------------------------------------------

def test_plot_writes_png_pdf_and_scripts_that_redraw_the_same_bytes(duet_outputs, tmp_path, capsys):
    folder = str(tmp_path / "trial")
    shutil.copytree(duet_outputs["trial"], folder)
    assert plot_main(["--", folder]) == 0
    printed = capsys.readouterr().out.split()
    names = ["hand_forces", "trajectories", "torso", "follower"]
    assert printed == [os.path.join(folder, n + e) for n in names for e in (".png", ".pdf", ".py")]
    # figsize (in) x savefig.dpi 120
    sizes = {"hand_forces": (1080, 780), "trajectories": (1080, 960), "torso": (720, 480), "follower": (960, 780)}
    first = {}
    for n in names:
        assert png_size(os.path.join(folder, n + ".png")) == sizes[n], n
        assert_pdf(os.path.join(folder, n + ".pdf"))
        for e in (".png", ".pdf"):
            with open(os.path.join(folder, n + e), "rb") as f:
                first[n + e] = f.read()
    assert not [f for f in os.listdir(folder) if f.endswith(".tmp")]
    # Move the folder, delete the figures, run each script headless from elsewhere, with the
    # package found only through the script's own fallback path (no PYTHONPATH).
    moved = str(tmp_path / "elsewhere" / "t")
    shutil.move(folder, moved)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MPLBACKEND"] = "Agg"
    for n in names:
        for e in (".png", ".pdf"):
            os.remove(os.path.join(moved, n + e))
        r = subprocess.run([sys.executable, os.path.join(moved, n + ".py")], cwd=str(tmp_path), env=env,
                           capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        for e in (".png", ".pdf"):
            with open(os.path.join(moved, n + e), "rb") as f:
                assert f.read() == first[n + e], n + e  # byte for byte (figures.METADATA: no dates)


def test_out_folder_scripts_name_the_data_relative_to_themselves(duet_outputs, tmp_path, capsys):
    root = tmp_path / "study"
    shutil.copytree(duet_outputs["sweep"], root / "sweep")
    out = root / "figs" / "sweep"
    assert plot_main(["--out", str(out), "--", str(root / "sweep")]) == 0
    capsys.readouterr()
    assert "lines_peak_force_N.py" in os.listdir(out) and "lines_peak_force_N.png" not in os.listdir(root / "sweep")
    shutil.move(str(root), str(tmp_path / "moved"))
    script = tmp_path / "moved" / "figs" / "sweep" / "lines_peak_force_N.py"
    assert "'../../sweep'" in script.read_text()
    os.remove(script.with_suffix(".png"))
    r = subprocess.run([sys.executable, str(script)], env=dict(os.environ, MPLBACKEND="Agg"), capture_output=True,
                       text=True)
    assert r.returncode == 0, r.stderr
    assert png_size(script.with_suffix(".png")) == (660, 456)


def test_protocol_folder_through_the_entry_point(proto_dir, tmp_path, capsys):
    out = tmp_path / "figs"
    assert plot_main(["--out", str(out), "--", proto_dir]) == 0
    capsys.readouterr()
    for n in ("protocol_signals", "ratings_by_trial", "picks_by_position", "background_heatmaps"):
        png_size(out / (n + ".png"))
        assert_pdf(out / (n + ".pdf"))
        assert (out / (n + ".py")).is_file()


def test_bad_input_one_line_exit_2_nothing_written(duet_outputs, tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    assert plot_main(["--", str(empty)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "holds no trial (timeseries.csv)" in err
    assert not os.listdir(empty)
    # A trial folder whose timeseries lacks torso_yaw: the error names the file and the column,
    # and no figure is written (every figure is drawn before the first is saved).
    broken = tmp_path / "broken"
    shutil.copytree(duet_outputs["alone"], broken)
    before = sorted(os.listdir(broken))
    rows = read_csv(broken / "timeseries.csv")
    keep = [c for c in rows[0] if c != "torso_yaw"]
    with open(broken / "timeseries.csv", "w", newline="") as f:
        w = csv.DictWriter(f, keep, extrasaction="ignore", lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    cj = json.loads((broken / "columns.json").read_text())
    cj["files"]["timeseries.csv"] = [d for d in cj["files"]["timeseries.csv"] if d["name"] != "torso_yaw"]
    (broken / "columns.json").write_text(json.dumps(cj))
    assert plot_main(["--", str(broken)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "timeseries.csv: column 'torso_yaw': missing column" in err, err
    assert sorted(os.listdir(broken)) == before
    assert plot_main(["--out", str(tmp_path / "o"), "--", str(broken)]) == 2
    assert not (tmp_path / "o").exists()


def test_real_protocol_folder(duet_outputs, tmp_path, capsys):
    """The C++ protocol's signals.csv (not the fixture's imitation): one bar per signal set."""
    sig = read_csv(os.path.join(duet_outputs["protocol"], "signals.csv"))
    pf = plots.load_protocol_folder(duet_outputs["protocol"])
    with plots.style():
        fig = plots.protocol_signals(pf)
    assert_same([p.get_height() for p in fig.axes[0].patches if p.get_gid() == "comfort_mean"],
                column(sig, "comfort_mean"))
    out = tmp_path / "figs"
    assert plot_main(["--out", str(out), "--", duet_outputs["protocol"]]) == 0
    assert len(capsys.readouterr().out.split()) == 12  # 4 figures x (PNG, PDF, script)
    with open(out / "protocol_signals.py") as f:  # the interpreter that drew it, for ./NAME.py
        assert f.readline() == f"#!{sys.executable}\n"
