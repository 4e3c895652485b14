#!/usr/bin/env python3
"""The paper's claims judged from kept members, every batch together.

    PYTHONPATH=build/python validation/strong_verdicts.py DIR [--out FILE] [--only SCENE=SEEDS ...]

DIR holds members kept by `validation/strong_decay.py extract` (SCENE_seedS.csv
and SCENE_seedS/ with the snapshots' speeds_t*.csv and structure_t*.csv, the
summary and the scene). A sweep judges the claims of its own members only
(its claims.md); when a grid runs in batches, this script judges every kept
member of every batch at once, by the same rules (those of polydem-sweep,
apps/sweep/claims.cpp), so the verdict tables regenerate from data/results/.

It prints (markdown, to FILE or stdout) a table of the claims by shape, with
mean and standard error over each shape's members, and then every claim row
as polydem-sweep writes them. `--only paper_d3_strong=1,2` restricts a scene
to those seeds (to compare with one batch's claims.md).

The fits are polydem's own (the Python module's fit_decay: GSL, E0/(1 +
t/tau)^beta on log E), with polydem-sweep's starting point (tau at the first
sample below half, beta 1.5): the same numbers as the sweep's claims for the
same members. Needs the polydem module (PYTHONPATH=build/python).

Rules, as in apps/sweep/claims.cpp:
  exponents  each member's E/E0 (t >= 0.1 s) or R/R0 (t >= 1 s) fitted; the
             mean and standard error over members (one member: its fit
             error); judged once the members' mean last value is <= 0.02,
             reproduced when |beta - paper| <= 2 se + 0.15 (the paper's
             "about -1.2"; R's -2 the same);
  P(c)       the mean over members of the histograms at the latest snapshot
             every member has, its total variation distance from the 2D
             Maxwellian <= max(0.1, 2 x what sampling noise alone gives);
  G(r), Q(r) the snapshot with the most connected pairs (ordered pairs with
             overlap > 1e-6 m2, per member), judged with >= 100 of them:
             a G peak within 0.25 m of r = 1 and of (1 + d)/2 among the four
             highest; Q > 0 near r = 1 and min Q < 0 near (1 + d)/2;
  S(t)       mean over each member's last quarter of samples, judged once at
             least 1% of the particles have contacts in every scene: grows
             with d (no step down by more than 2 se, last - first > 2 se);
  tau        largest / smallest fitted tau of E over the scenes: <= 1.25 the
             same, >= 2 different, between depends on the reading;
  Voronoi    beta_E and beta_R within 2 se (combined) + 0.1 of the
             rectangles of the same mean aspect and damping.
"""
import argparse
import math
import os
import re
import statistics
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import strong_decay  # noqa: E402  (kept_members, read_csv, mean_se, write_text)

DECIDED_BELOW = 0.02
ABOUT_SLACK = 0.15
EXPONENT_SLACK = 0.1
MAXWELL_TV = 0.1
PEAK_WINDOW = 0.25
MIN_PAIRS = 100.0
MIN_CONTACT_FRACTION = 0.01
TIMESCALE_SAME, TIMESCALE_DIFFERENT = 1.25, 2.0
STRONG_MIN = 100.0  # gamma_N [1/s] from which the paper's damping is "strong"


def need_polydem():
    try:
        import polydem  # noqa: F401
    except ImportError as e:
        raise SystemExit("strong_verdicts.py: the polydem Python module is needed for the fits "
                         f"(PYTHONPATH=build/python after a build): {e}")
    return polydem


def num(text):
    return float(text) if text not in ("", None) else None


