"""Re-derive every number of the confirmatory study from its committed champions, and write REPORT.md.

    .venv/bin/python -m studies.confirmatory.report [results/confirmatory] [--workers 2]

Each committed final champion (ARM/replicate-NN/best.h5) is re-run as the protocol's section 4
says (studies.confirmatory.classify; about 20 s of one core each) and arm 1's generation-150
champions by re-run A alone; the rows go to ARM/classes.csv and arm1's control to
c1_decoupled/control_generation150.csv, and REPORT.md is written from them by the rules of
sections 5 and 6. An arm with fewer replicates than the protocol planned is reported as interim
and decides no claim.
"""

from __future__ import annotations

import argparse
import csv
import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
from scipy.stats import binomtest, fisher_exact, mannwhitneyu

from bipedga import episode
from bipedga.spec import load_spec, spec_from_text
from bipedga.store import read_champion
from studies.confirmatory.classify import STEPS_A, classify
from studies.walker_check import check

ARMS = {  # arm number: (directory, planned replicates)
    1: ("c1_decoupled", 12), 2: ("c1_global_sensing", 12), 3: ("c2_decoupled_spin0", 8),
    4: ("c2_global_sensing_paper_spin0", 8), 5: ("c2_global_sensing_shipped_spin0", 8),
    6: ("c4_fitness_waist", 6), 7: ("c4_torque60", 6), 8: ("c4_mutate_crossover", 6), 9: ("c4_body_table1_8ul", 6),
}
#: The science hashes PROTOCOL.md wrote down before the runs: a committed arm must still be that arm.
HASHES = {1: "59969303dede2f44", 2: "fcb1d791df0d8018", 3: "64f048506ae61942", 4: "5d1a55fb27dcb445",
          5: "12c2e4c0f8a185c3", 6: "880f59b275cc887e", 7: "28252d6c00c28787", 8: "05db4bb5af66daa5", 9: "c72a6d03e7143376"}
PAPER = {1: (5, 6), 2: (6, 6)}
PAPER_RADII = {1: (0.056, 0.097, 0.062), 2: (0.057, 0.1, 0.13)}
LEG_LENGTH = 3.2


def control_row(path: Path) -> dict[str, object]:
    """Re-run A alone (claim 3's control: arm 1 at generation 150)."""
    champ = read_champion(path, with_trajectory=False)
    spec = spec_from_text(champ.spec_text, source=str(path))
    r = episode.evaluate(spec, champ.genome, record=True, steps=STEPS_A)
    return {"champion": str(path), "replicate": champ.replicate, "fitness": champ.fitness,
            "walker_5000": check(r.trajectory, r.stop_name, STEPS_A)[0], "stop_5000": r.stop_name}


def _write(path: Path, rows: list[dict]) -> None:
    if rows:
        with open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=list(rows[0]))
            w.writeheader()
            w.writerows(rows)


def read_rows(path: Path) -> list[dict]:
    """A classes.csv (or control) file's rows with their booleans and numbers parsed; [] if there is none."""
    if not path.is_file():
        return []
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k, v in r.items():
            r[k] = {"True": True, "False": False}.get(v, v)
            if isinstance(r[k], str):
                try:
                    r[k] = float(v)
                except ValueError:
                    pass
    return rows


def ci(x: int, n: int) -> str:
    if n == 0:
        return "n/a"
    c = binomtest(x, n).proportion_ci(method="exact")
    return f"{_bound(c.low)}-{_bound(c.high)}"


def _bound(v: float) -> str:
    """Two decimals, or three where two would round a bound that is not 0 or 1 onto 0.00 or 1.00 (7 of 8
    has 0.997, which excludes the paper's 6 of 6: "0.47-1.00" would hide it)."""
    s = f"{v:.2f}"
    return f"{v:.3f}" if s in ("0.00", "1.00") and v not in (0.0, 1.0) else s


def count(x: int, n: int) -> str:
    return f"**{x} of {n}** ({ci(x, n)})"


