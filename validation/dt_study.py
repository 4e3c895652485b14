#!/usr/bin/env python3
"""Compares the time-step study's variants with its references.

Reads OUT/VARIANT/SCENE/seed_S/{energy,clusters,nematic}.csv and each
variant's members.csv, as validation/dt_study.sh leaves them (VARIANT is
INTEGRATOR_tcK: dt = t_c/K). At fixed times it takes, for every member, E/E0,
R/R0, the fraction of particles in clusters and S (log-interpolated in time
between samples), and compares each variant's mean over the seeds with the
reference's: the mean of the schemes' means at dt = t_c/REFERENCE_K (default 200);
where two schemes run the reference, their rows show how far apart they are:

  dev   the deviation of the variant's mean from the reference: relative [%]
        for E/E0 and R/R0, absolute for the cluster share and S
  z     that deviation in units of the seed scatter: the difference of the
        two means over the standard error of a reference's mean (its seeds'
        standard deviation / sqrt(seeds); the larger of the two schemes')

A member that stopped (an instability caught by a guard) has no values after
its stop; the variant is reported as unstable there. Writes OUT/dt_study.csv
(every comparison) and OUT/dt_study.md (the tables docs/TIME_STEP.md shows).

Usage: dt_study.py OUT [REFERENCE_K] [--times T1,T2,...] [--keep DIR]
       (REFERENCE_K default 200; times default 0.1,0.3,1,2,5 s: the 2 cm
       reading's study; the metre reading's gas is about 50 times slower)
  --keep DIR  also copies what the comparison reads (each variant's
              sweep.toml and members.csv, each member's energy, clusters and
              nematic series and stopped.txt) into DIR, in the same layout:
              small files that outlive the run folders, and that a later
              study can be compared with (dt_study.py DIR ...)
"""
import csv
import math
import os
import re
import shutil
import sys

TIMES = [0.1, 0.3, 1.0, 2.0, 5.0]
QUANTITIES = [
    ("E/E0", "energy.csv", "E_over_E0", True),
    ("R/R0", "energy.csv", "R_over_R0", True),
    ("in clusters", "clusters.csv", "fraction_in_clusters", False),
    ("S", "nematic.csv", "S", False),
]


