"""Properties of the Python API, checked on inputs Hypothesis draws.

Each property is an invariant that must hold for every input of its kind:
the overlap's symmetry, bounds and invariance under rigid motions, the disc
lens in closed form, momentum kept and energies agreeing with the arrays,
scenes that read back as written, and bad input that raises ValueError or
TypeError (never a crash, a hang or a returned NaN). The examples are drawn
from a fixed seed (derandomize), so every run checks the same inputs.
"""

import math

import numpy as np
import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import polydem  # noqa: E402

SETTINGS = settings(derandomize=True, deadline=None, max_examples=60, database=None)

coord = st.floats(min_value=-20.0, max_value=20.0, allow_nan=False)
angle = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False)
pose = st.tuples(coord, coord, angle)


@st.composite
def convex_polygons(draw):
    """A convex polygon: points on an ellipse at sorted angles, 3 to 12 of them."""
    n = draw(st.integers(min_value=3, max_value=12))
    a = draw(st.floats(min_value=0.2, max_value=4.0))
    b = draw(st.floats(min_value=0.2, max_value=4.0))
    gaps = draw(st.lists(st.floats(min_value=0.2, max_value=1.0), min_size=n, max_size=n))
    total = sum(gaps)
    t, pts = 0.0, []
    for g in gaps:
        pts.append((a * math.cos(t), b * math.sin(t)))
        t += 2.0 * math.pi * g / total
    return polydem.ConvexPolygon(np.array(pts))


shapes = st.one_of(convex_polygons(), st.floats(min_value=0.1, max_value=3.0).map(polydem.Disc))


@SETTINGS
@given(shapes, pose, shapes, pose)
def test_the_overlap_is_symmetric_and_never_larger_than_the_smaller_body(a, pa, b, pb):
    ab = polydem.collide(a, pa, b, pb)
    ba = polydem.collide(b, pb, a, pa)
    assert ab["touching"] == ba["touching"]
    assert math.isfinite(ab["area"]) and ab["area"] >= 0.0
    assert abs(ab["area"] - ba["area"]) <= 1e-9 * max(1.0, ab["area"])
    assert ab["area"] <= min(a.area, b.area) * (1.0 + 1e-9)


@SETTINGS
@given(shapes, pose, shapes, pose, st.tuples(coord, coord), angle)
def test_the_overlap_does_not_change_under_a_rigid_motion_of_both(a, pa, b, pb, shift, turn):
    def moved(p):
        c, s = math.cos(turn), math.sin(turn)
        return (c * p[0] - s * p[1] + shift[0], s * p[0] + c * p[1] + shift[1], p[2] + turn)

    before = polydem.collide(a, pa, b, pb)["area"]
    after = polydem.collide(a, moved(pa), b, moved(pb))["area"]
    assert abs(before - after) <= 1e-7 * max(1.0, min(a.area, b.area))


@SETTINGS
@given(shapes, pose, shapes, pose)
def test_bodies_beyond_their_bounding_circles_do_not_touch(a, pa, b, pb):
    reach = a.bounding_radius + b.bounding_radius
    if math.hypot(pa[0] - pb[0], pa[1] - pb[1]) > reach * (1.0 + 1e-9):
        r = polydem.collide(a, pa, b, pb)
        assert not r["touching"] and r["area"] == 0.0


@SETTINGS
@given(st.floats(min_value=0.1, max_value=3.0), st.floats(min_value=0.1, max_value=3.0), st.floats(min_value=1e-3, max_value=1 - 1e-3))
def test_two_discs_overlap_by_the_lens_area(r1, r2, f):
    # Centres at a distance between |r1 - r2| and r1 + r2 (not within 0.1% of
    # either end, where the lens's closed form is ill-conditioned): the lens.
    lo, hi = abs(r1 - r2), r1 + r2
    d = lo + f * (hi - lo)
    # Each centre's distance to the common chord, and the chord's half length,
    # in forms that do not cancel when the discs nearly coincide.
    a1 = 0.5 * (d + (r1 - r2) * (r1 + r2) / d)
    a2 = d - a1
    h = math.sqrt(max((r1 - a1) * (r1 + a1), 0.0))
    lens = r1 * r1 * math.acos(a1 / r1) - a1 * h + r2 * r2 * math.acos(a2 / r2) - a2 * h
    got = polydem.collide(polydem.Disc(r1), (0.0, 0.0, 0.0), polydem.Disc(r2), (d, 0.0, 0.0))["area"]
    # relative 1e-9, or 1e-12 of r^2 where the lens is a sliver (both forms then lose digits)
    assert abs(got - lens) <= 1e-9 * lens + 1e-12 * max(r1, r2) ** 2


