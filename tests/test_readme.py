"""The README a newcomer reads, and the reference (``docs/reference.md``) that documents the contracts.

The README opens with the schematic, what the project is for and the two commands; the
command, JSON, model and bench reference is ``docs/reference.md`` (the book's reference
page).  The contracts are read from the program itself (its parser, its JSON, the bench
scripts), so a flag, key or bench line added without documentation fails here.
"""

import argparse
import json
import re
from pathlib import Path

import pytest
from conftest import error_of

ROOT = Path(__file__).resolve().parent.parent
README = (ROOT / "README.md").read_text()
REFERENCE = (ROOT / "docs" / "reference.md").read_text()
SCREEN = 30  # lines of a terminal or of GitHub's first view


def _section(text: str, heading: str) -> str:
    """The body of the ``## heading`` section of a markdown text."""
    m = re.search(rf"^## {re.escape(heading)}\n(.*?)(?=^## |\Z)", text, re.M | re.S)
    assert m, f"no section '## {heading}'"
    return m.group(1)


def test_readme_opens_with_schematic_purpose_and_both_commands_on_one_screen():
    first = README.splitlines()[:SCREEN]
    screen = "\n".join(first)
    assert first[0] == "# qcar_sym" and "docs/quarter-car.png" in "\n".join(first[:4])
    assert "**What it is for.**" in screen
    assert "python -m qcar_sym reproduce" in screen  # the main job
    m = re.search(r"<!-- test-command -->\s*```bash\n(.+?)\n```", screen, re.S)
    assert m and "python -m pytest" in m.group(1)  # the tests, the command .ci/run runs
    assert "docs/reference.md" in screen  # where the reference is


def test_reference_sections_live_in_docs_reference_only():
    for heading in ("Command line", "Vehicle models", "Checking a formula of your own", "Derivation cache"):
        assert f"\n## {heading}" in REFERENCE and f"\n## {heading}" not in README, heading
    assert "<!-- errata:start -->" in REFERENCE and "<!-- errata:start -->" not in README
    intro = README[: README.index("\n## Changelog\n")]
    assert len(intro.splitlines()) <= 200  # what a newcomer reads before the changelog


def test_readme_links_each_reference_section_it_names():
    # GitHub's heading anchors: lower case, punctuation dropped, spaces to hyphens
    anchors = {
        re.sub(r"[^\w\- ]", "", h.lower()).replace(" ", "-")
        for h in re.findall(r"^#+ (.+)$", REFERENCE, re.M)
    }
    links = re.findall(r"\]\(docs/reference\.md#([^)]+)\)", README)
    assert len(links) >= 8
    for a in links:
        assert a in anchors, a


def test_changelog_is_the_last_section_under_one_heading():
    heads = re.findall(r"^## (.+)$", README, re.M)
    assert heads.count("Changelog") == 1 and heads[-1] == "Changelog"
    changelog = README[README.index("\n## Changelog\n") :]
    assert len(re.findall(r"^### ", changelog, re.M)) >= 3
    assert not re.search(r"^### ", README[: README.index("\n## Changelog\n")], re.M)


def test_dependencies_are_justified_in_the_readme():
    deps = _section(README, "Dependencies")
    for name in ("platformdirs", "pytest-xdist", "pymoo", "scikit-fuzzy", "numba", "dask", "latex2mathml"):
        assert f"**{name}**" in deps, name
        assert re.search(rf"^{re.escape(name)}==", (ROOT / "environment.txt").read_text(), re.M | re.I), name


def _commands():
    from qcar_sym.cli import build_parser

    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices


def test_reference_documents_every_flag_of_every_command():
    commands = _commands()
    assert {"reproduce", "analyse", "optimise", "simulate", "sweep", "check", "book", "cache"} <= set(
        commands
    )
    for name, parser in commands.items():
        assert f"qcar_sym {name}" in REFERENCE, name
        for action in parser._actions:
            for flag in action.option_strings:
                if flag.startswith("--") and flag != "--help":
                    assert re.search(rf"`[^`]*{re.escape(flag)}\b", REFERENCE), f"{name} {flag}"


def _documented(keys, where: str) -> None:
    missing = sorted(k for k in keys if f"`{k}`" not in REFERENCE)
    assert not missing, f"{where}: keys not in docs/reference.md: {missing}"


@pytest.mark.parametrize(
    "argv",
    [
        ["analyse", "--json"],
        ["analyse", "--json", "--model", "half"],
        ["check", "--json", "--against", "K[1,1]", "k1"],
        ["optimise", "--method", "sqp", "--json"],
    ],
    ids=lambda a: " ".join(a[:3]),
)
def test_reference_documents_every_json_key(argv, capsys):
    code, out, _ = error_of(argv, capsys)
    assert code == 0
    _documented(json.loads(out), " ".join(argv))


def test_reference_documents_simulate_and_sweep_keys(capsys):
    code, out, _ = error_of(["simulate", "--road", "bump", "--duration", "1", "--json"], capsys)
    res = json.loads(out)
    assert code == 0
    _documented(res, "simulate --json")
    summary = list(res["metrics"])[:10]  # the summary keys; then <output>_rms, <output>_peak, ...
    _documented(summary, "simulate --json metrics")
    assert "`<output>_rms`" in REFERENCE and "`<actuator>_rms_N`" in REFERENCE
    argv = ["sweep", "--vary", "cs=1000:1500", "--designs", "1", "--road", "bump", "--controller", "passive"]
    code, out, _ = error_of([*argv, "--duration", "1", "--workers", "1", "--json"], capsys)
    assert code == 0
    (row,) = json.loads(out)["rows"]
    _documented(row, "sweep --json rows")


def test_reference_documents_every_reproduction_row_key_and_value_class():
    from qcar_sym.paper import reproduction as R

    # the row keys (tests/test_reproduce.py holds the rows to them) and every value of the classes
    _documented(R.FIELDS, "reproduce rows")
    for values in (R.STATUSES, R.KINDS, R.SEVERITIES, R.BASES):
        _documented(values, "reproduce row values")


def test_reference_names_every_bench_line():
    bench = _section(REFERENCE, "Benchmarks")
    lines = [
        name
        for path in sorted((ROOT / "bench").glob("*.py"))
        for name in re.findall(r'print\(f"([a-z][a-z0-9_]+): \{[^"]*\}x"\)', path.read_text())  # ratio lines
    ]
    assert len(lines) >= 15
    for name in lines:
        assert f"`{name}: " in bench, name


def test_every_readme_link_into_the_reference_finds_its_section_in_the_book():
    """README links ``docs/reference.md#<id>``; GitHub and the book's reference page must
    both have that id (the page's ids are GitHub's, :func:`qcar_sym.course.book.reference_page`)."""
    from qcar_sym.course.book import reference_page

    root = Path(__file__).resolve().parents[1]
    readme = (root / "README.md").read_text()
    page = reference_page((root / "docs" / "reference.md").read_text())
    links = set(re.findall(r"\(docs/reference\.md#([\w-]+)\)", readme))
    ids = set(re.findall(r'<h[1-6] id="([^"]+)"', page))
    assert len(links) >= 8
    assert links <= ids, sorted(links - ids)
    contents = re.findall(r'<li><a href="#([^"]+)">', page)
    assert contents and set(contents) <= ids
