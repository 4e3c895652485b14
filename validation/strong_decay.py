#!/usr/bin/env python3
"""How the strongly damped gas cools late: E(t)'s local exponent across seeds.

    validation/strong_decay.py extract SWEEP_DIR... --to DIR
        keeps each member's series (t, E/E0, R/R0, cluster share, S, share
        of particles with contacts) of the sweeps' members
        (SCENE/seed_S/energy.csv, clusters.csv, nematic.csv) as
        DIR/SCENE_seedS.csv, and its speed distributions, G(r) and Q(r) at
        the snapshot times, its summary and its scene (speeds_t*.csv,
        structure_t*.csv, summary.txt, scene.toml) in DIR/SCENE_seedS/:
        small files that outlive the run folders (data/results/ holds the
        committed ones; validation/strong_verdicts.py judges the paper's
        claims from them).
    validation/strong_decay.py report DIR [--out FILE]
        the exponent of E ~ t^-beta by half-decade of time, for every scene
        in DIR, as the mean and standard error over its seeds, beside the
        paper's 1.2 and the hydrodynamic 1 (markdown, to FILE or stdout).

A member's exponent in a window [t0, t1] is the least-squares slope of
log E against log t over its samples inside; a member counts in a window
only when its samples span at least 80% of the window in log t (runs stop at
E/E0 = 1e-3, at different times). The yardstick is the scatter across seeds:
z = (beta - 1) / SE says how many standard errors the mean is from t^-1.
"""
import argparse
import csv
import math
import os
import re
import statistics
import sys

WINDOWS = [(10 ** (k / 2), 10 ** ((k + 1) / 2)) for k in range(0, 5)]  # [1, 3.16] ... [100, 316] s
COVER = 0.8
MIN_SEEDS_Z = 3
BANDS = [(10 ** (-k / 2), 10 ** (-(k + 1) / 2)) for k in range(2, 6)]  # E/E0 in [0.1, 0.0316] ... [0.00316, 0.001]


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"strong_decay.py: {path} has no rows")
    return rows


def extract(sweeps, to):
    os.makedirs(to, exist_ok=True)
    count = 0
    for sweep in sweeps:
        if not os.path.isdir(sweep):
            raise SystemExit(f"strong_decay.py: '{sweep}' is not a folder")
        for scene in sorted(os.listdir(sweep)):
            sdir = os.path.join(sweep, scene)
            if not os.path.isdir(sdir):
                continue
            for member in sorted(os.listdir(sdir)):
                m = re.fullmatch(r"seed_(\d+)", member)
                mdir = os.path.join(sdir, member)
                if not m or not os.path.isfile(os.path.join(mdir, "energy.csv")):
                    continue
                manifest = os.path.join(mdir, "polydem-manifest.txt")
                if not os.path.isfile(manifest) or not re.search(r"^state = finished$", open(manifest).read(), re.M):
                    print(f"strong_decay.py: {mdir} is not finished; left out", file=sys.stderr)
                    continue
                energy = read_csv(os.path.join(mdir, "energy.csv"))
                clusters = {r["time_s"]: r for r in read_csv(os.path.join(mdir, "clusters.csv"))}
                nematic = {r["time_s"]: r for r in read_csv(os.path.join(mdir, "nematic.csv"))}
                out = os.path.join(to, f"{scene}_seed{m.group(1)}.csv")
                with open(out + ".part", "w", newline="") as f:
                    w = csv.writer(f)
                    w.writerow(["time_s", "E_over_E0", "R_over_R0", "fraction_in_clusters", "S",
                                "fraction_with_contacts"])
                    for r in energy:
                        t = r["time_s"]
                        c = clusters.get(t, {}).get("fraction_in_clusters", "")
                        s = nematic.get(t, {}).get("S", "")
                        wc = nematic.get(t, {}).get("fraction_with_contacts", "")
                        w.writerow([t, r["E_over_E0"], r["R_over_R0"], c, s, wc])
                os.replace(out + ".part", out)
                # The snapshots' P(c), G(r) and Q(r), the summary's fits, the scene as run.
                keep = os.path.join(to, f"{scene}_seed{m.group(1)}")
                os.makedirs(keep, exist_ok=True)
                for name in sorted(os.listdir(mdir)):
                    if re.fullmatch(r"(speeds|structure)_t[0-9.]+\.csv|summary\.txt|scene\.toml", name):
                        with open(os.path.join(mdir, name), "rb") as src, open(os.path.join(keep, name) + ".part", "wb") as dst:
                            dst.write(src.read())
                        os.replace(os.path.join(keep, name) + ".part", os.path.join(keep, name))
                count += 1
    print(f"strong_decay.py: {count} member(s) kept in {to}")