def mw(a: list[float], b: list[float], alternative: str = "two-sided") -> str:
    """Mann-Whitney U of a against b, with the rank-biserial r (positive: a larger) and the Hodges-Lehmann shift a - b."""
    a, b = [v for v in a if math.isfinite(v)], [v for v in b if math.isfinite(v)]
    if not a or not b:
        return "n/a (an empty group)"
    res = mannwhitneyu(a, b, alternative=alternative)
    r = 2 * res.statistic / (len(a) * len(b)) - 1
    hl = float(np.median(np.subtract.outer(a, b)))
    return f"U = {res.statistic:.0f}, p = {res.pvalue:.3g} ({alternative}), r = {r:+.2f}, shift {hl:+.3f} (n = {len(a)}, {len(b)})"


def med(values: list[float], fmt: str = ".3f") -> str:
    """Median (least-greatest); a range with a negative end reads "a to b", not "-0.010--0.002"."""
    v = [x for x in values if math.isfinite(x)]
    if not v:
        return "n/a"
    lo, hi = f"{min(v):{fmt}}", f"{max(v):{fmt}}"
    return f"{np.median(v):{fmt}} ({lo}{' to ' if min(v) < 0 else '-'}{hi})"


def holm(pvalues: list[float]) -> list[float]:
    order = np.argsort(pvalues)
    out, running = [0.0] * len(pvalues), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(pvalues) - rank) * pvalues[i]))
        out[i] = running
    return out


def _raw(path: Path) -> dict[str, dict]:
    """A CSV file's rows as written (strings), by their champion column."""
    if not path.is_file():
        return {}
    with open(path, newline="") as fh:
        return {r["champion"]: r for r in csv.DictReader(fh)}


def _same_champion(row: dict, path: Path) -> bool:
    """True when a classes.csv row was made from this champion file as it is now (same file, replicate, fitness)."""
    champ = read_champion(path, with_trajectory=False)
    return row.get("replicate") == str(champ.replicate) and row.get("fitness") == repr(champ.fitness)


def classify_all(root: Path, workers: int, only_new: bool = False) -> None:
    """Class every committed champion (section 4) into ARM/classes.csv. With `only_new`, a champion whose row is
    already there, made from the same file, keeps it (the classes are deterministic re-runs: re-making a row gives
    the same row), so a newly harvested group costs its own re-runs only."""
    jobs: list[tuple[Path, Path]] = []
    kept: dict[Path, dict] = {}
    for _, (name, _) in ARMS.items():
        old = _raw(root / name / "classes.csv") if only_new else {}
        for p in sorted((root / name).glob("replicate-*/best.h5")):
            if str(p) in old and _same_champion(old[str(p)], p):
                kept[p] = old[str(p)]
            else:
                jobs.append((root / name, p))
    control = sorted((root / ARMS[1][0]).glob("replicate-*/generation-150.h5"))
    old_control = _raw(root / ARMS[1][0] / "control_generation150.csv") if only_new else {}
    new_control = [p for p in control if str(p) not in old_control]
    with ProcessPoolExecutor(workers) as pool:
        made = dict(zip([p for _, p in jobs], pool.map(classify, [p for _, p in jobs])))
        made_control = dict(zip(new_control, pool.map(control_row, new_control)))
    rows = kept | made
    for _, (name, _) in ARMS.items():
        mine = [rows[p] for p in sorted(rows) if p.parent.parent.name == name]
        _write(root / name / "classes.csv", mine)
    _write(root / ARMS[1][0] / "control_generation150.csv",
           [made_control.get(p) or old_control[str(p)] for p in control])