class Member:
    """One kept member: its series, snapshots and scene."""

    def __init__(self, folder, scene, seed):
        self.scene, self.seed = scene, seed
        rows = strong_decay.read_csv(os.path.join(folder, f"{scene}_seed{seed}.csv"))
        self.t = [float(r["time_s"]) for r in rows]
        self.e = [float(r["E_over_E0"]) for r in rows]
        self.r = [float(r["R_over_R0"]) for r in rows]
        self.series = list(zip(self.t, self.e))  # (t, E/E0), as strong_decay's windows read it
        self.s = [(float(r["time_s"]), num(r["S"]), num(r.get("fraction_with_contacts"))) for r in rows if r["S"]]
        self.dir = os.path.join(folder, f"{scene}_seed{seed}")
        self.spec = self.read_scene()

    def read_scene(self):
        """The scene as run (kept scene.toml), else the repository's data/scenes/SCENE.toml."""
        for path in (os.path.join(self.dir, "scene.toml"), os.path.join(HERE, "..", "data", "scenes", self.scene + ".toml")):
            if os.path.isfile(path):
                with open(path, "rb") as f:
                    doc = tomllib.load(f)
                species = doc.get("particles", [{}])[0]
                n = doc.get("gas", {}).get("n")
                gamma = doc.get("contact", {}).get("gamma_n")
                if n is None or gamma is None:
                    raise SystemExit(f"strong_verdicts.py: {path} has no [gas] n or [contact] gamma_n")
                return {"shape": species.get("shape", "rectangle"), "aspect": float(species.get("aspect", 1.0)),
                        "n": int(n), "gamma_n": float(gamma)}
        raise SystemExit(f"strong_verdicts.py: no scene for member {self.scene} seed {self.seed} "
                         f"(neither {self.dir}/scene.toml nor data/scenes/{self.scene}.toml)")

    def snapshots(self, prefix):
        """{time [s]: path} of the member's PREFIX_t*.csv files."""
        out = {}
        if os.path.isdir(self.dir):
            for name in os.listdir(self.dir):
                m = re.fullmatch(prefix + r"_t([0-9.]+)\.csv", name)
                if m:
                    out[float(m.group(1))] = os.path.join(self.dir, name)
        return out


def fit(polydem, t, y, t_from):
    """polydem-sweep's fit of one member's series (None when it fails)."""
    pts = [(a, b) for a, b in zip(t, y) if a > 0.0 and b > 0.0]
    if not pts:
        return None
    tau = next((a for a, b in pts if b < 0.5), pts[-1][0])
    try:
        f = polydem.fit_decay([a for a, _ in pts], [b for _, b in pts], tau, 1.5, t_from)
    except ValueError:
        return None
    return f if f["ok"] else None


class Estimate:
    """Mean and standard error over members of a fitted exponent (one member: its fit error)."""

    def __init__(self, fits, ends):
        self.n = len(fits)
        self.end = statistics.fmean(ends) if ends else math.nan
        self.mean = self.se = self.tau = self.tau_se = math.nan
        if fits:
            self.mean, se = strong_decay.mean_se([f["beta"] for f in fits])
            self.tau, tau_se = strong_decay.mean_se([f["tau"] for f in fits])
            self.se = fits[0]["beta_err"] if se is None else se
            self.tau_se = fits[0]["tau_err"] if tau_se is None else tau_se

    def ok(self):
        return math.isfinite(self.mean) and math.isfinite(self.se)


def pm(m, se, digits=3):
    if not math.isfinite(m):
        return "-"
    return f"{m:.{digits}f} ± {se:.{digits}f}" if math.isfinite(se) else f"{m:.{digits}f}"


def judge_exponent(e, expected, slack):
    if not e.ok():
        return "open", "no member's fit converged"
    tol = 2.0 * e.se + slack
    rule = f"|β - {expected:g}| <= 2 se + {slack:g} = {tol:.3f}"
    if not e.end <= DECIDED_BELOW:
        return "open", f"fell only to {e.end:.3g} (a verdict needs <= {DECIDED_BELOW:g}); rule {rule}"
    return ("reproduced" if abs(e.mean - expected) <= tol else "not reproduced"), rule


def mean_table(members, prefix):
    """The members' PREFIX snapshots averaged bin by bin at each time every member has: {time: (columns, rows)}."""
    per = [m.snapshots(prefix) for m in members]
    common = set(per[0])
    for p in per[1:]:
        common &= set(p)
    out = {}
    for t in sorted(common):
        tables = [strong_decay.read_csv(p[t]) for p in per]
        if len({len(tb) for tb in tables}) != 1:
            raise SystemExit(f"strong_verdicts.py: the members' {prefix}_t{t:g} files have different bins")
        cols = list(tables[0][0].keys())
        rows = [[statistics.fmean(float(tb[k][c]) for tb in tables) for c in cols] for k in range(len(tables[0]))]
        out[t] = (cols, rows)
    return out


