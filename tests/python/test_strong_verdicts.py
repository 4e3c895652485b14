"""validation/strong_verdicts.py: the paper's claims judged from kept members.

Synthetic members whose answers are known in closed form (E/E0 = 1/(1 +
t/tau)^beta exactly, histograms equal to the Maxwellian or far from it), the
rules' edges (an exponent outside 2 se + 0.15, an ensemble not yet below
0.02, too few connected pairs), refusals of bad arguments, and the committed
members of data/results/paper_strong_verlet against the claims.md that
polydem-sweep wrote for one batch: the same numbers from a second
implementation of the same rules.
"""

import csv
import math
import os
import pathlib
import re
import subprocess
import sys

import pytest

SOURCE = pathlib.Path(os.environ.get("POLYDEM_SOURCE", pathlib.Path(__file__).resolve().parents[2]))
SCRIPT = SOURCE / "validation" / "strong_verdicts.py"
sys.path.insert(0, str(SOURCE / "validation"))
import strong_verdicts  # noqa: E402

import polydem  # noqa: E402


def decay(t, tau, beta):
    return (1.0 + t / tau) ** -beta


def write_member(folder, scene, seed, tau, beta, beta_r=2.0, t_end=600.0, n=120, aspect=3.0, speeds=None,
                 pairs=0.0, contacts=0.0):
    times = [0.0] + [t_end * 10 ** (3 * (k / (n - 1) - 1)) for k in range(n)]  # 0 and t_end/1000 .. t_end
    with open(folder / f"{scene}_seed{seed}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "E_over_E0", "R_over_R0", "fraction_in_clusters", "S", "fraction_with_contacts"])
        for t in times:
            w.writerow([repr(t), repr(decay(t, tau, beta)), repr(decay(t, tau, beta_r)), 0.0, 0.1, contacts])
    d = folder / f"{scene}_seed{seed}"
    d.mkdir()
    (d / "scene.toml").write_text(
        f'name = "{scene}"\n[[particles]]\nshape = "rectangle"\naspect = {aspect}\n'
        '[gas]\nn = 3000\n[contact]\ngamma_n = 1000.0\n')
    dc = 0.1
    with open(d / "speeds_t0200.000.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["c", "P", "maxwell_2d"])
        for k in range(40):
            c = (k + 0.5) * dc
            m = 2.0 * c * math.exp(-c * c)
            w.writerow([c, m if speeds is None else speeds(c), m])
    with open(d / "structure_t0010.000.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["r_m", "G", "Q", "ordered_pairs"])
        for k in range(60):
            r = (k + 0.5) * 0.1
            peak = math.exp(-((r - 1.05) / 0.1) ** 2) + math.exp(-((r - 0.5 * (1 + aspect)) / 0.1) ** 2)
            q = 0.9 if abs(r - 1.0) < 0.3 else -0.4 if abs(r - 0.5 * (1 + aspect)) < 0.3 else 0.0
            w.writerow([r, peak, q, pairs / 60.0])


def judged(folder, only=None):
    groups = strong_verdicts.load(str(folder), strong_verdicts.parse_only(only))
    return strong_verdicts.judge(groups, polydem)


def test_exact_decays_give_their_exponents_and_time_scale(tmp_path):
    betas = (1.15, 1.20, 1.25)
    for seed, beta in enumerate(betas, start=1):
        write_member(tmp_path, "rods", seed, 20.0, beta)
    row = judged(tmp_path)["rods"]
    assert row["be"].n == 3
    assert row["be"].mean == pytest.approx(1.2, abs=1e-6)
    assert row["be"].se == pytest.approx(0.05 / math.sqrt(3), abs=1e-6)  # stdev of (1.15, 1.2, 1.25) is 0.05
    assert row["be"].tau == pytest.approx(20.0, rel=1e-6)
    assert row["br"].mean == pytest.approx(2.0, abs=1e-6)
    assert row["ve"][0] == "reproduced" and row["vr"][0] == "reproduced"
    assert row["pc"]["tv"] == pytest.approx(0.0, abs=1e-15) and row["pc"]["verdict"] == "reproduced"
    assert row["pc"]["t"] == 200.0


def test_an_exponent_beyond_the_tolerance_is_not_reproduced_and_a_warm_gas_is_open(tmp_path):
    for seed, beta in ((1, 1.55), (2, 1.60)):
        write_member(tmp_path, "rods", seed, 20.0, beta)
    row = judged(tmp_path)["rods"]
    assert row["be"].mean == pytest.approx(1.575, abs=1e-6)
    assert row["ve"][0] == "not reproduced"  # 0.375 above 1.2, tolerance 2 x 0.025 + 0.15
    warm = tmp_path / "warm"
    warm.mkdir()
    write_member(warm, "rods", 1, 200.0, 1.2, t_end=100.0)  # E/E0 = 0.58 at the end
    row = judged(warm)["rods"]
    assert row["be"].end > strong_verdicts.DECIDED_BELOW
    assert row["ve"][0] == "open"
    # one member: the standard error is its fit's own
    assert math.isfinite(row["be"].se) and row["be"].se < 1e-3


def test_p_of_c_far_from_the_maxwellian_is_not_reproduced(tmp_path):
    # every speed at c in [1, 1.1): total variation distance 0.5 x (|10 - m dc| + (1 - m dc)) ~ 0.93
    write_member(tmp_path, "rods", 1, 20.0, 1.2, speeds=lambda c: 10.0 if 1.0 < c < 1.1 else 0.0)
    row = judged(tmp_path)["rods"]
    assert row["pc"]["tv"] > 0.9 and row["pc"]["verdict"] == "not reproduced"


def test_structure_is_judged_only_with_enough_connected_pairs(tmp_path):
    few, many = tmp_path / "few", tmp_path / "many"
    few.mkdir()
    many.mkdir()
    write_member(few, "rods", 1, 20.0, 1.2, pairs=50.0)
    write_member(many, "rods", 1, 20.0, 1.2, pairs=500.0)
    g, q, _ = judged(few)["rods"]["gq"]
    assert (g, q) == ("open", "open")
    g, q, text = judged(many)["rods"]["gq"]
    assert (g, q) == ("reproduced", "reproduced"), text


def test_s_waits_for_contacts_and_the_time_scale_ratio_is_reported(tmp_path):
    write_member(tmp_path, "rods3", 1, 20.0, 1.2, aspect=3.0, contacts=0.001)
    write_member(tmp_path, "rods5", 1, 30.0, 1.2, aspect=5.0, contacts=0.5)
    rows = judged(tmp_path)
    claims = {c[0]: c for c in strong_verdicts.across(rows)}
    s = claims["strong damping: S(t) grows with d"]
    assert s[2] == "open" and "0.1%" in s[3]
    tau = claims["the shape does not modify the cooling time scale significantly"]
    assert "largest / smallest 1.50" in tau[1] and tau[2] == "depends on reading"


def test_bad_arguments_are_refused_by_name(tmp_path):
    r = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path / "nowhere")], capture_output=True, text=True)
    assert r.returncode != 0 and "is not a folder" in r.stderr
    r = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path)], capture_output=True, text=True)
    assert r.returncode != 0 and "no SCENE_seedS.csv" in r.stderr
    r = subprocess.run([sys.executable, str(SCRIPT), str(tmp_path), "--only", "rods:1"], capture_output=True, text=True)
    assert r.returncode != 0 and "--only 'rods:1'" in r.stderr and "SCENE=SEED" in r.stderr