def report(root: Path) -> str:
    rows = {k: read_rows(root / name / "classes.csv") for k, (name, _) in ARMS.items()}
    control = read_rows(root / ARMS[1][0] / "control_generation150.csv")
    done = {k: len(rows[k]) == n for k, (_, n) in ARMS.items()}
    walkers = {k: [r for r in rows[k] if r["walker_5000"]] for k in ARMS}
    lines = ["# Confirmatory study: report", "",
             "Made by `.venv/bin/python -m studies.confirmatory.report` from the committed champions under",
             "`results/confirmatory/` by the rules of `PROTOCOL.md` (sections 4-6), whatever came out.",
             "Intervals are exact 95 % (Clopper-Pearson). An arm marked *interim* has not all its planned",
             "replicates yet and decides nothing.", ""]
    lines += ["## The arms", "",
              "| arm | spec | replicates done | walkers (5000 steps) | lasting (20000) | robust (18+ of 20 twins) "
              "| gait-formers (amendment 1; first definition) | twisted off (runs) |",
              "|---|---|---|---|---|---|---|---|"]
    for k, (name, n) in ARMS.items():
        rs = rows[k]
        x = len(walkers[k])
        lines.append(f"| {k} | `{name}` | {len(rs)} of {n}{'' if done[k] else ' (interim)'} | {count(x, len(rs)) if rs else '-'} | "
                     f"{sum(bool(r['walker_20000']) for r in rs)} | {sum(r['twins_walking'] >= 18 for r in rs)} | "
                     f"{sum(bool(r['gait_former']) for r in rs)}; {sum(bool(r.get('gait_former_2000')) for r in rs)} | "
                     f"{sum(bool(r['twisted_off']) for r in rs)} |")
    lines += ["", "## The claims", "", "| claim | the paper | this study | verdict |", "|---|---|---|---|"]
    for k in (1, 2):
        rs, x = rows[k], len(walkers[k])
        pw, pn = PAPER[k]
        if not rs:
            lines.append(f"| 1: {'decoupled' if k == 1 else 'global sensing'} walks | {pw} of {pn} | not run yet | - |")
            continue
        p = fisher_p(x, len(rs), pw, pn)
        c = binomtest(x, len(rs)).proportion_ci(method="exact")
        inside = c.low <= pw / pn <= c.high
        verdict = ("interim" if not done[k] else "reproduces" if x >= 7 else "partly reproduces" if x >= 1 else "contradicts")
        lines.append(f"| 1: {'decoupled' if k == 1 else 'global sensing'} walks | {pw} of {pn} | {count(x, len(rs))}; "
                     f"Fisher p = {p:.2f} against the paper; the paper's rate {'inside' if inside else 'outside'} the interval | {verdict} |")
    lines.append(claim2_line(rows, done))
    lines.append(claim4_line(walkers, done))
    lines += claim2_detail(rows)
    lines += claim3_lines(rows, walkers, control, done)
    lines += ["", "## Claims 4 and 5 per arm (walkers of re-run A)", "",
              "| arm | twins walking (of 20) | noise 1e-3 (of 3) | noise 1e-2 (of 3) | divergence (e-folds/s) "
              "| left - right stance (s) | motor purity | step length (ul) | radii lower / upper / waist (ul) |",
              "|---|---|---|---|---|---|---|---|---|"]
    for k in ARMS:
        ws = walkers[k]
        if ws:
            lines.append(f"| {k} | {med([r['twins_walking'] for r in ws], '.0f')} | {med([r['noise_1e-3_walking'] for r in ws], '.0f')} | "
                         f"{med([r['noise_1e-2_walking'] for r in ws], '.0f')} | {med([r['divergence_per_s'] for r in ws], '.2f')} | "
                         f"{med([r['left_minus_right_stance_s'] for r in ws])} | {med([r['motor_purity'] for r in ws])} | "
                         f"{med([r['step_length_ul'] for r in ws])} | {med([r['lower_leg_radius'] for r in ws])} / "
                         f"{med([r['upper_leg_radius'] for r in ws])} / {med([r['waist_radius'] for r in ws])} |")
        elif rows[k]:  # said, not left out: a missing row would read as an arm not run
            lines.append(f"| {k} | no walker of {len(rows[k])} | - | - | - | - | - | - | - |")
    lines += claim5_lines(walkers, done)
    return "\n".join(lines) + "\n"


def _formers(rows: dict) -> dict[int, list[dict]]:
    return {k: [r for r in rows[k] if r["gait_former"]] for k in (3, 4, 5)}


def fisher_p(x: int, n: int, y: int, m: int) -> float:
    """Section 5's count test: Fisher's exact, two-sided, of x of n against y of m."""
    return float(fisher_exact([[x, n - x], [y, m - y]])[1])


