"""The Python module against the C++ API and against physics.

Run by ctest (label python) with PYTHONPATH at the build tree's python/ folder,
POLYDEM_REFERENCE the C++ reference program (tests/python/reference.cpp) and
POLYDEM_SOURCE the repository.
"""

import math
import os
import pathlib
import signal
import subprocess
import threading

import numpy as np
import pytest

import polydem

SOURCE = pathlib.Path(os.environ.get("POLYDEM_SOURCE", pathlib.Path(__file__).resolve().parents[2]))
QUICK = SOURCE / "data" / "scenes" / "quick.toml"


def reference(scene_path, steps, threads=1):
    """The C++ API's state hash after `steps` steps of the scene."""
    exe = os.environ.get("POLYDEM_REFERENCE")
    if not exe:
        pytest.skip("POLYDEM_REFERENCE is not set (run through ctest)")
    out = subprocess.run([exe, str(scene_path), str(steps), str(threads)], check=True, capture_output=True, text=True)
    return int(out.stdout.split()[0], 16)


# --- bit for bit with C++


@pytest.mark.parametrize("threads", [1, 2])
def test_a_run_from_python_is_bit_identical_to_the_same_run_from_cpp(threads):
    scene = polydem.load_scene(str(QUICK))
    scene.threads = threads
    system = polydem.build_system(scene)
    system.run(3000)
    assert system.collisions > 0
    assert system.state_hash() == reference(QUICK, 3000, threads)


def test_run_in_chunks_and_step_by_step_give_the_same_bits():
    a = polydem.build_system(polydem.load_scene(str(QUICK)))
    b = polydem.build_system(polydem.load_scene(str(QUICK)))
    a.run(400)
    for _ in range(400):
        b.step()
    assert a.steps == b.steps == 400
    assert a.state_hash() == b.state_hash()


def test_a_scene_from_a_dict_is_the_scene_from_the_file():
    d = {
        "name": "quick: 200 rectangles 1 x 3, phi 0.07, gamma_N 1e3 1/s",
        "particles": [{"shape": "rectangle", "aspect": 3.0}],
        "gas": {"n": 200, "area_fraction": 0.07, "seed": 7, "velocity_sigma": 0.5, "spin_sigma": "equipartition"},
        "contact": {"preset": "paper", "gamma_n": 1000.0},
        "integration": {"integrator": "gear", "dt": "auto"},
        "run": {"end_time": 4.0, "samples": 30, "checkpoint_every": 5.0},
        "observe": {"quantities": ["energy", "speeds", "clusters", "structure", "nematic", "fields", "snapshots"],
                    "times": [0.0, 4.0], "field_cells": 12, "r_max": 10.0, "r_bins": 50},
    }
    assert polydem.scene_from_dict(d).to_toml() == polydem.load_scene(str(QUICK)).to_toml()
    # The TOML text reads back to the same scene.
    s = polydem.load_scene(str(QUICK))
    assert polydem.parse_scene(s.to_toml()).to_toml() == s.to_toml()


# --- arrays


def test_the_state_has_the_documented_dtypes_and_shapes_and_agrees_with_the_system():
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    system.run(500)
    st = system.state()
    n = system.size
    for key in ("x", "y", "angle", "vx", "vy", "omega", "mass", "inertia"):
        assert st[key].dtype == np.float64 and st[key].shape == (n,), key
    assert st["shape"].dtype == np.uint32 and st["shape"].shape == (n,)
    # Energies and momentum from the arrays are the System's.
    e = 0.5 * np.sum(st["mass"] * (st["vx"] ** 2 + st["vy"] ** 2))
    r = 0.5 * np.sum(st["inertia"] * st["omega"] ** 2)
    assert e == pytest.approx(system.translational_energy(), rel=1e-12)
    assert r == pytest.approx(system.rotational_energy(), rel=1e-12)
    p = np.array([np.sum(st["mass"] * st["vx"]), np.sum(st["mass"] * st["vy"])])
    assert np.allclose(p, system.momentum(), atol=1e-14)
    # Positions in the periodic box.
    lx, ly = system.box
    assert np.all((st["x"] >= 0) & (st["x"] < lx) & (st["y"] >= 0) & (st["y"] < ly))
    # A copy: changing it changes nothing.
    st["x"][:] = -1.0
    assert np.all(system.state()["x"] >= 0)