def read_table(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return rows


def value_at(rows, column, t, log):
    """The column at time t, interpolated between the samples around it
    (in log of the value when `log`); None beyond the last sample (a
    member's samples fall on step boundaries, so the end may lie a step
    short of the nominal end time)."""
    times = [float(r["time_s"]) for r in rows]
    values = [float(r[column]) for r in rows]
    if not times or t > times[-1] * (1 + 1e-3):
        return None
    if t >= times[-1]:  # the last sample, taken at the step that reached the end (within a step of it)
        return values[-1]
    for k in range(1, len(times)):
        if times[k] >= t:
            t0, t1, v0, v1 = times[k - 1], times[k], values[k - 1], values[k]
            w = (t - t0) / (t1 - t0) if t1 > t0 else 1.0
            if log and v0 > 0 and v1 > 0:
                return math.exp((1 - w) * math.log(v0) + w * math.log(v1))
            return (1 - w) * v0 + w * v1
    return values[-1]


def variant_dt(folder):
    """The variant's dt [s] as its sweep file sets it (polydem-sweep keeps a
    copy, sweep.toml, in the sweep's folder); None when it is not a number."""
    path = os.path.join(folder, "sweep.toml")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        m = re.search(r"^dt\s*=\s*([0-9.eE+-]+)\s*(#.*)?$", f.read(), re.M)
    try:
        return float(m.group(1)) if m else None
    except ValueError:
        return None


def mean_se(xs):
    n = len(xs)
    if n == 0:
        return None, None
    m = sum(xs) / n
    if n < 2:
        return m, 0.0
    var = sum((x - m) ** 2 for x in xs) / (n - 1)
    return m, math.sqrt(var / n)


def main():
    global TIMES
    args = sys.argv[1:]
    def option(name, needs):
        """The value after `name` in args (both removed), or None."""
        if name not in args:
            return None
        k = args.index(name)
        if k + 1 >= len(args):
            sys.exit(f"dt_study.py: {name} needs {needs}")
        value = args[k + 1]
        del args[k:k + 2]
        return value

    times = option("--times", "a list of times [s], e.g. --times 5,15,50")
    if times is not None:
        try:
            TIMES = [float(x) for x in times.split(",")]
        except ValueError:
            sys.exit(f"dt_study.py: --times '{times}': not a comma-separated list of numbers")
        if not TIMES or any(not (t > 0 and math.isfinite(t)) for t in TIMES) or TIMES != sorted(TIMES):
            sys.exit(f"dt_study.py: --times '{times}': the times must be positive, finite and ascending")
    keep = option("--keep", "a folder to copy the compared series into")
    if len(args) < 1 or len(args) > 2:
        sys.exit("usage: dt_study.py OUT [REFERENCE_K] [--times T1,T2,...] [--keep DIR]")
    out = args[0]
    if not os.path.isdir(out):
        sys.exit(f"dt_study.py: OUT '{out}' is not a folder (the study's sweeps go there)")
    try:
        ref_k = int(args[1]) if len(args) > 1 else 200
    except ValueError:
        sys.exit(f"dt_study.py: REFERENCE_K '{args[1]}' is not an integer (the reference's dt = t_c/K)")
    variants = {}
    for name in sorted(os.listdir(out)):
        m = re.fullmatch(r"([a-z]+)_tc(\d+)", name)
        if m and os.path.isfile(os.path.join(out, name, "members.csv")):
            variants[name] = (m.group(1), int(m.group(2)))
    if not variants:
        sys.exit(f"dt_study.py: no finished variant in {out}")
    if keep is not None:
        if os.path.abspath(keep) == os.path.abspath(out):
            sys.exit(f"dt_study.py: --keep '{keep}' is OUT itself")
        member_files = sorted({q[1] for q in QUANTITIES}) + ["stopped.txt"]
        for v in variants:
            names = ["sweep.toml", "members.csv"] + [
                os.path.join(r["scene"], f"seed_{int(r['seed'])}", n)
                for r in read_table(os.path.join(out, v, "members.csv")) for n in member_files]
            for name in names:
                src = os.path.join(out, v, name)
                if os.path.isfile(src):
                    dst = os.path.join(keep, v, name)
                    os.makedirs(os.path.dirname(dst), exist_ok=True)
                    shutil.copyfile(src, dst + ".part")
                    os.replace(dst + ".part", dst)
    # values[(variant, scene)][(quantity, t)] = {seed: value}
    values, status, walls, ends, reasons = {}, {}, {}, {}, {}
    scenes = set()
    logs = {q[0]: q[3] for q in QUANTITIES}
    dts = {v: variant_dt(os.path.join(out, v)) for v in variants}
    for v in variants:
        for row in read_table(os.path.join(out, v, "members.csv")):
            scene, seed = row["scene"], int(row["seed"])
            scenes.add(scene)
            key = (v, scene)
            status.setdefault(key, {})[seed] = row["status"]
            walls.setdefault(key, {})[seed] = float(row["wall_s"]) if row["wall_s"] not in ("", "nan") else math.nan
            ends.setdefault(key, {})[seed] = float(row["end_time_s"]) if row["end_time_s"] not in ("", "nan") else math.nan
            folder = os.path.join(out, v, scene, f"seed_{seed}")
            stop = os.path.join(folder, "stopped.txt")
            if row["status"] != "done" and os.path.isfile(stop):
                # "... at t = 0.0843 s ...": when the guard stopped it, and which guard
                with open(stop) as f:
                    text = f.read()
                m = re.search(r"at t = ([0-9.eE+-]+) s", text)
                if m:
                    ends[key][seed] = float(m.group(1))
                # the guard is named by the message's first clause (its
                # "Likely cause" that follows mentions overlaps for every guard)
                first = text.split(". Likely cause")[0]
                why = "overlap" if "the overlap of" in first else "energy" if "kinetic energy grew" in first else \
                    "non-finite" if "non-finite" in first else "other"
                reasons.setdefault(key, set()).add(why)
            for qname, file, column, log in QUANTITIES:
                path = os.path.join(folder, file)
                if not os.path.isfile(path):
                    continue
                rows = read_table(path)
                for t in TIMES:
                    x = value_at(rows, column, t, log)
                    if x is not None:
                        values.setdefault(key, {}).setdefault((qname, t), {})[seed] = x
    refs = [v for v, (_, k) in variants.items() if k == ref_k]
    if not refs:
        sys.exit(f"dt_study.py: no variant at t_c/{ref_k} in {out}")
    lines_csv = ["scene,integrator,k,dt_s,quantity,time_s,members,mean,ref_mean,ref_se,dev,z"]
    md = []
    for scene in sorted(scenes):
        # The reference: the mean of the schemes' means at the smallest dt;
        # its yardstick, the larger of their standard errors over the seeds.
        ref = {}
        for (qname, t) in [(q[0], t) for q in QUANTITIES for t in TIMES]:
            means, ses = [], []
            for r in refs:
                m, se = mean_se(list(values.get((r, scene), {}).get((qname, t), {}).values()))
                if m is not None:
                    means.append(m)
                    ses.append(se)
            ref[(qname, t)] = (sum(means) / len(means), max(ses)) if means else (None, None)
        md.append(f"### {scene}\n")
        md.append("Reference (t_c/%d, %s): " % (ref_k, " and ".join(variants[r][0] for r in refs)) + "; ".join(
            "%s %s" % (q[0], ", ".join("%.4g ± %.2g" % ref[(q[0], t)] if ref[(q[0], t)][0] is not None else "-"
                                       for t in TIMES)) for q in QUANTITIES) + f" at t = {TIMES} s.\n")
        mid, last = TIMES[len(TIMES) // 2], TIMES[-1]
        shown = [("E/E0", t) for t in TIMES] + [("in clusters", mid), ("in clusters", last), ("R/R0", last), ("S", last)]
        md.append("| scheme | dt | members done | wall per member [s] | " +
                  " | ".join(f"{q} at {t:g} s" for q, t in shown) + " | largest \\|z\\| |")
        md.append("|" + "---|" * (5 + len(shown)))
        order = sorted(variants, key=lambda v: (variants[v][0], variants[v][1]))
        for v in order:
            integ, k = variants[v]
            key = (v, scene)
            if key not in status:
                continue
            st = status[key]
            done = sum(1 for s in st.values() if s == "done")
            w = [x for x in walls[key].values() if not math.isnan(x)]
            wall = sorted(w)[len(w) // 2] if w else math.nan
            cells, zmax = [], 0.0
            for qname, _, _, _ in QUANTITIES:
                for t in TIMES:
                    xs = list(values.get(key, {}).get((qname, t), {}).values())
                    m, _ = mean_se(xs)
                    rm, rse = ref[(qname, t)]
                    dev = z = None
                    if m is not None and rm is not None and len(xs) == len(st):
                        # E and R: relative [%]; the cluster share and S: absolute
                        dev = (100.0 * (m - rm) / rm if rm != 0 else None) if logs[qname] else m - rm
                        z = (m - rm) / rse if rse and rse > 0 else None
                        if z is not None:
                            zmax = max(zmax, abs(z))
                    lines_csv.append(",".join(str(x) for x in [
                        scene, integ, k, "" if dts[v] is None else "%.6g" % dts[v], qname, t, len(xs),
                        "" if m is None else "%.8g" % m, "" if rm is None else "%.8g" % rm,
                        "" if rse is None else "%.4g" % rse, "" if dev is None else "%.4g" % dev,
                        "" if z is None else "%.3g" % z]))
                    if (qname, t) in shown:
                        if m is None or len(xs) < len(st):
                            stops = [ends[key][s] for s in st if st[s] != "done"]
                            stops = [x for x in stops if not math.isnan(x)]
                            cell = "stopped" + (f" by the {'/'.join(sorted(reasons.get(key, [])))} guard" if
                                                reasons.get(key) else "") + \
                                   (f" from t = {min(stops):.3g} s" if stops else "")
                        elif dev is None:
                            cell = f"{m:.3g}"
                        else:
                            cell = (f"{dev:+.1f}%" if logs[qname] else f"{dev:+.3f}") + (f" ({z:+.1f})" if z is not None else "")
                        cells.append((shown.index((qname, t)), cell))
            cells = [c for _, c in sorted(cells)]
            if done == 0:  # every member stopped: say it once
                first = next((c for c in cells if c.startswith("stopped")), "stopped")
                cells = [first + " (every member)"] + ["-"] * (len(cells) - 1)
            wall_text = "-" if math.isnan(wall) else f"{wall:.0f}"
            md.append(f"| {integ} | t_c/{k} | {done}/{len(st)} | {wall_text} | " + " | ".join(cells) +
                      f" | {zmax:.1f} |")
        md.append("")
    with open(os.path.join(out, "dt_study.csv"), "w") as f:
        f.write("\n".join(lines_csv) + "\n")
    with open(os.path.join(out, "dt_study.md"), "w") as f:
        f.write("\n".join(md))
    print("\n".join(md))


if __name__ == "__main__":
    main()