def _fisher(a: list[dict], b: list[dict], key: str) -> str:
    """Fisher's exact test (two-sided) of how many rows of a and of b have `key`, with the difference of proportions."""
    xa, xb = sum(bool(r[key]) for r in a), sum(bool(r[key]) for r in b)
    return (f"{xa} of {len(a)} against {xb} of {len(b)}, difference {xa / len(a) - xb / len(b):+.2f}, "
            f"Fisher p = {fisher_p(xa, len(a), xb, len(b)):.3g}")


def _straighter(fa: list[dict], f3: list[dict]) -> float:
    """Section 6's primary test: one-sided Mann-Whitney p of H of an arm's gait-formers below arm 3's."""
    if not fa or not f3:
        return math.nan
    return float(mannwhitneyu([r["heading_error"] for r in fa], [r["heading_error"] for r in f3], alternative="less").pvalue)


def claim2_line(rows: dict, done: dict) -> str:
    """Claim 2 by section 6: the manipulation check, then arm 4 against arm 3 on H; arm 5 can make it "partly".

    The verdict waits for arms 3, 4 and 5 alike, since the "partly" rule reads arm 5's test."""
    head = ("| 2: global sensing straightens the gait (arms 4 vs 3, spinning friction 0) "
            "| decoupled: 2 of 5 walkers twist off, 3 veer; global sensing: straight, none stopped |")
    if not (rows[3] and rows[4]):
        return f"{head} arms 3 and 4 not run yet | - |"
    f = _formers(rows)
    h3, h4 = [r["heading_error"] for r in f[3]], [r["heading_error"] for r in f[4]]
    twists = {k: sum(bool(r["twisted_off"]) for r in f[k]) for k in f}
    veers = bool(f[3]) and (np.median(h3) >= 0.4 or twists[3] > 0)
    p4, p5 = _straighter(f[4], f[3]), _straighter(f[5], f[3])
    study = (f"heading error H of gait-formers: arm 4 {med(h4)} against arm 3 {med(h3)}; {mw(h4, h3, 'less')}; "
             f"twisted-off gait-formers {twists[4]} against {twists[3]}; manipulation check {'passed' if veers else 'failed'}")
    if rows[5]:
        study += f"; arm 5 against arm 3: p = {p5:.3g}" if math.isfinite(p5) else "; arm 5: no gait-formers"
    if not all(done[k] for k in (3, 4, 5)):
        verdict = "interim"
    elif not veers:
        verdict = "not testable in this world (manipulation check failed)"
    elif len(f[3]) < 4 or len(f[4]) < 4:
        verdict = "underpowered (fewer than 4 gait-formers in an arm)"
        study += (f"; the counts instead: gait-formers {_fisher(rows[4], rows[3], 'gait_former')}; "
                  f"twisted-off runs {_fisher(rows[4], rows[3], 'twisted_off')}")
    elif p4 < 0.05 and twists[4] <= twists[3]:
        verdict = "reproduces"
    elif np.median(h4) < np.median(h3) or p5 < 0.05:
        verdict = "partly reproduces"
    else:
        verdict = "contradicts"
    return f"{head} {study} | {verdict} |"


def claim2_detail(rows: dict) -> list[str]:
    """Claim 2's secondary measures (section 6): H, D, twisted-off and walker counts of arms 3-5."""
    out = ["", "## Claim 2 in detail (the veering world)", ""]
    if not rows[3]:
        return out + ["Arms 3-5 not run yet."]
    f = _formers(rows)
    for k in (3, 4, 5):
        if rows[k]:
            out.append(f"- arm {k}: {len(f[k])} of {len(rows[k])} runs form a gait, {sum(bool(r['twisted_off']) for r in f[k])} of them twist off; "
                       f"H {med([r['heading_error'] for r in f[k]])} rad, drift {med([r['drift'] for r in f[k]])} ul/ul")
    for k in (4, 5):
        if rows[k] and f[3]:
            out.append(f"- arm {k} against arm 3: H {mw([r['heading_error'] for r in f[k]], [r['heading_error'] for r in f[3]], 'less')}; "
                       f"drift {mw([r['drift'] for r in f[k]], [r['drift'] for r in f[3]], 'less')}")
            out.append(f"- arm {k} against arm 3, counts: walkers {_fisher(rows[k], rows[3], 'walker_5000')}; "
                       f"twisted-off runs {_fisher(rows[k], rows[3], 'twisted_off')}")
    return out