def maxwell(members):
    tables = mean_table(members, "speeds")
    if not tables:
        return None
    t = max(tables)
    cols, rows = tables[t]
    c, p, m = cols.index("c"), cols.index("P"), cols.index("maxwell_2d")
    dc = rows[1][c] - rows[0][c]
    samples = max(1.0, len(members) * members[0].spec["n"])
    tv = floor = tail_p = tail_m = 0.0
    for r in rows:
        tv += 0.5 * abs(r[p] - r[m]) * dc
        q = min(max(r[m] * dc, 0.0), 1.0)
        floor += 0.5 * math.sqrt(2.0 * q * (1.0 - q) / (math.pi * samples))
        if r[c] > 2.0:
            tail_p += r[p] * dc
            tail_m += r[m] * dc
    tol = max(MAXWELL_TV, 2.0 * floor)
    return {"t": t, "tv": tv, "floor": floor, "tail_p": tail_p, "tail_m": tail_m,
            "verdict": "reproduced" if tv <= tol else "not reproduced", "tol": tol}


def richest_structure(members):
    best = None
    for t, (cols, rows) in sorted(mean_table(members, "structure").items()):
        r, g, q, n = (cols.index(k) for k in ("r_m", "G", "Q", "ordered_pairs"))
        pairs = sum(row[n] for row in rows)
        if pairs <= (best["pairs"] if best else 0.0):
            continue
        best = {"t": t, "pairs": pairs, "r": [x[r] for x in rows], "g": [x[g] for x in rows],
                "q": [x[q] for x in rows], "n": [x[n] for x in rows]}
    return best


def structure_verdicts(p, d):
    """(G verdict, Q verdict, text) for rectangles of aspect d."""
    if p is None:
        return "open", "open", "no connected pairs in any snapshot"
    top = max(p["g"])
    found = sorted(((p["g"][k], p["r"][k]) for k in range(1, len(p["g"]) - 1)
                    if p["g"][k] > p["g"][k - 1] and p["g"][k] >= p["g"][k + 1] and p["g"][k] > 0.1 * top), reverse=True)
    peaks = [r for _, r in found[:4]]
    cross = 0.5 * (1.0 + d)
    near = [k for k in range(len(p["r"])) if p["n"][k] > 0.0]
    w1 = [(p["n"][k], p["q"][k]) for k in near if abs(p["r"][k] - 1.0) <= PEAK_WINDOW]
    q1 = sum(a * b for a, b in w1) / sum(a for a, _ in w1) if w1 else math.nan
    qx = min((p["q"][k] for k in near if abs(p["r"][k] - cross) <= PEAK_WINDOW), default=math.inf)
    enough = p["pairs"] >= MIN_PAIRS
    g_ok = any(abs(r - 1.0) <= PEAK_WINDOW for r in peaks) and any(abs(r - cross) <= PEAK_WINDOW for r in peaks)
    text = (f"at t = {p['t']:g} s, {p['pairs']:.0f} connected ordered pairs per member: G peaks at r = "
            + ", ".join(f"{r:.2f}" for r in peaks) + f" m; Q near r = 1 {q1:.2f}, smallest near {cross:.2f} m {qx:.2f}")
    g = "open" if not enough else "reproduced" if g_ok else "not reproduced"
    q = "open" if not enough else "reproduced" if q1 > 0.0 and qx < 0.0 else "not reproduced"
    return g, q, text


