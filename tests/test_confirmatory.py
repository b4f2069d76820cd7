"""The confirmatory study's machinery: the arms are the protocol's, harvest copies what a run made, and the
report applies the protocol's verdict rules (results/confirmatory/PROTOCOL.md)."""

from __future__ import annotations

import csv
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bipedga.spec import load_spec
from bipedga.store import read_champion
from studies.confirmatory import harvest, report

REPO = Path(__file__).resolve().parent.parent


def test_every_arm_spec_has_the_hash_and_seed_the_protocol_wrote_down():
    protocol = (REPO / "results" / "confirmatory" / "PROTOCOL.md").read_text()
    for k, (name, replicates) in report.ARMS.items():
        spec = load_spec(REPO / "experiments" / "confirmatory" / f"{name}.yaml")
        row = re.search(rf"^\| {k} \| `{name}` \|.*\| (\d+) \| (\d+) \| (\d+) \| `([0-9a-f]{{16}})` \|$", protocol, re.M)
        assert row, name
        seed, reps, gens, digest = row.groups()
        assert spec.science_hash() == digest == report.HASHES[k]
        assert (spec.run.seed, spec.run.replicates, spec.ga.generations) == (int(seed), int(reps), int(gens)) == (
            2612210 + k, replicates, int(gens))


def test_the_held_out_seeds_appear_in_no_other_spec_or_sweep():
    seeds = {str(2612210 + k) for k in report.ARMS}
    for path in (REPO / "experiments").rglob("*.yaml"):
        if path.parent.name == "confirmatory":
            continue
        assert not seeds & set(re.findall(r"\d+", path.read_text())), path


def _rows(path: Path, rows: list[dict]) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _row(walker: bool, heading: float = 0.2, former: bool | None = None, twisted: bool = False) -> dict:
    return {"walker_5000": walker, "gait_former": walker if former is None else former, "heading_error": heading,
            "drift": 0.05, "twisted_off": twisted, "walker_20000": walker, "twins_walking": 20 if walker else 0,
            "noise_1e-3_walking": 3 if walker else 0, "noise_1e-2_walking": 1, "divergence_per_s": 1.3,
            "left_minus_right_stance_s": 0.01, "motor_purity": 0.7, "step_length_ul": 0.45, "distance_5000": 28.0,
            "lower_leg_radius": 0.09, "upper_leg_radius": 0.11, "waist_radius": 0.06}


@pytest.mark.parametrize("walkers, verdict", [(7, "reproduces"), (6, "partly reproduces"), (0, "contradicts")])
def test_claim_1_verdicts_follow_the_protocols_thresholds(tmp_path, walkers, verdict):
    _rows(tmp_path / "c1_decoupled" / "classes.csv", [_row(i < walkers) for i in range(12)])
    text = report.report(tmp_path)
    line = next(x for x in text.splitlines() if x.startswith("| 1: decoupled walks"))
    assert line.endswith(f"| {verdict} |"), line


def test_an_unfinished_arm_is_interim_and_decides_nothing(tmp_path):
    _rows(tmp_path / "c1_decoupled" / "classes.csv", [_row(True) for _ in range(5)])
    line = next(x for x in report.report(tmp_path).splitlines() if x.startswith("| 1: decoupled walks"))
    assert "5 of 5" in line and line.endswith("| interim |")


def test_claim_2_needs_the_veering_world_and_then_the_straighter_arm(tmp_path):
    def claim2() -> str:
        return next(x for x in report.report(tmp_path).splitlines() if x.startswith("| 2:")).rsplit("|", 2)[1].strip()

    def arm(name: str, headings: list[float], formers: int = 8, twisted: int = 0) -> None:
        _rows(tmp_path / name / "classes.csv",
              [_row(i < formers, h, twisted=i < twisted) for i, h in enumerate(headings)])

    veering = [0.55 + 0.02 * i for i in range(8)]
    straight = [0.15 + 0.02 * i for i in range(8)]
    # Decoupled veers (median H 0.62), the paper's global sensing walks straight (0.22): the paper's finding,
    # decided only when arm 5 is in too (its test can make the verdict "partly").
    arm("c2_decoupled_spin0", veering)
    arm("c2_global_sensing_paper_spin0", straight)
    assert claim2() == "interim"
    arm("c2_global_sensing_shipped_spin0", veering)
    assert claim2() == "reproduces"
    # Straighter, but with more twisted-off gait-formers than decoupled: only partly.
    arm("c2_global_sensing_paper_spin0", straight, twisted=1)
    assert claim2() == "partly reproduces"
    # Lower median H without significance: partly.
    arm("c2_global_sensing_paper_spin0", [0.50, 0.52, 0.54, 0.56, 0.60, 0.62, 0.64, 0.66])
    assert claim2() == "partly reproduces"
    # The other way round: contradicted, unless the shipped variant (arm 5) passes the test, which makes it partly.
    arm("c2_global_sensing_paper_spin0", [0.70 + 0.02 * i for i in range(8)])
    assert claim2() == "contradicts"
    arm("c2_global_sensing_shipped_spin0", straight)
    assert claim2() == "partly reproduces"
    # A world in which decoupled does not veer cannot test it.
    arm("c2_decoupled_spin0", [0.10 + 0.01 * i for i in range(8)])
    assert claim2().startswith("not testable")
    # Too few gait-formers: underpowered, whatever the headings, and the counts are the result.
    arm("c2_decoupled_spin0", [0.6] * 8, formers=3, twisted=2)
    assert claim2().startswith("underpowered")
    line = next(x for x in report.report(tmp_path).splitlines() if x.startswith("| 2:"))
    assert "gait-formers 8 of 8 against 3 of 8" in line and "twisted-off runs 0 of 8 against 2 of 8" in line, line