def small_gas(n, seed, friction):
    s = polydem.System.empty(24.0, 24.0, friction=friction, dt=2e-5)
    disc = s.add_shape(polydem.Disc(0.5), polydem.paper_areal_density)
    rect = s.add_shape(polydem.rectangle(1.6, 0.6), polydem.paper_areal_density)
    rng = np.random.default_rng(seed)
    k = np.arange(n)
    x, y = 1.5 + 3.0 * (k % 8), 1.5 + 3.0 * (k // 8)
    v = rng.normal(0.0, 2.0, (n, 2))
    w = rng.normal(0.0, 1.0, n)
    for i in range(n):
        s.add_particle(disc if i % 2 else rect, x[i], y[i], rng.uniform(0, 6.28), v[i, 0], v[i, 1], w[i])
    return s


@settings(derandomize=True, deadline=None, max_examples=15, database=None)
@given(st.integers(min_value=2, max_value=40), st.integers(min_value=0, max_value=10 ** 6), st.booleans())
def test_a_free_gas_keeps_its_momentum_and_its_energies_agree_with_its_arrays(n, seed, friction):
    s = small_gas(n, seed, friction)
    p0 = s.momentum()
    s.run(800)
    st_ = s.state()
    scale = float(np.sum(st_["mass"] * np.hypot(st_["vx"], st_["vy"]))) + 1e-30
    assert np.all(np.abs(s.momentum() - p0) <= 1e-10 * scale)
    e = 0.5 * np.sum(st_["mass"] * (st_["vx"] ** 2 + st_["vy"] ** 2))
    r = 0.5 * np.sum(st_["inertia"] * st_["omega"] ** 2)
    assert math.isclose(s.translational_energy(), e, rel_tol=1e-12)
    assert math.isclose(s.rotational_energy(), r, rel_tol=1e-12, abs_tol=1e-300)


@SETTINGS
@given(st.integers(min_value=0, max_value=39), st.sampled_from([math.nan, math.inf, -math.inf]), st.integers(0, 2))
def test_a_velocity_that_is_not_finite_is_refused_and_changes_nothing(k, bad, which):
    s = small_gas(40, 1, True)
    before = s.state_hash()
    arrays = [np.zeros(40), np.zeros(40), np.zeros(40)]
    arrays[which][k] = bad
    with pytest.raises(ValueError, match="non-finite"):
        s.set_velocities(*arrays)
    assert s.state_hash() == before


@SETTINGS
@given(st.integers(min_value=0, max_value=200).filter(lambda m: m != 40), st.integers(0, 2))
def test_arrays_of_the_wrong_length_are_refused(m, which):
    s = small_gas(40, 2, True)
    arrays = [np.zeros(40), np.zeros(40), np.zeros(40)]
    arrays[which] = np.zeros(m)
    with pytest.raises(ValueError, match=r"shape \(40,\)"):
        s.set_velocities(*arrays)
    with pytest.raises(ValueError, match=r"shape \(40,\)"):
        s.set_poses(*arrays)


@SETTINGS
@given(st.integers(min_value=2, max_value=5000), st.floats(min_value=0.01, max_value=0.5),
       st.floats(min_value=0.0, max_value=1e4), st.floats(min_value=1.0, max_value=10.0), st.integers(0, 2 ** 40))
def test_a_scene_from_a_dict_reads_back_as_written(n, phi, gamma, aspect, seed):
    d = {"particles": [{"shape": "rectangle", "aspect": aspect}],
         "gas": {"n": n, "area_fraction": phi, "seed": seed}, "contact": {"gamma_n": gamma}}
    scene = polydem.scene_from_dict(d)
    again = polydem.parse_scene(scene.to_toml())
    assert again.to_toml() == scene.to_toml()
    assert scene.n == n and scene.area_fraction == phi and scene.gamma_n == gamma


@SETTINGS
@given(st.sampled_from(["n", "area_fraction", "velocity_sigma", "seed"]),
       st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(min_value=-10 ** 30, max_value=10 ** 30),
                 st.text(max_size=8), st.booleans()))
def test_any_gas_value_is_accepted_in_range_or_refused_with_valueerror(key, value):
    try:
        scene = polydem.scene_from_dict({"gas": {key: value}})
    except ValueError as e:
        assert str(e)  # a message, never a crash
        return
    scene.validate()  # what was accepted is in range


@SETTINGS
@given(st.floats(min_value=-3.0, max_value=3.0), st.floats(min_value=1e-3, max_value=1e3),
       st.integers(min_value=3, max_value=50))
def test_a_power_law_is_fitted_exactly_and_bad_data_is_refused(b, c, n):
    t = np.geomspace(0.1, 100.0, n)
    y = c * t ** b
    exponent, error, points = polydem.fit_power_law(t, y, 0.1, 100.0)
    assert points == n and abs(exponent - b) <= 1e-9 * max(1.0, abs(b)) and error <= 1e-6
    bad = y.copy()
    bad[n // 2] = math.nan
    with pytest.raises(ValueError, match="not finite"):
        polydem.fit_power_law(t, bad, 0.1, 100.0)


@SETTINGS
@given(st.lists(st.tuples(st.floats(-5, 5), st.floats(-5, 5)), min_size=3, max_size=12))
def test_any_vertex_list_makes_a_convex_polygon_or_raises_valueerror(points):
    try:
        p = polydem.ConvexPolygon(np.array(points, dtype=float))
    except ValueError as e:
        assert str(e)
        return
    assert p.area > 0.0 and math.isfinite(p.second_moment) and p.second_moment > 0.0


@SETTINGS
@given(st.integers(min_value=0, max_value=39), st.sampled_from([math.nan, math.inf, -math.inf, 1e300]), st.integers(0, 2))
def test_a_pose_that_cannot_be_taken_is_refused_and_moves_nothing(k, bad, which):
    s = small_gas(40, 3, True)
    before = s.state_hash()
    st_ = s.state()
    arrays = [st_["x"].copy(), st_["y"].copy(), st_["angle"].copy()]
    arrays[which][k] = bad
    if which == 2 and bad == 1e300:
        return  # a huge angle is a valid angle
    with pytest.raises(ValueError, match="finite|box lengths"):
        s.set_poses(*arrays)
    assert s.state_hash() == before