#: What each reversal changes, shipped -> reversed, and what the paper says (PROTOCOL.md section 2).
REVERSALS = {
    6: ("fitness point `rearmost` -> waist", "\"distance of the biped travelled\""),
    7: ("torque ceiling 75 -> 60", "none given (\"relatively low\")"),
    8: ("crossover children not mutated -> mutated", "\"seven mutations for each new genome created\""),
    9: ("segments and hip separation 1.6 ul -> 8 ul", "Table 1: \"h = 8 ul\", \"w = 8 ul\""),
}
#: The two departures claim 2's arms measure as a side effect: (arm with the paper's reading, the shipped arm, what changes, the paper's words).
WORLD_REVERSALS = [
    (3, 1, "torsional friction 0.2 -> 0 (decoupled)", "none given (0 is PyBullet's default)"),
    (4, 5, "position inputs x 0.001 -> x 1 (global sensing, friction 0)", "\"proportional to position without further normalization\""),
]


def claim3_lines(rows: dict, walkers: dict, control: list[dict], done: dict) -> list[str]:
    """Claim 3's table (section 6: counts, intervals, difference from the control, Holm-corrected Fisher p), and
    below it the two departures of claim 2's arms, at 300 generations: secondary, not in the Holm family."""
    out = ["", "## Claim 3: how much each of bipedga's departures from the paper's words moves the count", "",
           "Arms 6-9 against arm 1's champions of generation 150 (decoupled, 150 generations), Holm-corrected over the four; "
           "the rows \"k vs b\" are pairs of claim 2's 300-generation arms that differ in one setting, secondary (uncorrected).", "",
           "| arm | shipped -> reversed | the paper | walkers, reversed | walkers, shipped | difference | Fisher p |",
           "|---|---|---|---|---|---|---|"]
    cx = sum(bool(r["walker_5000"]) for r in control)
    tests = [(k, len(walkers[k]), len(rows[k])) for k in (6, 7, 8, 9) if rows[k]]
    raw = [fisher_p(x, n, cx, len(control)) for _, x, n in tests] if control else []
    # Holm's family is the four reversals; until all four are in, the correction covers those that are.
    family = "Holm" if all(done[k] for k in (6, 7, 8, 9)) else f"Holm over {len(tests)} of 4 so far"
    for (k, x, n), p in zip(tests, holm(raw) if raw else [math.nan] * len(tests)):
        diff = x / n - (cx / len(control) if control else math.nan)
        what, paper = REVERSALS[k]
        out.append(f"| {k}{'' if done[k] else ' (interim)'} | {what} | {paper} | {count(x, n)} | "
                   f"{cx} of {len(control)} (arm 1 at 150) | {diff:+.2f} | {p:.3f} ({family}) |")
    for k, base, what, paper in WORLD_REVERSALS:
        if rows[k] and rows[base]:
            x, n, bx, bn = len(walkers[k]), len(rows[k]), len(walkers[base]), len(rows[base])
            p = fisher_p(x, n, bx, bn)
            tag = "" if done[k] and done[base] else " (interim)"
            out.append(f"| {k} vs {base}{tag} | {what} | {paper} | {count(x, n)} | {bx} of {bn} (arm {base}) | "
                       f"{x / n - bx / bn:+.2f} | {p:.3f} |")
    return out


def noisy_walks(row: dict) -> float:
    """Noisy re-runs that walk, of the six at 1e-3 and 1e-2."""
    return row["noise_1e-3_walking"] + row["noise_1e-2_walking"]


