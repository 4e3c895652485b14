#!/usr/bin/env python3
"""Cluster sizes of a large run against an ensemble of smaller ones.

    validation/cluster_sizes.py keep RUN_DIR --to DIR
        keeps what a run folder says of its clusters and energy as small files
        (DIR/series.csv: t, E/E0, R/R0, share in clusters, clusters of 2 or
        more per particle, largest, mean size, S; DIR/sizes.csv: at each
        snapshot time, the number of clusters of each size), read from
        energy.csv, clusters.csv, nematic.csv and the snapshots'
        particles_*.vtp (their cluster labels; .vtk of older runs).
    validation/cluster_sizes.py compare LARGE_DIR SMALL_DIR... [--out FILE]
        markdown tables: the share of particles in clusters and the number of
        clusters per particle at common times, and the size distribution at
        each snapshot time (clusters of size s per particle, in bins of
        doubling size, and the share of the particles they hold), the large
        run beside the mean and standard error over the small ones.

A cluster is a connected component of the contact graph (overlap area above
1e-6 m^2, paper section 3), as polydem-run labels it in particles_*.vtp.
"""
import argparse
import csv
import math
import os
import re
import statistics
import sys

import strong_decay  # validation/strong_decay.py, beside this file

BINS = [(2, 2), (3, 4), (5, 8), (9, 16), (17, 32), (33, 64), (65, 128), (129, 10 ** 9)]


def fail(msg):
    raise SystemExit(f"cluster_sizes.py: {msg}")


def read_csv(path):
    if not os.path.isfile(path):
        fail(f"{path} is missing")
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path} has no rows")
    return rows


def vtp_labels(path):
    """The cluster label of every particle in a polydem-run .vtp file (raw
    appended data, UInt64 byte counts, little-endian)."""
    with open(path, "rb") as f:
        data = f.read()
    head_end = data.find(b"<AppendedData")
    m = re.search(rb'<DataArray type="UInt32" Name="cluster" NumberOfComponents="1" format="appended" offset="(\d+)"/>',
                  data[:head_end])
    if head_end < 0 or not m:
        fail(f"{path} has no cluster labels (cell array 'cluster')")
    start = data.index(b"_", head_end) + 1 + int(m.group(1))
    size = int.from_bytes(data[start:start + 8], "little")
    raw = data[start + 8:start + 8 + size]
    if len(raw) != size or size % 4:
        fail(f"{path}: the cluster labels are cut short")
    return [int.from_bytes(raw[k:k + 4], "little") for k in range(0, size, 4)]


def vtk_labels(path):
    """The cluster label of every particle in a polydem-run VTK file
    (particles_*.vtp, or the legacy particles_*.vtk of older runs)."""
    if path.endswith(".vtp"):
        return vtp_labels(path)
    labels = []
    with open(path) as f:
        for line in f:
            if line.startswith("CELL_DATA"):
                n = int(line.split()[1])
            elif line.startswith("SCALARS cluster"):
                next(f)  # LOOKUP_TABLE
                for _ in range(n):
                    labels.append(int(next(f)))
                return labels
    fail(f"{path} has no cluster labels (SCALARS cluster)")


def keep(run, to):
    manifest = os.path.join(run, "polydem-manifest.txt")
    if not os.path.isfile(manifest) or not re.search(r"^state = finished$", open(manifest).read(), re.M):
        fail(f"{run} is not a finished run folder")
    energy = read_csv(os.path.join(run, "energy.csv"))
    clusters = {r["time_s"]: r for r in read_csv(os.path.join(run, "clusters.csv"))}
    nematic = {r["time_s"]: r for r in read_csv(os.path.join(run, "nematic.csv"))}
    n = None
    sizes = []
    for name in sorted(os.listdir(run)):
        m = re.fullmatch(r"particles_t(\d+\.\d+)\.vt[kp]", name)
        if not m:
            continue
        labels = vtk_labels(os.path.join(run, name))
        n = len(labels)
        count = {}
        for lab in labels:
            count[lab] = count.get(lab, 0) + 1
        hist = {}
        for c in count.values():
            if c >= 2:
                hist[c] = hist.get(c, 0) + 1
        sizes += [(float(m.group(1)), s, k, n) for s, k in sorted(hist.items())]
    if n is None:
        fail(f"{run} has no particles_*.vtp (or .vtk) snapshots")
    os.makedirs(to, exist_ok=True)
    with open(os.path.join(to, "series.csv.part"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "E_over_E0", "R_over_R0", "fraction_in_clusters", "clusters_per_particle", "largest",
                    "mean_size_of_clusters", "S"])
        for r in energy:
            c = clusters.get(r["time_s"])
            s = nematic.get(r["time_s"], {}).get("S", "")
            if c is None:
                continue
            w.writerow([r["time_s"], r["E_over_E0"], r["R_over_R0"], c["fraction_in_clusters"],
                        float(c["clusters_of_2_or_more"]) / n, c["largest"], c["mean_size_of_clusters"], s])
    with open(os.path.join(to, "sizes.csv.part"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "size", "clusters", "particles"])
        for t, s, k, total in sizes:
            w.writerow([t, s, k, total])
    for name in ("series.csv", "sizes.csv"):
        os.replace(os.path.join(to, name + ".part"), os.path.join(to, name))
    print(f"cluster_sizes.py: {run} kept in {to} ({n} particles, {len({t for t, *_ in sizes})} snapshots)")


def load(folder):
    series = [{k: float(v) if v != "" else math.nan for k, v in r.items()} for r in read_csv(os.path.join(folder, "series.csv"))]
    sizes = {}
    n = None
    for r in read_csv(os.path.join(folder, "sizes.csv")):
        t = float(r["time_s"])
        sizes.setdefault(t, {})[int(r["size"])] = int(r["clusters"])
        n = int(r["particles"])
    return series, sizes, n


