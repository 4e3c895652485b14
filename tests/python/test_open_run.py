"""polydem.open_run against the files of a polydem-run folder.

The runs are made by polydem-run (POLYDEM_RUN, set by ctest): a mixed gas
(rectangles, Voronoi cells and discs) with a trajectory in double precision,
and the same in the schema's float32 only. Each check compares what open_run
gives with the folder's files read here independently (csv, the state files).
"""

import csv
import math
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import polydem

SOURCE = pathlib.Path(os.environ.get("POLYDEM_SOURCE", pathlib.Path(__file__).resolve().parents[2]))
sys.path.insert(0, str(SOURCE / "tests" / "apps"))
import run_folder  # noqa: E402  (tests/apps/run_folder.py)

pytest.importorskip("gsd.hoomd")

SCENE = """
name = "open_run test: mixed shapes"
[[particles]]
shape = "rectangle"
aspect = 3.0
[[particles]]
shape = "voronoi"
variants = 3
[[particles]]
shape = "disc"
radius = 0.6
[gas]
n = 90
area_fraction = 0.15
seed = 4
[run]
end_time = 2.0
samples = 8
sampling = "linear"
[observe]
quantities = ["energy", "clusters", "nematic", "snapshots"]
times = [0.0, 1.0, 2.0]
[trajectory]
frames = 8
sampling = "linear"
double_precision = {double}
"""


def make_run(tmp_path_factory, double):
    exe = os.environ.get("POLYDEM_RUN")
    if not exe:
        pytest.skip("POLYDEM_RUN is not set (run through ctest)")
    work = tmp_path_factory.mktemp("double" if double else "float")
    scene = work / "scene.toml"
    scene.write_text(SCENE.format(double="true" if double else "false"))
    subprocess.run([exe, str(scene), "--out", str(work / "run"), "--quiet"], check=True, capture_output=True)
    return work / "run"


@pytest.fixture(scope="module")
def exact_run(tmp_path_factory):
    return make_run(tmp_path_factory, True)


@pytest.fixture(scope="module")
def float_run(tmp_path_factory):
    return make_run(tmp_path_factory, False)


def state_file(path):
    """A state file's header and its columns as arrays (read by the app tests' reader)."""
    meta, table = run_folder.state(path)
    return meta, {c: np.array([float(r[c]) for r in table]) for c in table[0]}


def test_the_manifest_scene_and_series_are_the_folders(exact_run):
    run = polydem.open_run(exact_run)
    assert run.state == "finished" and run.manifest["kind"] == "run"
    assert "trajectory.gsd" in run.manifest["files"] and run.manifest["provenance"]
    assert run.scene.n == 90 and run.scene.end_time == 2.0
    with open(exact_run / "energy.csv", newline="") as f:
        rows = list(csv.reader(f))
    e = run.energy
    assert list(e) == rows[0]
    for k, name in enumerate(rows[0]):
        assert np.array_equal(e[name], np.array([float(r[k]) for r in rows[1:]])), name
    assert len(e["time_s"]) == 9 and np.all(np.diff(e["time_s"]) > 0)
    assert set(run.clusters) >= {"time_s", "largest"} and set(run.nematic) >= {"time_s", "S"}
    assert run.snapshot_times == [0.0, 1.0, 2.0]


def test_exact_frames_equal_the_state_files_and_start_a_system_with_that_state(exact_run):
    run = polydem.open_run(exact_run)
    frames = run.frames
    assert len(frames) == 9
    assert np.all(np.abs(frames.times - 0.25 * np.arange(9)) < 1e-3)
    assert frames[-1].index == 8 and frames[-1].time == frames[8].time
    compared = 0
    for t in run.snapshot_times:
        meta, s = state_file(exact_run / f"state_t{t:08.3f}.csv")
        f = min(frames, key=lambda f: abs(f.time - t))
        assert f.exact and f.time == float(meta["time_s"])
        for mine, theirs in (("x", "x_m"), ("y", "y_m"), ("angle", "angle_rad"), ("vx", "vx_m_per_s"),
                             ("vy", "vy_m_per_s"), ("omega", "spin_rad_per_s")):
            assert np.array_equal(getattr(f, mine), s[theirs]), (t, mine)
        system = run.system(f)
        got = system.state()
        for mine, theirs in (("x", "x_m"), ("y", "y_m"), ("angle", "angle_rad"), ("vx", "vx_m_per_s"),
                             ("vy", "vy_m_per_s"), ("omega", "spin_rad_per_s")):
            assert np.array_equal(got[mine], s[theirs]), (t, mine)
        # The shapes are the run's: three species, the discs' types are Sphere.
        assert set(np.unique(got["shape"])) == set(np.unique(f.typeid))
        compared += 1
    assert compared == 3
    # A particle touches others exactly when its cluster has more than one.
    f = frames[4]
    sizes = np.bincount(f.cluster)
    assert np.array_equal(f.contacts > 0, sizes[f.cluster] > 1)