def claims_beta(path, claim, scene):
    for line in path.read_text().splitlines():
        cells = [c.strip() for c in line.split("|")]
        if len(cells) > 3 and cells[1] == claim and cells[2] == scene:
            return re.search(r"β = ([0-9.]+) ± ([0-9.]+)", cells[3]).groups()
    raise AssertionError(f"{claim} for {scene} not in {path}")


@pytest.mark.parametrize("batch,scene,seeds", [(1, "paper_d1_strong", "1,2,3"), (1, "paper_d2_strong", "1,2,3"),
                                               (2, "paper_d3_strong", "1,2"), (4, "paper_d4_strong", "1,3"),
                                               (5, "voronoi_quarter_strong", "1,2"), (6, "paper_d5_strong", "1,2"),
                                               (8, "voronoi_half_strong", "1,2"),
                                               # one member per scene: the fit's own standard error
                                               (7, "paper_d5_strong", "3"), (7, "paper_d3_strong", "3"),
                                               (9, "voronoi_half_strong", "3"), (9, "voronoi_quarter_strong", "3")])
def test_the_kept_members_give_the_sweeps_own_claims(batch, scene, seeds):
    kept = SOURCE / "data" / "results" / "paper_strong_verlet"
    claims = kept / f"batch_{batch}_claims.md"
    row = judged(kept, [f"{scene}={seeds}"])[scene]
    assert len(row["members"]) == len(seeds.split(","))
    for claim, est in (("strong damping: E(t) ~ t^-1.2", row["be"]), ("R(t) ~ t^-2 for every shape and damping", row["br"])):
        mean, se = claims_beta(claims, claim, scene)
        assert f"{est.mean:.3f}" == mean and f"{est.se:.3f}" == se, (claim, est.mean, est.se)


def test_reproduction_md_holds_the_table_the_kept_members_give():
    """REPRODUCTION.md's table of the strong half at the paper's size is the
    script's output on data/results/paper_strong_verlet: a member kept
    without the table regenerated (or a table edited by hand) fails here."""
    text = (SOURCE / "REPRODUCTION.md").read_text()
    begin = "<!-- strong_verdicts.py data/results/paper_strong_verlet: begin -->\n"
    end = "<!-- strong_verdicts.py: end -->"
    assert begin in text and end in text
    table = text[text.index(begin) + len(begin):text.index(end)]
    rows = judged(SOURCE / "data" / "results" / "paper_strong_verlet")
    assert table == strong_verdicts.render(rows)
