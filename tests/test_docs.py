"""The documentation stays true to the code and inside the repository.

- docs/spec.md is what studies/spec_reference.py writes from bipedga/spec.py (moved here from
  tests/test_spec.py, where the README embedded the table);
- every spec field's description is short, starts with its provenance tag, and its links to
  docs/ pages resolve;
- the README stays a ten-minute read and keeps the Makefile's two commands;
- Markdown links in the README, docs/ and results/FINDINGS.md resolve inside the repository;
- nothing names the paper's folder outside the repository;
- LICENSE and CITATION.cff say what a citation needs.
"""

from __future__ import annotations

import re
import unicodedata
from pathlib import Path

import pytest
from pydantic import BaseModel

from bipedga.spec import Spec, reference_table, safe_yaml

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
README_LIMIT = 15_000  # bytes: the README is read in ten minutes; the rest lives in docs/
DESCRIPTION_LIMIT = 330  # characters: a description says what a field is; reasons go in docs/decisions.md
TAGS = ("[P] ", "[L] ", "[D] ", "[U] ")


def _gen_spec():
    from studies import spec_reference

    return spec_reference


def _fields() -> list[tuple[str, str]]:
    """(dotted name, description) of every leaf field of the spec."""
    spec = Spec()
    out = []
    for section, info in Spec.model_fields.items():
        value = getattr(spec, section)
        if isinstance(value, BaseModel):
            out += [(f"{section}.{key}", sub.description or "") for key, sub in type(value).model_fields.items()]
        else:
            out.append((section, info.description or ""))
    return out


def _slug(heading: str) -> str:
    """GitHub's anchor for a Markdown heading: lower case, letters, digits, -, _ and spaces kept, spaces to -."""
    heading = heading.replace("`", "").strip().lower()
    kept = "".join(ch for ch in heading if ch in "-_ " or unicodedata.category(ch)[0] in "LNM")
    return kept.replace(" ", "-")


def _anchors(path: Path) -> set[str]:
    """Every anchor a Markdown file offers: its headings' slugs (GitHub numbers repeats) and <a id>s."""
    anchors: set[str] = set()
    seen: dict[str, int] = {}
    fenced = False
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("```"):
            fenced = not fenced
            continue
        if fenced:
            continue
        match = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if match:
            slug = _slug(match.group(1))
            n = seen.get(slug, 0)
            seen[slug] = n + 1
            anchors.add(slug if n == 0 else f"{slug}-{n}")
        anchors.update(re.findall(r'<a id="([^"]+)"', line))
    return anchors


def _documents() -> list[Path]:
    return [ROOT / "README.md", ROOT / "results" / "FINDINGS.md", *sorted(DOCS.glob("*.md"))]


# --- the spec reference --------------------------------------------------------------------------

def test_docs_spec_reference_is_generated_from_the_spec():
    """docs/spec.md is studies/spec_reference.py's output, so the docs cannot drift from the model.
    Regenerate with: .venv/bin/python -m studies.spec_reference"""
    text = (DOCS / "spec.md").read_text(encoding="utf-8")
    assert text == _gen_spec().render(), "docs/spec.md is stale: run .venv/bin/python -m studies.spec_reference"


def test_docs_spec_reference_holds_every_row_of_reference_table():
    """Every field of spec.reference_table(), with its default, is in docs/spec.md (the check that kept
    the README's table current, now on docs/spec.md)."""
    text = (DOCS / "spec.md").read_text(encoding="utf-8")
    rows = reference_table().splitlines()[2:]
    assert len(rows) == len(_fields())
    sections = re.split(r"^## ", text, flags=re.M)
    for row in rows:
        field, default = re.match(r"^\| `([^`]+)` \| (`[^`]*`) \|", row).groups()
        section, _, key = field.rpartition(".")
        body = next(s for s in sections if s.startswith(f"`{section}`" if section else "Top level"))
        assert f"| `{key}` | {default} |" in body, field


def test_docs_spec_reference_rows_are_readable():
    """One table per section and no row longer than a screen's worth or two."""
    text = (DOCS / "spec.md").read_text(encoding="utf-8")
    assert max(len(line) for line in text.splitlines()) < 450
    for section in Spec.model_fields:
        if isinstance(getattr(Spec(), section), BaseModel):
            assert f"## `{section}`" in text


# --- field descriptions --------------------------------------------------------------------------

def test_descriptions_are_short_and_tagged():
    long = {name: len(d) for name, d in _fields() if len(d) > DESCRIPTION_LIMIT}
    assert not long, f"descriptions over {DESCRIPTION_LIMIT} characters (reasons go in docs/decisions.md): {long}"
    untagged = [name for name, d in _fields() if name != "name" and not d.startswith(TAGS)]
    assert not untagged, f"descriptions without a provenance tag: {untagged}"