def nematic(members):
    """S over each member's last quarter of samples: mean and se over members, and the share with contacts."""
    ss, wc = [], []
    for m in members:
        if not m.s:
            continue
        tail = m.s[len(m.s) - max(1, len(m.s) // 4):]
        ss.append(statistics.fmean(x[1] for x in tail))
        wc.append(statistics.fmean(x[2] for x in tail) if all(x[2] is not None for x in tail) else math.nan)
    if not ss:
        return None
    mean, se = strong_decay.mean_se(ss)
    return {"s": mean, "se": se if se is not None else math.nan, "with_contacts": statistics.fmean(wc)}


def load(folder, only):
    groups = {}
    for scene, seed, _ in strong_decay.kept_members(folder, "strong_verdicts.py"):
        if scene not in only or seed in only[scene]:
            groups.setdefault(scene, []).append(Member(folder, scene, seed))
    for ms in groups.values():
        ms.sort(key=lambda m: m.seed)
    return groups


def judge(groups, polydem):
    """Per scene: the estimates and verdicts; and the rows across scenes."""
    out = {}
    for scene, ms in groups.items():
        fe = [f for f in (fit(polydem, m.t, m.e, 0.1) for m in ms) if f]
        fr = [f for f in (fit(polydem, m.t, m.r, 1.0) for m in ms) if f]
        be, br = Estimate(fe, [m.e[-1] for m in ms]), Estimate(fr, [m.r[-1] for m in ms])
        spec = ms[0].spec
        row = {"members": ms, "spec": spec, "be": be, "br": br,
               "ve": judge_exponent(be, 1.2, ABOUT_SLACK), "vr": judge_exponent(br, 2.0, ABOUT_SLACK),
               "pc": maxwell(ms), "nematic": nematic(ms),
               "last": strong_decay.mean_se([b for b in (strong_decay.local_exponent(m.series, m.t[-1] / 10, m.t[-1])
                                                         for m in ms) if b is not None]),
               "t2": strong_decay.mean_se([x for x in (strong_decay.first_below(m.series, 1e-2) for m in ms) if x is not None])}
        if spec["shape"] == "rectangle" and spec["aspect"] >= 2.0:
            row["gq"] = structure_verdicts(richest_structure(ms), spec["aspect"])
        out[scene] = row
    return out


def order(scene_rows):
    """Rectangles by aspect, then the rest by name."""
    return sorted(scene_rows, key=lambda kv: (kv[1]["spec"]["shape"] != "rectangle", kv[1]["spec"]["aspect"], kv[0]))


def render(rows):
    scenes = order(rows.items())
    lines = []
    head = "| claim | " + " | ".join(name for name, _ in scenes) + " |"
    lines += [head, "|" + "---|" * (len(scenes) + 1)]

    def line(label, cell):
        lines.append(f"| {label} | " + " | ".join(cell(r) for _, r in scenes) + " |")

    line("members (seeds)", lambda r: f"{len(r['members'])} ({', '.join(str(m.seed) for m in r['members'])})")
    line("t at E/E0 = 1e-2 [s]", lambda r: strong_decay.fmt(*r["t2"], 1))
    line("fitted τ of E [s]", lambda r: pm(r["be"].tau, r["be"].tau_se, 1))
    line("β of E (paper about 1.2)", lambda r: pm(r["be"].mean, r["be"].se) + f": {r['ve'][0]}")
    line("each seed's last decade of E", lambda r: strong_decay.fmt(*r["last"]))
    line("β of R (paper 2)", lambda r: pm(r["br"].mean, r["br"].se) + f": {r['vr'][0]}")
    line("P(c): distance from the Maxwellian (noise)",
         lambda r: "-" if not r["pc"] else f"{r['pc']['tv']:.3f} ({r['pc']['floor']:.3f}) at t = {r['pc']['t']:g} s: {r['pc']['verdict']}")
    line("P(c): weight above c = 2 (Maxwellian)",
         lambda r: "-" if not r["pc"] else f"{r['pc']['tail_p']:.4f} ({r['pc']['tail_m']:.4f})")
    line("G(r), Q(r) at the packing distances",
         lambda r: "-" if "gq" not in r else f"G {r['gq'][0]}, Q {r['gq'][1]} ({r['gq'][2]})")
    line("S over the last quarter (share with contacts)",
         lambda r: "-" if not r["nematic"] else pm(r["nematic"]["s"], r["nematic"]["se"])
         + (f" ({100 * r['nematic']['with_contacts']:.2g}%)" if math.isfinite(r["nematic"]["with_contacts"]) else " (share not kept)"))
    lines.append("")
    lines.append("| claim across shapes | polydem | verdict | rule |")
    lines.append("|---|---|---|---|")
    for claim, measured, verdict, rule in across(rows):
        lines.append(f"| {claim} | {measured} | **{verdict}** | {rule} |")
    return "\n".join(lines) + "\n"


def across(rows):
    out = []
    taus = [(name, r["be"].tau) for name, r in order(rows.items()) if r["be"].ok() and r["be"].tau > 0.0]
    if len(taus) >= 2:
        lo, hi = min(t for _, t in taus), max(t for _, t in taus)
        ratio = hi / lo
        out.append(("the shape does not modify the cooling time scale significantly",
                    "fitted τ of E: " + ", ".join(f"{n} {t:.3g} s" for n, t in taus) + f"; largest / smallest {ratio:.2f}",
                    "reproduced" if ratio <= TIMESCALE_SAME else "not reproduced" if ratio >= TIMESCALE_DIFFERENT
                    else "depends on reading",
                    f"largest / smallest τ: <= {TIMESCALE_SAME:g} reproduced, >= {TIMESCALE_DIFFERENT:g} not"))
    rods = [(r["spec"]["aspect"], name, r["nematic"]) for name, r in rows.items()
            if r["spec"]["shape"] == "rectangle" and r["spec"]["aspect"] >= 2.0 and r["spec"]["gamma_n"] >= STRONG_MIN
            and r["nematic"]]
    if len(rods) >= 2:
        rods.sort()
        text = "; ".join(f"d = {d:g}: {pm(n['s'], n['se'])}" for d, _, n in rods)
        known = [n["with_contacts"] for _, _, n in rods if math.isfinite(n["with_contacts"])]
        fewest = min(known, default=math.nan)
        if known and fewest < MIN_CONTACT_FRACTION:
            out.append(("strong damping: S(t) grows with d", text, "open",
                        f"judged once at least {100 * MIN_CONTACT_FRACTION:g}% of the particles have contacts in every "
                        f"scene (fewest here: {100 * fewest:.2g}%)"))
        elif len(known) < len(rods):
            out.append(("strong damping: S(t) grows with d", text, "open",
                        "judged with the share of particles with contacts, which some members' kept series lack"))
        else:
            grows = all(rods[k][2]["s"] + 2 * math.hypot(rods[k][2]["se"], rods[k - 1][2]["se"]) >= rods[k - 1][2]["s"]
                        for k in range(1, len(rods)))
            overall = rods[-1][2]["s"] - rods[0][2]["s"] > 2 * math.hypot(rods[-1][2]["se"], rods[0][2]["se"])
            out.append(("strong damping: S(t) grows with d", text, "reproduced" if grows and overall else "not reproduced",
                        "no step down by more than 2 se from one d to the next, and S(d max) - S(d min) > 2 se"))
    for name, v in rows.items():
        if v["spec"]["shape"] != "voronoi":
            continue
        match = [(n, r) for n, r in rows.items() if r["spec"]["shape"] == "rectangle"
                 and abs(r["spec"]["aspect"] - v["spec"]["aspect"]) < 1e-9 and r["spec"]["gamma_n"] == v["spec"]["gamma_n"]]
        if not match:
            continue
        rn, r = match[0]
        if not (v["be"].ok() and r["be"].ok() and v["br"].ok() and r["br"].ok()):
            continue
        te = 2 * math.hypot(v["be"].se, r["be"].se) + EXPONENT_SLACK
        tr = 2 * math.hypot(v["br"].se, r["br"].se) + EXPONENT_SLACK
        same = abs(v["be"].mean - r["be"].mean) <= te and abs(v["br"].mean - r["br"].mean) <= tr
        out.append((f"irregular polygons behave like rectangles ({name} vs {rn})",
                    f"β_E {pm(v['be'].mean, v['be'].se)} vs {pm(r['be'].mean, r['be'].se)}; "
                    f"β_R {pm(v['br'].mean, v['br'].se)} vs {pm(r['br'].mean, r['br'].se)}",
                    "reproduced" if same else "not reproduced",
                    f"both exponents differ by <= 2 se (combined) + {EXPONENT_SLACK:g}"))
    return out


def parse_only(items):
    only = {}
    for item in items or []:
        m = re.fullmatch(r"([^=]+)=(\d+(?:,\d+)*)", item)
        if not m:
            raise SystemExit(f"strong_verdicts.py: --only '{item}': expected SCENE=SEED[,SEED...], e.g. paper_d3_strong=1,2")
        only[m.group(1)] = {int(s) for s in m.group(2).split(",")}
    return only


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("folder")
    ap.add_argument("--out")
    ap.add_argument("--only", action="append", metavar="SCENE=SEEDS")
    a = ap.parse_args()
    if not os.path.isdir(a.folder):
        raise SystemExit(f"strong_verdicts.py: '{a.folder}' is not a folder")
    only = parse_only(a.only)
    strong_decay.write_text(render(judge(load(a.folder, only), need_polydem())), a.out)


if __name__ == "__main__":
    main()
