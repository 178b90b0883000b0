import pytest
import sympy as sp

from qcar_sym.models import symbols as S


def test_table_has_every_paper_symbol_with_unit_and_latex():
    names = [r.name for r in S.TABLE]
    assert names == ["m1", "m2", "cs", "k1", "k2", "zk", "zp", "zr", "fa", "q", "R", "V", "g", "s", "t"]
    for r in S.TABLE:
        assert r.meaning and r.unit and r.latex
        # the LaTeX spells the name as base letter + subscript (m_1 for m1, z_k for zk)
        assert r.latex.replace("_", "").replace("{", "").replace("}", "") == r.name, r.name
        assert sp.latex(sp.Symbol(r.latex)).replace("{", "").replace("}", "") == r.latex.replace(
            "{", ""
        ).replace("}", "")


def test_road_symbols_are_the_ones_the_rms_derivation_uses():
    from qcar_sym.derivation import rms as DR

    assert DR.q is S.sym("q") and DR.g is S.sym("g") and S.sym("q").is_positive


def test_parameter_order_comes_from_the_table():
    assert S.PARAMETERS == ("m1", "m2", "cs", "k1", "k2")
    assert [str(x) for x in S.parameter_symbols()] == list(S.PARAMETERS)
    assert all(x.is_positive for x in S.parameter_symbols())


def test_unknown_symbol_names_the_known_ones():
    with pytest.raises(KeyError, match="known symbols: m1, m2"):
        S.info("mass")
    with pytest.raises(ValueError, match="not a signal"):
        S.signal("m1")