def fit_slope(ts, es):
    xs = [math.log(t) for t in ts]
    ys = [math.log(e) for e in es]
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx <= 0.0:
        return None
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def local_exponent(series, lo, hi):
    pts = [(t, e) for t, e in series if lo <= t <= hi and t > 0 and e > 0]
    if len(pts) < 3:
        return None
    if math.log(pts[-1][0] / pts[0][0]) < COVER * math.log(hi / lo):
        return None
    slope = fit_slope([p[0] for p in pts], [p[1] for p in pts])
    return None if slope is None else -slope


def band_exponent(series, hi, lo):
    """The exponent over the samples with lo < E/E0 <= hi, and their time span."""
    pts = [(t, e) for t, e in series if lo < e <= hi and t > 0]
    if len(pts) < 3:
        return None
    slope = fit_slope([p[0] for p in pts], [p[1] for p in pts])
    return None if slope is None else (-slope, pts[0][0], pts[-1][0])


def first_below(series, level):
    for t, e in series:
        if e <= level:
            return t
    return None


def mean_se(xs):
    if not xs:
        return None, None
    if len(xs) == 1:
        return xs[0], None
    return statistics.fmean(xs), statistics.stdev(xs) / math.sqrt(len(xs))


def fmt(m, se, digits=3):
    if m is None:
        return "-"
    return f"{m:.{digits}f}" + (f" ± {se:.{digits}f}" if se is not None else " (1 seed)")


def kept_members(folder, who="strong_decay.py"):
    """(scene, seed, path) of the members kept in folder (SCENE_seedS.csv), by name; refuses a folder without any."""
    found = []
    for name in sorted(os.listdir(folder)):
        m = re.fullmatch(r"(.+)_seed(\d+)\.csv", name)
        if m:
            found.append((m.group(1), int(m.group(2)), os.path.join(folder, name)))
    if not found:
        raise SystemExit(f"{who}: no SCENE_seedS.csv files in '{folder}'")
    return found


def write_text(text, out):
    """text to the file out (whole or not at all: through out.part), or to stdout without one."""
    if not out:
        sys.stdout.write(text)
        return
    with open(out + ".part", "w") as f:
        f.write(text)
    os.replace(out + ".part", out)