def test_set_velocities_sets_the_energy():
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    st = system.state()
    system.set_velocities(2 * st["vx"], 2 * st["vy"], 2 * st["omega"])
    e = 0.5 * np.sum(st["mass"] * (st["vx"] ** 2 + st["vy"] ** 2))
    assert system.translational_energy() == pytest.approx(4 * e, rel=1e-12)


# --- physics through the module


def test_a_free_gas_keeps_zero_momentum_and_cools():
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    e0 = system.translational_energy() + system.rotational_energy()
    scale = math.sqrt(2 * e0 * system.state()["mass"].sum())
    system.run_to(0.5)
    assert system.time >= 0.5
    assert np.linalg.norm(system.momentum()) < 1e-10 * scale
    assert system.translational_energy() + system.rotational_energy() < e0


def test_a_central_impact_keeps_the_energy_its_restitution_says():
    rect = polydem.paper_rectangle(5.0)
    elastic = polydem.simulate_impact(rect, rect, (0.0, 1.01, 0.0), gamma_n=0.0)
    assert elastic["outcome"] == "rebound"
    assert elastic["e_n"] == pytest.approx(1.0, abs=2e-6)
    assert math.isnan(elastic["e_t"])  # no tangential motion
    damped = polydem.simulate_impact(rect, rect, (0.0, 1.01, 0.0), gamma_n=1e3, record=True)
    e = damped["e_n"]
    assert 0 < e < 1
    assert damped["energy_ratio"] == pytest.approx((1 + e * e) / 2, abs=1e-5)  # lab frame, b moving, a at rest
    assert damped["energy_ratio_cm"] == pytest.approx(e * e, abs=1e-5)
    trace = damped["trace_energy"]
    assert trace.dtype == np.float64 and trace.shape == damped["trace_t"].shape and trace.size > 100
    table = polydem.restitution_table(rect, rect, (0.0, 1.01, 0.0), [1.0, 10.0, 100.0])
    assert table.dtype.names[:3] == ("gamma_n", "e_n", "e_t")
    assert np.all(np.diff(table["e_n"]) < 0)  # more damping, less rebound


def test_the_overlap_of_two_rectangles_is_their_common_area():
    a = polydem.rectangle(2.0, 1.0)
    g = polydem.collide(a, (0.0, 0.0, 0.0), a, (0.5, 0.25, 0.0))
    assert g["touching"] and g["area"] == pytest.approx(1.5 * 0.75, rel=1e-14)
    assert g["normal"].shape == (2,) and abs(np.linalg.norm(g["normal"]) - 1) < 1e-15
    far = polydem.collide(a, (0.0, 0.0, 0.0), a, (5.0, 0.0, 0.0))
    assert not far["touching"] and far["area"] == 0.0


def test_the_fits_recover_exact_laws():
    t = np.logspace(-1, 3, 60)
    exponent, error, points = polydem.fit_power_law(t, 3.0 * t ** -2.0, 1.0, 1000.0)
    assert exponent == pytest.approx(-2.0, abs=1e-12) and points > 10
    f = polydem.fit_decay(t, 2.0 / (1 + t / 5.0) ** (5.0 / 3.0), 1.0, 2.0)
    assert f["ok"] and f["beta"] == pytest.approx(5.0 / 3.0, rel=1e-6) and f["tau"] == pytest.approx(5.0, rel=1e-6)