@pytest.mark.parametrize("rate, verdict", [(0.2, "reproduces"),
                                           (1.3, "reproduces by the count rule; not a stable limit cycle by the divergence reading (chaotic)")])
def test_claim_4_shows_both_fixed_readings_where_they_disagree(tmp_path, rate, verdict):
    for name in ("c1_decoupled", "c1_global_sensing"):
        _rows(tmp_path / name / "classes.csv", [dict(_row(True), divergence_per_s=rate) for _ in range(12)])
    line = next(x for x in report.report(tmp_path).splitlines() if x.startswith("| 4:"))
    assert line.endswith(f"| {verdict} |"), line


def test_claim_3_table_names_each_departure_and_its_comparison(tmp_path):
    _rows(tmp_path / "c1_decoupled" / "classes.csv", [_row(True) for _ in range(12)])
    _rows(tmp_path / "c1_decoupled" / "control_generation150.csv", [_row(i < 9) for i in range(12)])
    _rows(tmp_path / "c4_torque60" / "classes.csv", [_row(i < 3) for i in range(6)])
    _rows(tmp_path / "c2_decoupled_spin0" / "classes.csv", [_row(i < 4) for i in range(8)])
    lines = report.report(tmp_path).splitlines()
    torque = next(x for x in lines if "75 -> 60" in x)
    assert "**3 of 6**" in torque and "9 of 12 (arm 1 at 150)" in torque and "| -0.25 |" in torque, torque
    assert torque.startswith("| 7 |") and torque.endswith("(Holm over 1 of 4 so far) |")
    world = next(x for x in lines if x.startswith("| 3 vs 1 |"))
    assert "friction 0.2 -> 0" in world and "**4 of 8**" in world and "12 of 12 (arm 1)" in world and "| -0.50 |" in world, world


def test_holm_keeps_order_and_never_lowers_a_p_value():
    raw = [0.01, 0.04, 0.03, 0.2]
    adjusted = report.holm(raw)
    assert adjusted == pytest.approx([0.04, 0.09, 0.09, 0.2])
    assert all(a >= r for a, r in zip(adjusted, raw))


def test_harvest_copies_complete_replicates_without_their_trajectory(tmp_path, bipedga_exe):
    run = tmp_path / "runs" / "smoke"
    subprocess.run([str(bipedga_exe), "evolve", str(REPO / "experiments" / "smoke.yaml"), "--out", str(run),
                    "--replicates", "2", "--workers", "0"], check=True, capture_output=True)
    out = tmp_path / "results" / "smoke"
    assert harvest.harvest_arm(run, out) == [0, 1]
    for r in (0, 1):
        kept = read_champion(out / f"replicate-0{r}" / "best.h5")
        made = read_champion(run / f"replicate-0{r}" / "best.h5")
        assert kept.trajectory is None and made.trajectory is not None
        assert np.array_equal(kept.genome, made.genome) and kept.fitness == made.fitness
        with open(out / f"replicate-0{r}" / "fitness.csv") as fh:
            table = list(csv.DictReader(fh))
        assert float(table[-1]["best"]) == made.fitness
    assert load_spec(out / "spec.yaml") == load_spec(run / "spec.yaml")