def report(folder, out):
    members = {}
    for scene, seed, path in kept_members(folder):
        rows = read_csv(path)
        series = [(float(r["time_s"]), float(r["E_over_E0"])) for r in rows]
        share = [(float(r["time_s"]), float(r["fraction_in_clusters"])) for r in rows if r["fraction_in_clusters"]]
        members.setdefault(scene, []).append((seed, series, share))
    lines = []
    head = "| scene | seeds | t at E/E0 = 1e-2 [s] | t at 1e-3 [s] | " + " | ".join(
        f"β over [{lo:.3g}, {hi:.3g}] s" for lo, hi in WINDOWS) + " | β, each seed's last decade | cluster share at the end |"
    lines.append(head)
    lines.append("|" + "---|" * (head.count("|") - 1))
    zrows = []
    for scene, ms in sorted(members.items()):
        ms.sort()
        t2 = mean_se([x for x in (first_below(s, 1e-2) for _, s, _ in ms) if x is not None])
        t3 = mean_se([x for x in (first_below(s, 1e-3) for _, s, _ in ms) if x is not None])
        cells = []
        for lo, hi in WINDOWS:
            bs = [b for b in (local_exponent(s, lo, hi) for _, s, _ in ms) if b is not None]
            m, se = mean_se(bs)
            cells.append(fmt(m, se) + (f" [{len(bs)}]" if bs and len(bs) != len(ms) else ""))
            if m is not None and se and len(bs) >= MIN_SEEDS_Z:
                zrows.append((scene, f"t [{lo:.3g}, {hi:.3g}] s", m, se, len(bs)))
        last = mean_se([b for b in (local_exponent(s, s[-1][0] / 10, s[-1][0]) for _, s, _ in ms) if b is not None])
        share = mean_se([sh[-1][1] for _, _, sh in ms if sh])
        lines.append(f"| {scene} | {len(ms)} ({', '.join(str(k) for k, _, _ in ms)}) | {fmt(*t2, 2)} | {fmt(*t3, 1)} | "
                     + " | ".join(cells) + f" | {fmt(*last)} | {fmt(*share)} |")
    lines.append("")
    lines.append("By energy: β over the samples with E/E0 in each band (every seed crosses every band), and the "
                 "band's times (mean over the seeds):")
    lines.append("")
    head = "| scene | " + " | ".join(f"β for E/E0 in [{lo:.2g}, {hi:.2g}]" for hi, lo in BANDS) + " |"
    lines.append(head)
    lines.append("|" + "---|" * (head.count("|") - 1))
    seed_rows = {}
    for scene, ms in sorted(members.items()):
        cells = []
        for hi, lo in BANDS:
            fits = [f for f in (band_exponent(s, hi, lo) for _, s, _ in ms) if f is not None]
            m, se = mean_se([f[0] for f in fits])
            if m is None:
                cells.append("-")
                continue
            t0 = statistics.fmean(f[1] for f in fits)
            t1 = statistics.fmean(f[2] for f in fits)
            cells.append(fmt(m, se) + f" (t {t0:.3g}-{t1:.3g} s)" + (f" [{len(fits)}]" if len(fits) != len(ms) else ""))
            if se and len(fits) >= MIN_SEEDS_Z:
                zrows.append((scene, f"E/E0 {lo:.2g}-{hi:.2g}", m, se, len(fits)))
            seed_rows.setdefault(scene, []).append(", ".join(f"{f[0]:.3f}" for f in fits))
        lines.append(f"| {scene} | " + " | ".join(cells) + " |")
    if len(members) > 1:
        # Every member of every scene together: whether a trend with E holds
        # across the shapes (their differences then count as scatter).
        cells = []
        for hi, lo in BANDS:
            fits = [f for ms in members.values() for f in (band_exponent(s, hi, lo) for _, s, _ in ms) if f is not None]
            m, se = mean_se([f[0] for f in fits])
            cells.append(fmt(m, se) + f" [{len(fits)} members]" if m is not None else "-")
            if se and len(fits) >= MIN_SEEDS_Z:
                zrows.append(("every scene", f"E/E0 {lo:.2g}-{hi:.2g}", m, se, len(fits)))
        lines.append("| every scene together | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("Each seed's β in the same bands (seeds in the order of the first table):")
    lines.append("")
    head = "| scene | " + " | ".join(f"E/E0 in [{lo:.2g}, {hi:.2g}]" for hi, lo in BANDS) + " |"
    lines.append(head)
    lines.append("|" + "---|" * (head.count("|") - 1))
    for scene, cells in sorted(seed_rows.items()):
        lines.append(f"| {scene} | " + " | ".join(cells) + " |")
    lines.append("")
    lines.append("β: E ~ t^-β fitted over the window's samples of each seed, mean ± standard error over the seeds "
                 "([k]: only k seeds span 80% of the window). z from the hydrodynamic t^-1 and from the paper's "
                 f"t^-1.2, in standard errors across seeds (with {MIN_SEEDS_Z} seeds or more: fewer do not "
                 "estimate a standard error):")
    lines.append("")
    lines.append("| scene | window | β | seeds | z from 1 | z from 1.2 |")
    lines.append("|---|---|---|---|---|---|")
    for scene, window, m, se, n in sorted(zrows, key=lambda z: z[0]):
        lines.append(f"| {scene} | {window} | {m:.3f} ± {se:.3f} | {n} | {(m - 1) / se:+.1f} | {(m - 1.2) / se:+.1f} |")
    write_text("\n".join(lines) + "\n", out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("extract", help="keep the members' series as small CSV files")
    e.add_argument("sweeps", nargs="+")
    e.add_argument("--to", required=True)
    r = sub.add_parser("report", help="local exponents across seeds")
    r.add_argument("folder")
    r.add_argument("--out")
    a = ap.parse_args()
    if a.cmd == "extract":
        extract(a.sweeps, a.to)
    else:
        report(a.folder, a.out)


if __name__ == "__main__":
    main()