def test_a_system_from_a_frame_steps_on_as_a_dissipative_gas(exact_run):
    run = polydem.open_run(exact_run)
    system = run.system(4)
    assert system.time == 0.0
    k0 = system.translational_energy() + system.rotational_energy()
    system.run(2000)
    assert system.translational_energy() + system.rotational_energy() <= k0 * (1 + 1e-12)
    assert np.isfinite(system.state()["x"]).all()


def test_float32_frames_are_the_state_to_their_rounding(float_run):
    run = polydem.open_run(float_run)
    frames = run.frames
    box = run.system(0).box
    for t in run.snapshot_times:
        _, s = state_file(float_run / f"state_t{t:08.3f}.csv")
        f = min(frames, key=lambda f: abs(f.time - t))
        assert not f.exact
        assert np.max(np.abs(f.x - s["x_m"])) <= 6e-8 * box[0] and np.max(np.abs(f.y - s["y_m"])) <= 6e-8 * box[1]
        d = np.abs(np.mod(f.angle - s["angle_rad"] + math.pi, 2 * math.pi) - math.pi)
        assert np.max(d) <= 2.4e-7  # 2 atan2 of float32 cos, sin of angle / 2
        assert np.max(np.abs(f.vx - s["vx_m_per_s"]) / np.maximum(1.0, np.abs(s["vx_m_per_s"]))) <= 6e-8
        assert np.array_equal(f.omega, s["spin_rad_per_s"])  # a float64 log chunk
        got = run.system(f).state()
        assert np.max(np.abs(got["x"] - s["x_m"])) <= 6e-8 * box[0]


def test_what_open_run_refuses(tmp_path, exact_run):
    with pytest.raises(ValueError, match="not a polydem run folder"):
        polydem.open_run(tmp_path)
    (tmp_path / "polydem-manifest.txt").write_text("format = 2\nkind = sweep\n")
    with pytest.raises(ValueError, match="sweep folder, not a run"):
        polydem.open_run(tmp_path)
    run = polydem.open_run(exact_run)
    with pytest.raises(IndexError, match="has 9 frame"):
        run.frames[9]
    with pytest.raises(TypeError):
        run.frames[1.0]
    with pytest.raises(ValueError, match="not one of energy"):
        run.series("speeds")
    assert run.frames[-9].index == 0


def test_a_run_without_a_trajectory_says_so(tmp_path):
    exe = os.environ.get("POLYDEM_RUN")
    if not exe:
        pytest.skip("POLYDEM_RUN is not set (run through ctest)")
    (tmp_path / "s.toml").write_text("[gas]\nn = 20\n[run]\nend_time = 0.2\n")
    subprocess.run([exe, str(tmp_path / "s.toml"), "--out", str(tmp_path / "run"), "--quiet"], check=True)
    run = polydem.open_run(tmp_path / "run")
    assert len(run.energy["time_s"]) > 1
    with pytest.raises(ValueError, match="no trajectory.gsd"):
        run.frames
    with pytest.raises(ValueError, match="no clusters.csv"):
        run.clusters


def test_the_trajectory_examples_run_and_agree_with_the_series(exact_run, tmp_path):
    python = os.environ.get("POLYDEM_PYTHON", "python3")
    examples = SOURCE / "apps" / "python"
    env = dict(os.environ, POLYDEM_EXAMPLE_QUICK="1", MPLBACKEND="Agg")
    out = subprocess.run([python, str(examples / "play_trajectory.py"), str(exact_run), str(tmp_path)], env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    from PIL import Image
    with Image.open(tmp_path / "trajectory.gif") as gif:
        assert gif.n_frames == 6
    assert (tmp_path / "trajectory_last.png").stat().st_size > 1000
    out = subprocess.run([python, str(examples / "frame_quantity.py"), str(exact_run), str(tmp_path)], env=env,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    # The kinetic energy from the frames equals energy.csv's at the same times.
    compared, worst = out.stdout.split("energy.csv at ")[1].split(" common times: largest relative difference ")
    assert int(compared) == 9 and float(worst) < 1e-12
    table = np.loadtxt(tmp_path / "frame_quantity.csv", delimiter=",", skiprows=1)
    assert table.shape == (9, 4) and np.all((table[:, 1] >= 0) & (table[:, 1] <= 1))
