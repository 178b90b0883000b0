from qcar_sym.fmt import pct, small


def test_small_hides_round_off_only():
    assert small(2.2e-16) == "< 1e-12" and small(-3e-13) == "< 1e-12"
    assert small(2.7e-8) == "2.7e-08" and small(-1.5e-3) == "-1.5e-03"
    assert small(5e-10, tol=1e-9) == "< 1e-09"


def test_pct_never_prints_negative_zero():
    assert pct(-0.04) == "+0.0" and pct(-0.0) == "+0.0"
    assert pct(0.83) == "+0.8" and pct(-12.345) == "-12.3"