def test_only_new_keeps_the_rows_of_champions_already_classed_and_only_those(tmp_path):
    """report --only-new: a committed champion whose classes.csv row was made from the same file keeps it, byte for
    byte; a row that names another fitness (the file changed since) is not the same champion's."""
    arm = tmp_path / "c1_decoupled" / "replicate-00"
    arm.mkdir(parents=True)
    source = REPO / "results" / "confirmatory" / "c1_decoupled"
    (arm / "best.h5").write_bytes((source / "replicate-00" / "best.h5").read_bytes())
    with open(source / "classes.csv", newline="") as fh:
        rows = list(csv.DictReader(fh))
    # A marker no re-run can make (20 twins at most): it survives only if the row is kept, not re-made.
    row = dict(rows[0], champion=str(arm / "best.h5"), twins_walking="999")
    _rows(tmp_path / "c1_decoupled" / "classes.csv", [row])
    before = (tmp_path / "c1_decoupled" / "classes.csv").read_bytes()
    report.classify_all(tmp_path, workers=1, only_new=True)  # nothing to re-run: the one champion has its row
    assert (tmp_path / "c1_decoupled" / "classes.csv").read_bytes() == before
    assert report._same_champion(row, arm / "best.h5")
    assert not report._same_champion(dict(row, fitness=repr(float(row["fitness"]) + 1e-12)), arm / "best.h5")
    assert not report._same_champion(dict(row, replicate="1"), arm / "best.h5")


def test_an_interval_never_rounds_onto_a_rate_it_excludes():
    assert report.ci(12, 12) == "0.74-1.00" and report.ci(0, 12) == "0.00-0.26"  # exact endpoints stay two decimals
    assert report.ci(7, 8) == "0.47-0.997"  # excludes the paper's 6 of 6, and says so
    assert report.ci(1, 8) == "0.003-0.53"


def test_the_veering_figure_draws_the_re_run_the_report_classed(tmp_path):
    from studies.confirmatory import figures

    arm = REPO / "results" / "confirmatory" / "c2_decoupled_spin0"
    row = next(r for r in report.read_rows(arm / "classes.csv") if r["champion"].endswith("replicate-00/best.h5"))
    xy, stop = figures.rerun_path(arm / "replicate-00" / "best.h5")
    assert stop == row["stop_5000"]
    assert xy[-1, 0] - xy[0, 0] == pytest.approx(row["distance_5000"], abs=1e-9)
    # Both figures are drawn for a study with one arm in (the others shown as not run yet).
    (tmp_path / arm.name / "replicate-00").mkdir(parents=True)
    (tmp_path / arm.name / "replicate-00" / "best.h5").write_bytes((arm / "replicate-00" / "best.h5").read_bytes())
    _rows(tmp_path / arm.name / "classes.csv", [dict(row, champion=str(tmp_path / arm.name / "replicate-00" / "best.h5"))])
    subprocess.run([sys.executable, "-m", "studies.confirmatory.figures", str(tmp_path)],
                   cwd=REPO, check=True, capture_output=True)
    assert all((tmp_path / "figures" / f"{n}.png").stat().st_size > 10_000 for n in ("walkers", "veering"))


def test_the_committed_report_is_what_the_committed_classes_give():
    """REPORT.md is re-derived from the classes.csv files (the report's --from-csv): no hand edit, no stale copy."""
    root = REPO / "results" / "confirmatory"
    assert (root / "REPORT.md").read_text() == report.report(root)


def test_a_committed_class_row_is_what_classifying_its_champion_gives(monkeypatch):
    """One row of classes.csv re-made from its champion (the shortest re-runs: a champion that falls)."""
    from studies.confirmatory.classify import classify

    monkeypatch.chdir(REPO)  # the rows name their champions relative to the repository
    path = REPO / "results" / "confirmatory" / "c2_decoupled_spin0" / "replicate-00" / "best.h5"
    kept = report._raw(path.parent.parent / "classes.csv")[str(path.relative_to(REPO))]
    made = classify(path.relative_to(REPO))
    assert {k: str(v) if not isinstance(v, float) else repr(v) for k, v in made.items()} == kept


def test_every_count_the_readme_reports_is_in_the_report():
    """The README's "What it finds" quotes REPORT.md: each bold count there, with the interval
    that follows it, is a count REPORT.md gives (so the README cannot drift from the champions)."""
    readme = (REPO / "README.md").read_text(encoding="utf-8")
    finds = readme.split("## What it finds", 1)[1].split("\n## ", 1)[0]
    quoted = re.findall(r"\*\*(\d+ of \d+)\*\*(?: walkers?)?(?: \(([\d.]+-[\d.]+)[;)])?", finds)
    assert len(quoted) >= 8, quoted  # claims 1 and 2 and the four reversals at least
    text = (REPO / "results" / "confirmatory" / "REPORT.md").read_text(encoding="utf-8")
    for count, interval in quoted:
        wanted = f"**{count}** ({interval})" if interval else f"**{count}**"
        assert wanted in text, f"README quotes {wanted!r}, which REPORT.md does not give"