def at(series, t, key):
    """The value at the last sample at or before t (the series are sampled on log times)."""
    best = None
    for r in series:
        if r["time_s"] <= t * (1 + 1e-9):
            best = r[key]
    return best


def mean_se(xs):
    """Mean and standard error of the values that are there (strong_decay.mean_se)."""
    return strong_decay.mean_se([x for x in xs if x is not None and not math.isnan(x)])


def fmt(m, se, digits=3):
    if m is None:
        return "-"
    return f"{m:.{digits}g}" + (f" ± {se:.{digits - 1}g}" if se is not None else "")


def slope(series, lo, hi, key):
    """-d log E / d log t over the samples with key (time or E/E0) in [lo, hi]."""
    pts = [(r["time_s"], r["E_over_E0"]) for r in series if r["time_s"] > 0 and lo <= r[key] <= hi]
    if len(pts) < 3:
        return None
    xs = [math.log(t) for t, _ in pts]
    ys = [math.log(e) for _, e in pts]
    mx, my = statistics.fmean(xs), statistics.fmean(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return -sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else None


def compare(large, smalls, out):
    big_series, big_sizes, big_n = load(large)
    small = [load(s) for s in smalls]
    lines = [f"The local exponent β of E ~ t^-β: N = {big_n} (one run) against N = {small[0][2]} (mean ± standard "
             f"error over {len(small)} seeds).", ""]
    lines.append("| window | β, large | β, small |")
    lines.append("|---|---|---|")
    windows = [("E/E0 in [0.1, 0.32]", 0.1, 10 ** -0.5, "E_over_E0"), ("E/E0 in [0.032, 0.1]", 10 ** -1.5, 0.1, "E_over_E0"),
               ("E/E0 in [0.01, 0.032]", 0.01, 10 ** -1.5, "E_over_E0"), ("t in [0.316, 1] s", 10 ** -0.5, 1.0, "time_s"),
               ("t in [1, 3.16] s", 1.0, 10 ** 0.5, "time_s"), ("t in [3.16, 10] s", 10 ** 0.5, 10.0, "time_s")]
    for name, lo, hi, key in windows:
        lines.append(f"| {name} | {fmt(slope(big_series, lo, hi, key), None)} | "
                     f"{fmt(*mean_se([slope(s[0], lo, hi, key) for s in small]))} |")
    lines.append("")
    lines += [f"Share of particles in clusters and clusters (of 2 or more) per particle: N = {big_n} (one run) "
             f"against N = {small[0][2]} (mean ± standard error over {len(small)} seeds).", ""]
    lines.append("| t [s] | E/E0, large | E/E0, small | share in clusters, large | share, small | "
                 "clusters per particle, large | per particle, small | largest, large | largest, small |")
    lines.append("|---|---|---|---|---|---|---|---|---|")
    for t in (0.1, 0.3, 1.0, 2.0, 5.0, 10.0, 13.0):
        row = [f"{t:g}"]
        for key in ("E_over_E0", "fraction_in_clusters", "clusters_per_particle", "largest"):
            row.append(fmt(at(big_series, t, key), None))
            row.append(fmt(*mean_se([at(s[0], t, key) for s in small])))
        lines.append("| " + " | ".join(row) + " |")
    lines.append("")
    times = sorted(t for t in big_sizes if t > 0 and all(t in s[1] for s in small))
    for t in times:
        lines.append(f"Sizes at t = {t:g} s: clusters of each size per 1000 particles, and the share of the particles "
                     "they hold:")
        lines.append("")
        lines.append("| size | per 1000 particles, large | small | share of particles, large | small |")
        lines.append("|---|---|---|---|---|")
        for lo, hi in BINS:
            def per(sizes, n):
                k = sum(c for s, c in sizes.items() if lo <= s <= hi)
                p = sum(s * c for s, c in sizes.items() if lo <= s <= hi)
                return 1000.0 * k / n, p / n
            b = per(big_sizes[t], big_n)
            sm = [per(s[1][t], s[2]) for s in small]
            label = f"{lo}" if lo == hi else (f"{lo}-{hi}" if hi < 10 ** 9 else f"{lo}+")
            lines.append(f"| {label} | {b[0]:.3g} | {fmt(*mean_se([x[0] for x in sm]))} | {b[1]:.3g} | "
                         f"{fmt(*mean_se([x[1] for x in sm]))} |")
        largest_big = max(big_sizes[t]) if big_sizes[t] else 1
        largest_small = mean_se([float(max(s[1][t])) if s[1][t] else 1.0 for s in small])
        lines.append(f"| largest | {largest_big} | {fmt(*largest_small)} | | |")
        lines.append("")
    emit("\n".join(lines) + "\n", out)


def emit(text, out):
    """The text to FILE (whole or not at all: written aside, then renamed) or to stdout."""
    if not out:
        sys.stdout.write(text)
        return
    aside = out + ".part"
    with open(aside, "w") as f:
        f.write(text)
    os.replace(aside, out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = ap.add_subparsers(dest="cmd", required=True)
    keeping = commands.add_parser("keep", help="keep a run folder's clusters and energy as small files")
    keeping.add_argument("run")
    keeping.add_argument("--to", required=True)
    keeping.set_defaults(go=lambda a: keep(a.run, a.to))
    comparing = commands.add_parser("compare", help="a large run against smaller ones")
    comparing.add_argument("large")
    comparing.add_argument("small", nargs="+")
    comparing.add_argument("--out")
    comparing.set_defaults(go=lambda a: compare(a.large, a.small, a.out))
    args = ap.parse_args(argv)
    args.go(args)


if __name__ == "__main__":
    main()