def test_observables_have_the_documented_shapes():
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    system.run(2000)
    o = polydem.observe(system, r_max=10.0, r_bins=50)
    assert o["r"].shape == o["G"].shape == o["Q"].shape == (50,)
    assert np.all(o["G"] >= 0) and -1 <= o["nematic_order"] <= 1
    w = o["speed_c"][1] - o["speed_c"][0]
    assert np.sum(o["speed_p"]) * w == pytest.approx(1.0, abs=0.03)
    f = polydem.coarse_grain(system, 8, 4)
    assert f["area_fraction"].shape == (4, 8)
    assert np.mean(f["area_fraction"]) == pytest.approx(0.07, rel=1e-3)


# --- checkpoints and state files


def test_a_checkpoint_continues_bit_identically(tmp_path):
    scene = polydem.load_scene(str(QUICK))
    a = polydem.build_system(scene)
    a.run(300)
    a.save(str(tmp_path / "ck.bin"))
    a.run(300)
    b = polydem.build_system(scene)
    b.load(str(tmp_path / "ck.bin"))
    b.run(300)
    assert a.state_hash() == b.state_hash()


def test_a_state_file_starts_a_run_with_every_value_to_the_bit(tmp_path):
    scene = polydem.load_scene(str(QUICK))
    a = polydem.build_system(scene)
    a.run(300)
    polydem.write_state_file(a, scene, str(tmp_path / "s.csv"))
    scene.start = str(tmp_path / "s.csv")
    b = polydem.build_system(scene)
    sa, sb = a.state(), b.state()
    for key in ("x", "y", "angle", "vx", "vy", "omega"):
        assert np.array_equal(sa[key], sb[key]), key


# --- errors


def test_bad_arguments_raise_with_the_librarys_message(tmp_path):
    with pytest.raises(ValueError, match=r"gas\.n: -3 is out of range; allowed: 2 to 100000000"):
        polydem.parse_scene("[gas]\nn = -3\n")
    with pytest.raises(ValueError, match="unknown key"):
        polydem.scene_from_dict({"gas": {"particles": 3}})
    with pytest.raises(ValueError, match="not a finite number"):
        polydem.scene_from_dict({"gas": {"area_fraction": float("nan")}})
    with pytest.raises(ValueError, match="no such file|cannot|does not exist|not a regular file"):
        polydem.load_scene(str(tmp_path / "none.toml"))
    with pytest.raises(ValueError, match="convex|clockwise|crossing"):
        polydem.ConvexPolygon(np.array([[0, 0], [1, 1], [1, 0], [0, 1]], dtype=float))
    with pytest.raises(ValueError, match="radius"):
        polydem.Disc(-1.0)
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    with pytest.raises(ValueError, match=r"shape \(200,\)"):
        system.set_velocities(np.zeros(3), np.zeros(3), np.zeros(3))
    with pytest.raises(ValueError, match="pose"):
        polydem.collide(polydem.Disc(1.0), (0.0, 0.0), polydem.Disc(1.0), (0.0, 0.0, 0.0))


