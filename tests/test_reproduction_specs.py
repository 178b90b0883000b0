"""Every reproduction row is a spec whose status follows from its rule.

* perturbing the computed value past the rule's tolerance flips the verdict, for every row;
* no status is typed as a literal in the reproduction code, and no printed number of
  ``paper``/``paper_rms`` is typed there a second time;
* every paper-error row has a kind, and only those rows.
"""

import re
from pathlib import Path

import pytest
import sympy as sp

from qcar_sym.paper import printed as paper
from qcar_sym.paper import printed_rms as paper_rms
from qcar_sym.paper.reproduction import (
    FIELDS,
    KINDS,
    STATUSES,
    Above,
    AtMost,
    Near,
    NonZero,
    Rounds,
    Same,
    Spec,
    Zero,
    all_specs,
)

SRC = Path(__file__).resolve().parent.parent / "qcar_sym" / "paper" / "reproduction"
assert SRC.is_dir(), SRC


@pytest.fixture(scope="module")
def evaluated():
    """(spec, computed context, its row), each judged once for the tests below."""
    specs = all_specs()
    return [(s, ctx, s.judge(ctx)) for s in specs for ctx in (s.compute(),)]


def test_every_verdict_flips_when_the_value_crosses_its_tolerance(evaluated):
    for spec, ctx, before in evaluated:
        flipped = spec.rule.flip(ctx["value"])
        after = spec.judge({**ctx, "value": flipped})
        assert before["status"] != after["status"], spec.id
        assert {before["status"], after["status"]} == {spec.on_hold, spec.on_fail}, spec.id


def test_rows_schema_and_kinds(evaluated):
    ids = [s.id for s, _, _ in evaluated]
    assert len(ids) == len(set(ids))
    for spec, _, r in evaluated:
        assert tuple(r) == FIELDS and r["status"] in STATUSES
        if r["status"] == "paper-error":
            assert r["kind"] in KINDS, spec.id
        else:
            assert r["kind"] is None, spec.id
        if r["kind"] == "typesetting":
            assert "as printed in our copy" in r["reason"].lower(), spec.id


def test_no_literal_status_in_the_reproduction_code():
    pattern = re.compile(r'^\s*"(reproduced|given|paper-error|not-reproducible)",?\s*$')
    for path in SRC.glob("*.py"):
        for n, line in enumerate(path.read_text().splitlines(), 1):
            assert not pattern.match(line), f"{path.name}:{n}: {line.strip()}"
    for path in SRC.glob("*.py"):
        if path.name == "__init__.py":
            continue
        text = path.read_text()
        assert not re.search(r'status\s*=\s*"', text), path.name
        assert not re.search(r'on_(hold|fail)="', text), path.name


def _printed_numbers():
    """Printed numbers of paper.py / paper_rms.py that are distinctive (>= 4 significant digits)."""
    out = set()
    for v in (*paper.EQ10_17.values(), *paper_rms.TAB3["ga"].values(), paper_rms.TAB3["sqp"]["sigma"]):
        if isinstance(v, str) and len(re.sub(r"[^0-9]", "", v).lstrip("0")) >= 4:
            out.add(v)
    for z in paper.TAB2_POLES:
        out.add(f"{abs(z.real):.4f}")
        out.add(f"{abs(z.imag):.4f}")
    out |= {f"{w:.4f}" for w in paper.SEC3_NATURAL_FREQUENCIES}
    return out


def test_printed_numbers_are_not_typed_again_in_the_reproduction_code():
    numbers = _printed_numbers()
    assert "77.845" in numbers and "5.5424" in numbers
    for path in SRC.glob("*.py"):
        text = path.read_text()
        for x in numbers:
            assert not re.search(r"(?<![0-9.])" + re.escape(x) + r"(?![0-9])", text), (path.name, x)


def test_rules_directly():
    r = Rounds("6.5612")
    assert r.holds(6.56116904) and not r.holds(6.5618)
    assert not r.holds(r.flip(6.56116904)) and r.holds(r.flip(6.5618))
    assert Rounds(("1.0", "2.00")).holds((1.04, 1.996)) and not Rounds(("1.0", "2.00")).holds((1.04, 1.994))
    assert Rounds("0.0447", scale=1e9).holds(4.47e7)
    n = Near(2.0, 0.1)
    assert n.holds(2.05) and not n.holds(n.flip(2.05)) and n.holds(n.flip(3.0))
    a = AtMost(1.0)
    assert a.holds(1.0) and not AtMost(1.0, strict=True).holds(1.0) and not a.holds(a.flip(0.5))
    assert Above(0.0).holds(1e-3) and not Above(0.0).holds(0.0)
    x = sp.Symbol("x")
    assert Zero().holds(sp.sin(x) ** 2 + sp.cos(x) ** 2 - 1) and not Zero().holds(x)
    assert not Zero().holds(Zero().flip(sp.Matrix([0, 0])))
    assert NonZero().holds(x) and not NonZero().holds(x - x)
    s = Same((4, 4))
    assert s.holds((4, 4)) and not s.holds(s.flip((4, 4))) and s.holds(s.flip((3, 4)))