def claim4_line(walkers: dict, done: dict) -> str:
    ws = walkers[1] + walkers[2]
    if not ws:
        return "| 4: the walkers are on a stable limit cycle | \"a stable limit cycle\" | no walkers yet | - |"
    all3 = sum(r["noise_1e-3_walking"] == 3 for r in ws)
    any1 = sum(r["noise_1e-3_walking"] >= 1 for r in ws)
    rate = float(np.median([r["divergence_per_s"] for r in ws if math.isfinite(r["divergence_per_s"])] or [math.nan]))
    verdict = ("interim" if not (done[1] and done[2]) else "reproduces" if all3 > len(ws) / 2
               else "partly reproduces" if any1 > len(ws) / 2 else "contradicts")
    chaos = "; chaotic (median rate above 0.5), not a stable limit cycle" if rate > 0.5 else ""
    if chaos and verdict != "interim":
        # Section 5 fixes both readings: the count rule gives the verdict, and a median rate above 0.5
        # means "not on a stable limit cycle, whatever D says"; where they disagree both are shown.
        verdict = f"{verdict} by the count rule; not a stable limit cycle by the divergence reading (chaotic)"
    return (f"| 4: the walkers are on a stable limit cycle | \"a stable limit cycle\" | {all3} of {len(ws)} walkers walk in 3 of 3 "
            f"noisy re-runs at 1e-3, {any1} in at least 1; median divergence {rate:.2f} e-folds/s{chaos} | {verdict} |")


def claim5_lines(walkers: dict, done: dict) -> list[str]:
    out = ["", "## Claim 5: the paper's other observations", ""]
    for k, label in ((1, "decoupled"), (2, "global sensing")):
        ws = walkers[k]
        if not ws:
            continue
        d = [r["left_minus_right_stance_s"] for r in ws if math.isfinite(r["left_minus_right_stance_s"]) and r["left_minus_right_stance_s"] != 0]
        left = sum(v > 0 for v in d)
        p = binomtest(left, len(d)).pvalue if d else math.nan
        steps = [r["step_length_ul"] for r in ws]
        best = max(ws, key=lambda r: r["distance_5000"])
        paper = PAPER_RADII[k]
        radii = [[r[f] for r in ws] for f in ("lower_leg_radius", "upper_leg_radius", "waist_radius")]
        inside = ["inside" if min(v) <= p_ <= max(v) else "outside" for v, p_ in zip(radii, paper)]
        tag = "" if done[k] else " (interim)"
        out.append(f"- {label}{tag}: left stance longer in {left} of {len(d)} walkers (sign test p = {p:.3g}: "
                   f"{'reproduces' if p < 0.05 and left > len(d) / 2 else 'not a property of the walkers'}); "
                   f"median step length {np.median(steps):.3f} ul = {np.median(steps) / LEG_LENGTH:.2f} of the leg "
                   f"({'very small: reproduces' if np.median(steps) < LEG_LENGTH / 4 else 'not very small'}); "
                   f"best walker's radii {best['lower_leg_radius']:.3f} / {best['upper_leg_radius']:.3f} / {best['waist_radius']:.3f} ul "
                   f"against the paper's {paper[0]} / {paper[1]} / {paper[2]} (the paper's value {', '.join(inside)} the walkers' ranges)")
    if walkers[1] and walkers[2]:
        out.append(f"- rounder motor outputs, arm 2 above arm 1 (one-sided): "
                   f"{mw([r['motor_purity'] for r in walkers[2]], [r['motor_purity'] for r in walkers[1]], 'greater')}")
        out.append(f"- stability, arm 2 against arm 1 on noisy re-runs walking (1e-3 and 1e-2, of 6): "
                   f"{mw([noisy_walks(r) for r in walkers[2]], [noisy_walks(r) for r in walkers[1]])}")
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("root", nargs="?", type=Path, default=Path("results/confirmatory"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--from-csv", action="store_true", help="write REPORT.md from the classes.csv files already made")
    ap.add_argument("--only-new", action="store_true",
                    help="class only the champions without a row in their arm's classes.csv (the default re-makes every row)")
    args = ap.parse_args()
    for k, (name, _) in ARMS.items():  # every committed arm must still be the arm the protocol names
        if (args.root / name / "spec.yaml").is_file():
            found = load_spec(args.root / name / "spec.yaml").science_hash()
            if found != HASHES[k]:
                raise SystemExit(f"{args.root / name / 'spec.yaml'}: science hash {found}, the protocol's arm {k} is {HASHES[k]}")
    if not args.from_csv:
        classify_all(args.root, args.workers, args.only_new)
    (args.root / "REPORT.md").write_text(report(args.root))
    print(f"wrote {args.root / 'REPORT.md'}")


if __name__ == "__main__":
    main()