def test_ctrl_c_stops_a_run_between_two_steps_and_the_system_goes_on():
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    timer = threading.Timer(0.3, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        system.run(10 ** 9)
    timer.join()
    steps = system.steps
    assert 0 < steps < 10 ** 9
    system.run(10)
    assert system.steps == steps + 10


# --- the examples


@pytest.mark.parametrize("script", ["free_cooling.py", "restitution_curve.py", "shapes_loop.py"])
def test_the_examples_run(script, tmp_path):
    env = dict(os.environ, POLYDEM_EXAMPLE_QUICK="1", MPLBACKEND="Agg")
    out = subprocess.run(["python3" if not os.environ.get("POLYDEM_PYTHON") else os.environ["POLYDEM_PYTHON"],
                          str(SOURCE / "apps" / "python" / script), str(tmp_path)],
                         env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip(), "the example printed nothing"


def test_the_readmes_python_example_runs(capsys):
    text = (SOURCE / "README.md").read_text()
    begin, end = text.index("<!-- readme-python: begin -->"), text.index("<!-- readme-python: end -->")
    block = text[begin:end]
    code = block[block.index("```python") + len("```python"):block.rindex("```")]
    exec(compile(code, "README.md (Python example)", "exec"), {})
    out = capsys.readouterr().out
    ratio = float(out.split("E/E0 = ")[1].split(",")[0])
    assert 0 < ratio < 1  # the gas cooled


def test_a_system_built_by_hand_from_arrays_runs_like_the_scenes():
    # The scene's gas put into a System by hand: the same bits as build_system.
    scene = polydem.load_scene(str(QUICK))
    a = polydem.build_system(scene)
    st = a.state()
    lx, ly = a.box
    b = polydem.System.empty(lx, ly, gamma_n=scene.gamma_n, dt=a.dt, stepping="activity")
    shape = b.add_shape(polydem.paper_rectangle(3.0), polydem.paper_areal_density)
    b.add_particles(shape, st["x"], st["y"], st["angle"], st["vx"], st["vy"], st["omega"])
    assert b.state_hash() == a.state_hash()
    a.run(1000)
    b.run(1000)
    assert b.state_hash() == a.state_hash()
    labels = polydem.observe(a)["cluster_label"]
    assert labels.dtype == np.uint32 and labels.shape == (a.size,)
    with pytest.raises(ValueError, match="integrator 'rk4' is not one of gear, verlet, euler"):
        polydem.System.empty(10.0, 10.0, integrator="rk4")
    for threads in (0, -1, 2**31):  # a sentence, not pybind's signature listing
        with pytest.raises(ValueError, match=f"threads = {threads} is out of range; allowed: 1 to 1024"):
            polydem.System.empty(10.0, 10.0, threads=threads)
    with pytest.raises(ValueError, match="one length"):
        b.add_particles(shape, np.zeros(2), np.zeros(3), np.zeros(2), np.zeros(2), np.zeros(2), np.zeros(2))


def test_set_poses_moves_the_particles_and_the_next_steps_see_them():
    system = polydem.build_system(polydem.load_scene(str(QUICK)))
    system.run(100)
    st = system.state()
    lx, ly = system.box
    # Particle 1 put on particle 0, both along x, overlapping by 3 cm across
    # their 1 m width: the next steps must push them apart.
    x, y, angle = st["x"].copy(), st["y"].copy(), st["angle"].copy()
    x[1], y[1] = x[0], y[0] + 0.97
    angle[0] = angle[1] = 0.0
    y = np.where(y >= ly, y - ly, y)
    system.set_poses(x + lx, y, angle)  # one box length off along x: wrapped back
    after = system.state()
    assert np.allclose(after["x"], x, atol=1e-12) and np.array_equal(after["y"], y)
    assert polydem.observe(system)["contacts"] >= 1
    def gap(s):
        dx, dy = s["x"][1] - s["x"][0], s["y"][1] - s["y"][0]
        dx -= lx * round(dx / lx)
        dy -= ly * round(dy / ly)
        return math.hypot(dx, dy)
    d0 = gap(after)
    system.run(200)
    d1 = gap(system.state())
    assert d1 > d0  # repelled
    with pytest.raises(ValueError, match="must be arrays of shape"):
        system.set_poses(x[:3], y[:3], angle[:3])
    with pytest.raises(ValueError, match="finite"):
        bad = x.copy()
        bad[0] = float("inf")
        system.set_poses(bad, y, angle)


# --- doors that answered silently (issue: every door as strict as the front door)


def _small_gas():
    """A quick System: 40 discs in a periodic box, about 10 ms per 2000 steps."""
    s = polydem.System.empty(20.0, 20.0, dt=2e-5)
    shape = s.add_shape(polydem.Disc(0.5), polydem.paper_areal_density)
    rng = np.random.default_rng(3)
    k = np.arange(40)
    s.add_particles(shape, 1.0 + 2.5 * (k % 8), 1.0 + 2.5 * (k // 8), np.zeros(40), rng.normal(0, 1, 40),
                    rng.normal(0, 1, 40), np.zeros(40))
    return s


def _reference_hash(steps):
    s = _small_gas()
    s.run(steps)
    return s.state_hash()


BUSY = "another thread is running this System"


def test_a_system_two_threads_run_refuses_and_is_never_corrupted():
    # Two threads run the same System while this one reads it and runs it
    # too: each call either answers (no run going on) or raises RuntimeError
    # before touching the state; the System ends where its accepted runs,
    # in any order and chunking, take it.
    steps = 3000
    refused = 0
    for _ in range(50):
        s = _small_gas()
        errors = []

        def worker():
            try:
                s.run(steps)
            except RuntimeError as e:
                errors.append(str(e))

        threads = [threading.Thread(target=worker) for _ in range(2)]
        for t in threads:
            t.start()
        while any(t.is_alive() for t in threads):
            for call in (s.state, lambda: s.steps, s.translational_energy, s.momentum, s.state_hash,
                         lambda: polydem.observe(s), lambda: s.run(10)):
                try:
                    call()
                except RuntimeError as e:
                    assert BUSY in str(e)
                    refused += 1
        for t in threads:
            t.join()
        assert all(BUSY in e for e in errors)
        ran = 2 - len(errors)
        extra = s.steps - ran * steps
        assert extra >= 0 and extra % 10 == 0
        assert s.state_hash() == _reference_hash(s.steps)
    assert refused > 0, "no call met a running System: the test exercised nothing"


def test_a_running_system_refuses_writes_from_another_thread():
    s = _small_gas()
    t = threading.Thread(target=lambda: s.run(200000))  # about a second
    t.start()
    while True:  # until the run has begun (it holds the System for about a second)
        try:
            s.steps
        except RuntimeError:
            break
        assert t.is_alive() or s.steps == 0, "the run ended before this thread saw it running"
    for write in (lambda: s.set_velocities(np.zeros(40), np.zeros(40), np.zeros(40)),
                  lambda: s.set_poses(np.zeros(40), np.zeros(40), np.zeros(40)), s.step,
                  lambda: s.add_particle(0, 5.0, 5.0)):
        with pytest.raises(RuntimeError, match=BUSY):
            write()
    t.join()
    assert s.steps == 200000 and s.state_hash() == _reference_hash(200000)


def test_calls_that_answered_silently_now_raise():
    disc = polydem.Disc(0.5)
    rect = polydem.paper_rectangle(3.0)
    with pytest.raises(ValueError, match="pose.*not finite"):
        polydem.collide(disc, (0.0, float("nan"), 0.0), disc, (0.5, 0.0, 0.0))
    with pytest.raises(ValueError, match="gamma_n"):
        polydem.restitution_table(rect, rect, (0.0, 1.01, 0.0), gammas=[-1.0])
    with pytest.raises(ValueError, match="dt"):
        polydem.simulate_impact(rect, rect, (0.0, 1.01, 0.0), dt=0.0)
    with pytest.raises(ValueError, match="stability limit"):
        polydem.simulate_impact(rect, rect, (0.0, 1.01, 0.0), dt=1e-2)
    with pytest.raises(ValueError, match="pose"):
        polydem.simulate_impact(rect, rect, (0.0, float("inf"), 0.0))
    t = np.linspace(0.0, 10.0, 30)
    y = 1.0 / (1.0 + t) ** 2
    bad = y.copy()
    bad[4] = float("nan")
    with pytest.raises(ValueError, match="point 4 .*not finite"):
        polydem.fit_decay(t, bad)
    with pytest.raises(ValueError, match="0 of the 0 points"):
        polydem.fit_decay([], [])
    with pytest.raises(ValueError, match="differ in length"):
        polydem.fit_decay(t, y[:-1])
    with pytest.raises(ValueError, match="the fit needs at least 3"):
        polydem.fit_power_law(t, -y, 1.0, 10.0)
    with pytest.raises(ValueError, match="not finite"):
        polydem.fit_power_law(t, bad, 1.0, 10.0)
    # A good fit still fits, and one that cannot converge says so without
    # error bars that could pass for an exact fit.
    f = polydem.fit_decay(t, y * (1.0 + 0.01 * np.sin(7.0 * t)))
    assert f["ok"] and abs(f["beta"] - 2.0) < 3.0 * f["beta_err"] and 0.0 < f["beta_err"] < 0.02
    # Exact data from its own answer: GSL's search reports no progress;
    # the errors are NaN, not the 1e-16 of a perfect fit.
    exact = polydem.fit_decay(t, y, tau_guess=1.0, beta_guess=2.0)
    if exact["ok"]:
        assert math.isfinite(exact["beta_err"]) and abs(exact["beta"] - 2.0) < 1e-9
    else:
        assert math.isnan(exact["tau_err"]) and math.isnan(exact["beta_err"])


def test_the_second_hostile_rounds_silent_answers_now_raise():
    # Complex, boolean, text and object arrays: NumPy's cast had kept the
    # real part of 1+2j with only a warning and added the particle.
    s = polydem.System.empty(20.0, 20.0, gamma_n=0.0, friction=False, dt=1e-4)
    k = s.add_shape(polydem.Disc(0.5), 1.0)
    z = np.zeros(1)
    for bad in (np.array([1.0 + 2.0j]), np.array([True]), np.array(["1.0"]), np.array([None])):
        with pytest.raises(TypeError, match="add_particles"):
            s.add_particles(k, bad, z, z, z, z, z)
    assert s.size == 0
    s.add_particles(k, [1.0], np.array([1], dtype=np.int32), z.astype(np.float32), z, z, z)
    assert s.size == 1
    with pytest.raises(TypeError, match="set_velocities"):
        s.set_velocities(np.array([1j]), z, z)
    # A number where a switch is wanted: friction=0.25 (a friction
    # coefficient, as meant?) had switched friction on.
    for key, value in (("friction", 0.25), ("periodic", "no"), ("rotation", 0)):
        with pytest.raises(TypeError, match="empty"):
            polydem.System.empty(20.0, 20.0, **{key: value})
    with pytest.raises(TypeError, match="simulate_impact"):
        polydem.simulate_impact(polydem.Disc(0.5), polydem.Disc(0.5), (1.5, 0.0, 0.0), record=1)
    # run_to a time already past had returned at once.
    s.run(10)
    with pytest.raises(ValueError, match="before the System's time"):
        s.run_to(-1.0)
    s.run_to(s.time - 0.5 * s.dt)  # within a step: nothing to do, no error
    assert s.steps == 10
    # Sizes whose area or inertia would overflow or round to zero.
    for r in (1e300, 1e-300):
        with pytest.raises(ValueError, match="1e-50 to 1e50 m"):
            polydem.Disc(r)
    with pytest.raises(ValueError, match="at least 1e-50 m"):
        polydem.ConvexPolygon([(0.0, 0.0), (1e-300, 0.0), (0.0, 1e-300)])
    with pytest.raises(ValueError, match="apart, less than 1e-12"):
        polydem.rectangle(1e-300, 1.0)
    with pytest.raises(ValueError, match="lie on one line"):
        polydem.ConvexPolygon([(0.0, 0.0), (1.0, 0.0), (2.0, 0.0)])


def test_the_module_says_which_polydem_it_is():
    info = polydem.build_info()
    assert polydem.__version__ == info["version"]
    assert all(part.isdigit() for part in polydem.__version__.split(".")) and len(polydem.__version__.split(".")) == 3
    assert info["commit"] and info["build_type"] and info["compiler"]
    assert info["line"] == (f"polydem {info['version']} (commit {info['commit']}, {info['build_type']}, "
                            f"{info['compiler']})")