def test_spec_rejects_inconsistent_outcomes():
    kw = dict(compute=lambda: {"value": 1.0}, rule=AtMost(2.0), holds="ok", fails="bad", evidence="x.ipynb")
    with pytest.raises(ValueError, match="needs what it checks"):
        Spec("a", "eq. 1", "q", "1", **kw)
    with pytest.raises(ValueError, match="checks must be one of"):
        Spec("a", "eq. 1", "q", "1", checks="typo", **kw)
    with pytest.raises(ValueError, match="on_hold"):
        Spec("a", "eq. 1", "q", "1", on_hold="paper-error", checks="prose", **kw)
    lost = dict(checks="formula", edits=lambda c: [("overdot", "zk -> zk'")])
    bad = Spec("a", "eq. 1", "q", "1", **lost, **{**kw, "rule": AtMost(0.0)})
    with pytest.raises(ValueError, match="as printed in our copy"):
        bad.row()
    good = Spec(
        "a", "eq. 1", "q", "1", **lost, **{**kw, "rule": AtMost(0.0), "fails": "As printed in our copy"}
    )
    assert good.row()["kind"] == "typesetting" and "zk -> zk'" in good.row()["reason"]  # the edit is named


def test_kind_rule_flips_with_each_input():
    from qcar_sym.paper.reproduction import CHECKS, kind_of

    dot, minus = ("overdot", "zk -> zk'"), ("minus sign", "+45 -> -45")
    for checks, kind in CHECKS.items():
        assert kind_of(checks) == kind  # no edit: the kind of what is checked
        assert kind_of(checks, [dot]) == "typesetting"  # one edit found by the search
        assert kind_of(checks, [dot, dot]) == "typesetting"  # one class of lost glyph
        assert kind_of(checks, [dot, minus]) == kind  # two classes: not one lost glyph class
        assert kind_of(checks, [("rewrite", "x")]) == kind  # not an edit a text copy makes
    with pytest.raises(ValueError, match="checks must be one of"):
        kind_of("typo")


def test_kinds_follow_from_each_rows_edit_search(evaluated):
    """Every row's kind is the rule's output; removing the edits a search found turns each
    typesetting row into the kind of what it checks (and the search found them, none typed)."""
    from qcar_sym.paper.reproduction import CHECKS, kind_of

    typeset = set()
    for spec, ctx, r in evaluated:
        if r["status"] != "paper-error":
            continue
        edits = list(spec.edits(ctx)) if spec.edits else []
        assert r["kind"] == kind_of(spec.checks, edits), spec.id
        if r["kind"] == "typesetting":
            typeset.add(spec.id)
            assert kind_of(spec.checks, []) == CHECKS[spec.checks] != "typesetting"
    assert {"eq5", "eq7", "eq20", "eq21", "eq24", "sec6-names", "sec4-A-listing", "sec5-C-listing"} <= typeset
    assert {"eq20-zp", "eq21-x4", "sec3-k-listing", "sec3-C-listing", "eq33_k1", "sec3-eigvec-34"} <= typeset
    assert not {"sec4-Q-listing", "flc-rules"} & typeset  # two edit classes; a whole lost row


def test_severity_rule_and_basis_on_every_row(evaluated):
    from qcar_sym.paper.reproduction import BASES, SEVERITIES, SEVERITY_BASES, severity, severity_basis

    # the one rule, flipped by each of its inputs
    assert severity("typesetting", "major") == "cosmetic"
    assert severity("derivation", "major") == "major" and severity("derivation", "minor") == "minor"
    assert severity("claim") == "minor" and severity(None, "major") is None
    assert severity("inconsistency", "major", notation=True) == "cosmetic"
    assert severity_basis("claim") == "default" and severity_basis("claim", "minor") == "computed"
    assert severity_basis("claim", "major", notation=True) == "rule" and severity_basis(None) is None
    for spec, _, r in evaluated:
        assert r["basis"] in BASES, spec.id
        if r["status"] == "paper-error":
            assert r["severity"] in SEVERITIES, spec.id
            by_rule = r["kind"] == "typesetting" or spec.notation
            assert (r["severity"] == "cosmetic") == by_rule, spec.id
            assert r["severity_basis"] == ("rule" if by_rule else r["severity_basis"]), spec.id
            assert r["severity_basis"] in SEVERITY_BASES, spec.id
        else:
            assert r["severity"] is None and r["severity_basis"] is None, spec.id
        if r["basis"] == "reading":
            assert "read" in r["reason"].lower(), spec.id  # the reason names the reading


def test_major_rows_change_the_design_by_their_own_numbers(evaluated):
    rows = {s.id: r for s, _, r in evaluated}
    ctxs = {s.id: c for s, c, _ in evaluated}
    # eq. 29-32 as printed move the SQP optimum (Tab. 3 rows hold both optima)
    moved = max(
        abs(ctxs[f"tab3_sqp_{n}"]["paper_obj"] / ctxs[f"tab3_sqp_{n}"]["value"] - 1)
        for n in ("m1", "m2", "k1", "k2", "cs")
    )
    for rid in ("eq29", "eq32"):
        assert rows[rid]["severity"] == ("major" if moved > 1e-3 else "minor")
