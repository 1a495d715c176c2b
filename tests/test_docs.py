"""The docs stand alone: every section the code cites exists in the repository's docs.

A citation names its file (``docs/physics.md §2.4``) or, bare (``§2.4``), follows the rule the
README states: §0–§6 and §10 in docs/physics.md, §7 in docs/estimator.md, §8–§9 in
docs/detection.md. A number needs a heading that carries it; a sub-label (``§7.5b``) its own
heading; a quoted title after the number (``§9.2 "Events"``), ``mode (i)`` or a ``#n`` row of the
§10 table must occur in that section. No file cites a document outside the repository.
"""

from __future__ import annotations

import re
import unicodedata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"
CHAPTER_DOC = {**{str(n): "physics.md" for n in (0, 1, 2, 3, 4, 5, 6, 10)},
               "7": "estimator.md", "8": "detection.md", "9": "detection.md"}
# sections of other works, cited by name beside the number
EXTERNAL = re.compile(r"(Bar-Shalom|Simon|Gelb|Polach|Kalker)[^§\n]{0,30}$")
OUTSIDE_DOCUMENTS = ("domain.md", "contract.md", "ros2_from_pypi.md", "realism.md")

CITE = re.compile(
    r"(?:(?P<doc>[a-z_]+\.md) )?§ ?(?P<num>\d+(?:\.\d+)*)(?P<letter>[a-z])?"
    r"(?: mode \((?P<mode>[iv]+)\))?"
    r"(?:,? ?(?P<row>#\d+))?"
    r"(?:\s*\(?(?P<quoted>(?:\s*[\"“][^\"”\n]{1,60}[\"”],?)+)\)?)?")
QUOTE = re.compile(r"[\"“]([^\"”]+)[\"”]")
SUBSCRIPTS = str.maketrans("₀₁₂₃₄₅₆₇₈₉", "0123456789")


def normalised(text: str) -> str:
    text = unicodedata.normalize("NFC", text).translate(SUBSCRIPTS).lower()
    return re.sub(r"[\s*`_]+", " ", text)


def sections(doc: Path) -> dict[str, str]:
    """Heading label (its number, and its normalised title) → the text under it."""
    lines = doc.read_text().splitlines()
    heads, fence = [], False
    for i, line in enumerate(lines):
        fence ^= line.startswith("```")
        if not fence and re.match(r"#{1,6} ", line):
            heads.append((i, len(line) - len(line.lstrip("#")), line.lstrip("# ").strip()))
    out = {}
    for k, (i, level, title) in enumerate(heads):
        end = next((h[0] for h in heads[k + 1:] if h[1] <= level), len(lines))
        body = "\n".join(lines[i:end])
        number = re.match(r"(\d+(?:\.\d+)*[a-z]?)\.?(?:\s|–|$)", title)
        if number:
            out[number.group(1)] = body
        out[normalised(title)] = body
        if level == 1:  # "# Creep-force estimator (§7)": the whole file is that chapter
            for n in re.findall(r"§(\d+)", title):
                out.setdefault(n, body)
    return out


DOC_SECTIONS = {p.name: sections(p) for p in DOCS.glob("*.md")}


def cited_files() -> list[Path]:
    return [p for d in ("rail_adhesion", "config", "tests") for p in sorted((ROOT / d).rglob("*"))
            if p.suffix in (".py", ".yaml") and "__pycache__" not in p.parts
            and p.name != Path(__file__).name]


def problems_in(text: str, where: str) -> list[str]:
    found = []
    for m in CITE.finditer(text):
        if EXTERNAL.search(text[max(0, m.start() - 40):m.start()]):
            continue
        num, letter, mode, row = m["num"], m["letter"], m["mode"], m["row"]
        doc = m["doc"] or CHAPTER_DOC.get(num.split(".")[0])
        line = text.count("\n", 0, m.start()) + 1
        label = num + (letter or "")
        secs = DOC_SECTIONS.get(doc or "", {})
        if label not in secs:
            found.append(f"{where}:{line}: §{label} has no heading in docs/{doc}")
            continue
        body = normalised(secs[label])
        if mode and f"mode ({mode})" not in body:
            found.append(f"{where}:{line}: §{label} mode ({mode}) not in docs/{doc}")
        if row and not re.search(rf"^\| {row[1:]} \|", DOC_SECTIONS["physics.md"]["10"], re.M):
            found.append(f"{where}:{line}: {row} is not a row of physics.md §10")
        for name in QUOTE.findall(m["quoted"] or ""):
            if normalised(name).strip(" .") not in body:
                found.append(f"{where}:{line}: §{label} \"{name}\" not in docs/{doc}")
    return found


@pytest.mark.parametrize("path", cited_files(), ids=lambda p: str(p.relative_to(ROOT)))
def test_every_cited_section_exists(path):
    assert not problems_in(path.read_text(), str(path.relative_to(ROOT)))


def test_no_document_outside_the_repository_is_cited():
    files = [*cited_files(), *DOCS.glob("*.md"), ROOT / "README.md",
             *(ROOT / "scripts").glob("*"), *(ROOT / "benchmarks").glob("*.py")]
    cites = [f"{p.relative_to(ROOT)}: {name}" for p in files if p.is_file()
             for name in OUTSIDE_DOCUMENTS if name in p.read_text()]
    assert not cites, "\n".join(cites)


def test_the_checker_catches_a_missing_section_and_a_wrong_title():
    text = ('"""See docs/physics.md §2.4 and §7.9; detection.md §9.2 "Events", '
            '§9.2 "No such part"."""')
    assert problems_in(text, "x.py") == [
        "x.py:1: §7.9 has no heading in docs/estimator.md",
        'x.py:1: §9.2 "No such part" not in docs/detection.md']
