"""The analysis scripts behind REPRODUCTION.md and docs/TIME_STEP.md
(validation/strong_decay.py, validation/dt_study.py), on synthetic run
folders whose answers are known in closed form: a member whose energy falls
as t^-beta must come out with that beta, a variant offset from its reference
by a known amount with that deviation and z, a stopped variant as stopped.

Run by ctest as unit.scripts.validation (python3 FILE; no module of
polydem's needed)."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
VALIDATION = os.path.join(HERE, "..", "..", "validation")
sys.path.insert(0, VALIDATION)

import dt_study  # noqa: E402
import strong_decay  # noqa: E402


def power_series(beta, t0=1.0, t1=300.0, n=120, stop=None):
    """E/E0 = t^-beta on log-spaced samples (and E/E0 = 1 at t = 0), up to
    the first sample at or below `stop`."""
    out = [(0.0, 1.0)]
    for k in range(n):
        t = t0 * (t1 / t0) ** (k / (n - 1))
        e = t ** -beta
        out.append((t, e))
        if stop is not None and e <= stop:
            break
    return out


def write_member_csv(path, series, share=0.1):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "E_over_E0", "R_over_R0", "fraction_in_clusters", "S"])
        for t, e in series:
            w.writerow([repr(t), repr(e), repr(e * 0.5), share, 0.0])


def read(path):
    with open(path, newline="") as f:
        return f.read()


def read_rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def run_script(*args):
    return subprocess.run([sys.executable, *args], capture_output=True, text=True)


class StrongDecayFits(unittest.TestCase):
    def test_a_pure_power_law_gives_its_exponent_in_every_window_and_band(self):
        s = power_series(1.2, stop=1e-3)
        for lo, hi in strong_decay.WINDOWS[:2]:
            self.assertAlmostEqual(strong_decay.local_exponent(s, lo, hi), 1.2, places=9)
        for hi, lo in strong_decay.BANDS:
            beta, ta, tb = strong_decay.band_exponent(s, hi, lo)
            self.assertAlmostEqual(beta, 1.2, places=9)
            # the band's samples lie where t^-1.2 is inside it
            self.assertGreaterEqual(ta, hi ** (-1 / 1.2) * (1 - 1e-12))
            self.assertLessEqual(tb, lo ** (-1 / 1.2) * (1 + 1e-12))

    def test_a_window_the_samples_do_not_cover_is_left_out(self):
        s = power_series(1.0, t1=2.0)  # samples to t = 2 s only
        self.assertIsNone(strong_decay.local_exponent(s, 1.0, 10 ** 0.5))  # covers 60% of the window in log t
        self.assertIsNotNone(strong_decay.local_exponent(s, 1.0, 2.0))
        self.assertIsNone(strong_decay.band_exponent(power_series(1.0, t1=5.0), 1e-2, 1e-3))

    def test_first_below_and_mean_se(self):
        s = power_series(1.0, stop=1e-2)
        self.assertAlmostEqual(strong_decay.first_below(s, 1e-2), s[-1][0])
        self.assertIsNone(strong_decay.first_below(s, 1e-3))
        m, se = strong_decay.mean_se([1.0, 2.0, 3.0])
        self.assertAlmostEqual(m, 2.0)
        self.assertAlmostEqual(se, 1.0 / math.sqrt(3))
        self.assertEqual(strong_decay.mean_se([1.5]), (1.5, None))


class StrongDecayFolders(unittest.TestCase):
    def make_sweep(self, root, finished=True):
        mdir = os.path.join(root, "sweep", "rods", "seed_7")
        os.makedirs(mdir)
        with open(os.path.join(mdir, "energy.csv"), "w") as f:
            f.write("time_s,E_over_E0,R_over_R0\n0,1,1\n1.5,0.25,0.125\n3,0.0625,0.02\n")
        with open(os.path.join(mdir, "clusters.csv"), "w") as f:
            f.write("time_s,fraction_in_clusters\n0,0\n3,0.2\n")  # no sample at t = 1.5 s
        with open(os.path.join(mdir, "nematic.csv"), "w") as f:
            f.write("time_s,S\n0,0\n1.5,0.3\n3,0.4\n")
        with open(os.path.join(mdir, "polydem-manifest.txt"), "w") as f:
            f.write("format = 1\nstate = %s\n" % ("finished" if finished else "running"))
        # The snapshot's files that extract keeps, and one it does not.
        for name, text in (("speeds_t0003.000.csv", "c,P,maxwell_2d\n0.05,0.1,0.08\n"),
                           ("structure_t0003.000.csv", "r_m,G,Q,ordered_pairs\n0.05,0,0,0\n"),
                           ("summary.txt", "polydem-run: rods\n"), ("state_t0003.000.csv", "id\n")):
            with open(os.path.join(mdir, name), "w") as f:
                f.write(text)
        return os.path.join(root, "sweep")

    def test_extract_joins_the_series_on_time_and_leaves_out_unfinished_members(self):
        with tempfile.TemporaryDirectory() as root:
            sweep = self.make_sweep(root)
            to = os.path.join(root, "kept")
            r = run_script(os.path.join(VALIDATION, "strong_decay.py"), "extract", sweep, "--to", to)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(sorted(os.listdir(to)), ["rods_seed7", "rods_seed7.csv"])
            kept = os.path.join(to, "rods_seed7")
            self.assertEqual(sorted(os.listdir(kept)), ["speeds_t0003.000.csv", "structure_t0003.000.csv", "summary.txt"])
            with open(os.path.join(kept, "speeds_t0003.000.csv")) as f:
                self.assertEqual(f.read(), "c,P,maxwell_2d\n0.05,0.1,0.08\n")
            rows = read_rows(os.path.join(to, "rods_seed7.csv"))
            self.assertEqual([r["time_s"] for r in rows], ["0", "1.5", "3"])
            self.assertEqual([r["fraction_in_clusters"] for r in rows], ["0", "", "0.2"])
            self.assertEqual([r["S"] for r in rows], ["0", "0.3", "0.4"])
            self.assertEqual(rows[2]["E_over_E0"], "0.0625")
        with tempfile.TemporaryDirectory() as root:
            sweep = self.make_sweep(root, finished=False)
            to = os.path.join(root, "kept")
            r = run_script(os.path.join(VALIDATION, "strong_decay.py"), "extract", sweep, "--to", to)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("not finished", r.stderr)
            self.assertEqual(os.listdir(to), [])

    def test_report_gives_the_mean_standard_error_and_z_across_seeds(self):
        # three seeds decaying as t^-1.1, t^-1.2, t^-1.3: mean 1.2, se 0.1/sqrt(3)
        with tempfile.TemporaryDirectory() as d:
            for seed, beta in ((1, 1.1), (2, 1.2), (3, 1.3)):
                write_member_csv(os.path.join(d, f"rods_seed{seed}.csv"), power_series(beta, t1=1e4, n=400, stop=1e-3))
            out = os.path.join(d, "report.md")
            r = run_script(os.path.join(VALIDATION, "strong_decay.py"), "report", d, "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertFalse(os.path.exists(out + ".part"))
            text = read(out)
            se = 0.1 / math.sqrt(3)
            self.assertIn(f"1.200 ± {se:.3f}", text)
            rows = [line for line in text.splitlines() if line.startswith("| rods | E/E0 0.0032-0.01 |")]
            self.assertEqual(len(rows), 1, text)
            cells = [c.strip() for c in rows[0].strip("|").split("|")]
            self.assertEqual(cells[3], "3")
            self.assertAlmostEqual(float(cells[4]), 0.2 / se, places=1)  # z from 1
            self.assertAlmostEqual(float(cells[5]), 0.0, places=1)  # z from 1.2

    def test_report_of_a_folder_without_members_says_so(self):
        with tempfile.TemporaryDirectory() as d:
            r = run_script(os.path.join(VALIDATION, "strong_decay.py"), "report", d)
            self.assertNotEqual(r.returncode, 0)
            self.assertIn("no SCENE_seedS.csv files", r.stderr)


# The guards' messages as polydem writes them (lib/polydem/simulation/guards.cpp), shortened; the
# "Likely cause" of each mentions overlaps.
guard_texts = {
    "overlap": "the overlap of particles (ids) 4 and 9 reached 21% of the narrower one's width at t = {t} s "
               "(limit 20%). Likely cause: dt too large, or overlaps so deep that the geometry jumps\n",
    "energy": "kinetic energy grew to 7.6 J at t = {t} s, more than 5% above the bound 0.6 J. Likely cause: "
              "dt too large, or overlaps so deep that the contact geometry jumps (0.2 s)\n",
}


def write_variant(out, name, dt, members, guard="overlap"):
    """A sweep folder as polydem-sweep leaves it: sweep.toml, members.csv and
    each member's energy/clusters/nematic series. members: {seed: (scale,
    stop)}: E/E0 = scale * exp(-t), cluster share 0.1 * scale; stop = the time
    the member was stopped by the overlap guard, or None."""
    v = os.path.join(out, name)
    os.makedirs(v)
    with open(os.path.join(v, "sweep.toml"), "w") as f:
        f.write('name = "x"\n[override]\ndt = %r\n' % dt)
    with open(os.path.join(v, "members.csv"), "w") as f:
        f.write("scene,seed,status,end_time_s,E_over_E0_end,wall_s\n")
        for seed, (scale, stop) in members.items():
            f.write(f"rods,{seed},{'done' if stop is None else 'stopped'},{stop or 4.0},0.1,12\n")
            m = os.path.join(v, "rods", f"seed_{seed}")
            os.makedirs(m)
            end = 4.0 if stop is None else stop
            times = [0.0] + [t for t in (0.5, 1.0, 2.0, 3.0, 4.0) if t <= end]
            with open(os.path.join(m, "energy.csv"), "w") as f2:
                f2.write("time_s,E_over_E0,R_over_R0\n")
                for t in times:
                    f2.write(f"{t},{scale * math.exp(-t)},{scale * math.exp(-2 * t)}\n")
            with open(os.path.join(m, "clusters.csv"), "w") as f2:
                f2.write("time_s,fraction_in_clusters\n" + "".join(f"{t},{0.1 * scale}\n" for t in times))
            with open(os.path.join(m, "nematic.csv"), "w") as f2:
                f2.write("time_s,S\n" + "".join(f"{t},0\n" for t in times))
            if stop is not None:
                with open(os.path.join(m, "stopped.txt"), "w") as f2:
                    f2.write(guard_texts[guard].format(t=stop))


class DtStudy(unittest.TestCase):
    def test_value_at_interpolates_in_log_and_ends_at_the_last_sample(self):
        rows = [{"time_s": "1", "E": "1.0"}, {"time_s": "3", "E": "0.01"}]
        self.assertAlmostEqual(dt_study.value_at(rows, "E", 2.0, True), 0.1)  # geometric midpoint
        self.assertAlmostEqual(dt_study.value_at(rows, "E", 2.0, False), 0.505)
        self.assertAlmostEqual(dt_study.value_at(rows, "E", 3.002, True), 0.01)  # within 1e-3 of the end
        self.assertIsNone(dt_study.value_at(rows, "E", 3.1, True))

    def test_deviation_and_z_of_a_variant_and_a_stopped_one(self):
        with tempfile.TemporaryDirectory() as out:
            # reference: scales 0.9, 1.0, 1.1 (mean 1, se 0.1/sqrt(3)); variant: 1.04 for every seed
            write_variant(out, "verlet_tc50", 2.365e-5, {1: (0.9, None), 2: (1.0, None), 3: (1.1, None)})
            write_variant(out, "verlet_tc10", 1.1825e-4, {1: (1.04, None), 2: (1.04, None), 3: (1.04, None)})
            write_variant(out, "gear_tc10", 1.1825e-4, {1: (1.0, 0.05), 2: (1.0, 0.07)})
            write_variant(out, "gear_tc25", 4.73e-5, {1: (1.0, 0.5), 2: (1.0, 0.9)}, guard="energy")
            r = run_script(os.path.join(VALIDATION, "dt_study.py"), out, "50", "--times", "1,2,4")
            self.assertEqual(r.returncode, 0, r.stderr)
            rows = read_rows(os.path.join(out, "dt_study.csv"))
            se = 0.1 / math.sqrt(3)
            e = [r for r in rows if r["integrator"] == "verlet" and r["k"] == "10" and r["quantity"] == "E/E0"]
            self.assertEqual([float(r["time_s"]) for r in e], [1.0, 2.0, 4.0])
            for row in e:
                t = float(row["time_s"])
                self.assertAlmostEqual(float(row["dev"]), 4.0, places=2)  # percent
                self.assertAlmostEqual(float(row["ref_se"]), se * math.exp(-t), delta=1e-3 * se)
                self.assertAlmostEqual(float(row["z"]), 0.04 / se, places=2)
                self.assertEqual(row["dt_s"], "0.00011825")
            share = [r for r in rows if r["k"] == "10" and r["integrator"] == "verlet" and r["quantity"] == "in clusters"]
            self.assertAlmostEqual(float(share[0]["dev"]), 0.004, places=6)  # absolute
            md = read(os.path.join(out, "dt_study.md"))
            self.assertIn("| gear | t_c/10 | 0/2 | 12 | stopped by the overlap guard from t = 0.05 s (every member)", md)
            self.assertIn("| gear | t_c/25 | 0/2 | 12 | stopped by the energy guard from t = 0.5 s (every member)", md)
            self.assertIn("| verlet | t_c/50 | 3/3 |", md)

    def test_kept_series_give_the_same_comparison(self):
        with tempfile.TemporaryDirectory() as out, tempfile.TemporaryDirectory() as kept:
            write_variant(out, "verlet_tc50", 2.365e-5, {1: (0.9, None), 2: (1.0, None), 3: (1.1, None)})
            write_variant(out, "gear_tc10", 1.1825e-4, {1: (1.0, 0.05), 2: (1.0, 0.07)})
            script = os.path.join(VALIDATION, "dt_study.py")
            r = run_script(script, out, "50", "--times", "1,2,4", "--keep", kept)
            self.assertEqual(r.returncode, 0, r.stderr)
            r = run_script(script, kept, "50", "--times", "1,2,4")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(read(os.path.join(out, "dt_study.csv")), read(os.path.join(kept, "dt_study.csv")))
            self.assertEqual(read(os.path.join(out, "dt_study.md")), read(os.path.join(kept, "dt_study.md")))
            self.assertTrue(os.path.isfile(os.path.join(kept, "gear_tc10", "rods", "seed_1", "stopped.txt")))

    def test_bad_arguments_are_named(self):
        with tempfile.TemporaryDirectory() as out:
            for args, says in (([out, "--times", "5,1"], "ascending"),
                               ([out, "--times", "a,b"], "not a comma-separated list"),
                               ([out, "x"], "not an integer"),
                               ([os.path.join(out, "none")], "is not a folder"),
                               ([out], "no finished variant"),
                               ([out, "--keep"], "--keep needs a folder")):
                r = run_script(os.path.join(VALIDATION, "dt_study.py"), *args)
                self.assertNotEqual(r.returncode, 0, args)
                self.assertIn(says, r.stderr, args)


if __name__ == "__main__":
    unittest.main()