def test_description_links_resolve():
    """'See docs/decisions.md#spinning-friction.' names a page and an anchor that exist."""
    links = [(name, page, anchor) for name, d in _fields()
             for page, anchor in re.findall(r"\bdocs/([\w-]+\.md)(?:#([\w-]+))?", d)]
    assert links, "no description links to docs/"
    for name, page, anchor in links:
        assert (DOCS / page).is_file(), f"{name}: docs/{page} does not exist"
        if anchor:
            assert anchor in _anchors(DOCS / page), f"{name}: docs/{page} has no anchor #{anchor}"


def test_every_decision_entry_is_dated():
    """Each entry of docs/decisions.md (an <a id> anchor and its heading) carries a date."""
    text = (DOCS / "decisions.md").read_text(encoding="utf-8")
    entries = re.split(r'^<a id="', text, flags=re.M)[1:]
    assert len(entries) >= 10
    for entry in entries:
        assert re.search(r"\b20\d\d-\d\d-\d\d\b", entry), entry.split('"')[0]


# --- README, links, paths ------------------------------------------------------------------------

def test_readme_is_short_and_keeps_the_two_commands():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(readme.encode("utf-8")) <= README_LIMIT
    makefile = (ROOT / "Makefile").read_text(encoding="utf-8")
    for target in ("demo", "test"):
        assert re.search(rf"^{target}:", makefile, flags=re.M)
        assert re.search(rf"^make {target}\b", readme, flags=re.M), f"README lost `make {target}`"


def test_readme_and_findings_say_which_results_are_exploratory():
    """Both name the seed-2003 work exploratory and point to the protocol the confirmation ran by."""
    for path in (ROOT / "README.md", ROOT / "results" / "FINDINGS.md"):
        text = path.read_text(encoding="utf-8")
        assert "exploratory" in text.lower(), path
        assert "confirmatory/PROTOCOL.md" in text, path


def test_notebook_points_to_findings():
    head = "\n".join((ROOT / "results" / "README.md").read_text(encoding="utf-8").splitlines()[:12])
    assert "FINDINGS.md" in head


@pytest.mark.parametrize("doc", _documents(), ids=lambda p: str(p.relative_to(ROOT)))
def test_markdown_links_resolve_inside_the_repository(doc):
    text = doc.read_text(encoding="utf-8")
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    for target in re.findall(r"\]\(([^)\s]+)\)", text):
        if re.match(r"^[a-z]+:", target):  # a URL
            continue
        path, _, anchor = target.partition("#")
        resolved = (doc.parent / path).resolve() if path else doc
        assert resolved.is_relative_to(ROOT), f"{doc.name}: {target} points outside the repository"
        assert resolved.exists(), f"{doc.name}: {target} does not exist"
        if anchor and resolved.suffix == ".md":
            assert anchor in _anchors(resolved), f"{doc.name}: {target}: no such anchor"


def test_nothing_names_a_path_outside_the_repository():
    """The paper's recovered parameters live in docs/paper-parameters.md, not in a folder beside the clone."""
    outside = "shared" + "/paper"
    suffixes = {".md", ".py", ".yaml", ".yml", ".toml", ".cff", ".txt", ".sh", ".cfg", ".c", ".urdf"}
    skip = {".git", ".venv", "runs", "build", "node_modules", ".pytest_cache", ".ruff_cache"}
    hits = []
    for path in ROOT.rglob("*"):
        rel = path.relative_to(ROOT)
        if rel.parts[0] in skip or rel.parts[0].endswith(".egg-info") or not path.is_file():
            continue
        if path.suffix in suffixes and outside in path.read_text(encoding="utf-8", errors="replace"):
            hits.append(str(rel))
    assert not hits, f"files naming {outside}: {hits}"


# --- licence and citation ------------------------------------------------------------------------

def test_license_is_mit():
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert text.startswith("MIT License")
    assert "the bipedga developers" in text
    assert "MIT" in (ROOT / "pyproject.toml").read_text(encoding="utf-8")


def test_citation_cff_is_complete():
    """CITATION.cff parses with the project's own strict YAML loader and names the software and the paper."""
    cff = safe_yaml((ROOT / "CITATION.cff").read_text(encoding="utf-8"), "CITATION.cff")
    for key in ("cff-version", "message", "title", "authors", "license", "references"):
        assert key in cff, key
    assert str(cff["cff-version"]).startswith("1.2")
    assert cff["license"] == "MIT"
    assert cff["title"] == "bipedga"
    assert cff["authors"] and all(isinstance(a, dict) and a for a in cff["authors"])
    papers = [r for r in cff["references"] if r.get("type") == "conference-paper"]
    assert len(papers) == 1
    paper = papers[0]
    assert paper["title"] == "Bilateral decoupling in the neural control of biped locomotion"
    assert paper["year"] == 2003
    assert {"family-names": "Paul", "given-names": "Chandana"} in paper["authors"]
    assert "AMAM 2003" in paper["conference"]["name"]
