"""Issue 3: modes, poles three ways, damping, stability, controllability, sensitivity."""

import control
import numpy as np
import pytest
import scipy.linalg as sla
import sympy as sp
from conftest import cars
from hypothesis import assume, given

from qcar_sym import QuarterCar
from qcar_sym.analysis import controllability, frequency, sensitivity, stability
from qcar_sym.analysis.lti import linear_model
from qcar_sym.derivation import analysis as X
from qcar_sym.models.symbols import parameter_symbols, sym
from qcar_sym.paper import printed as paper
from qcar_sym.paper import routes


def _match(a, b):
    """Max relative distance from each pole of a to the nearest of b, and back (by hand)."""
    a, b = np.asarray(a), np.asarray(b)
    d = np.abs(a[:, None] - b[None, :]) / np.abs(b)[None, :]
    return max(d.min(axis=1).max(), d.min(axis=0).max())


def test_pole_set_distance_is_order_free():
    a = np.array([-1 + 2j, -1 - 2j, -3 + 0j])
    assert routes.pole_set_distance(a, a[::-1]) == 0.0
    assert routes.pole_set_distance(a, a * (1 + 1e-6)) == pytest.approx(1e-6 / (1 + 1e-6))


def _pencil_condition(A, B):
    """Largest relative condition number of the eigenvalues of the pencil (A, B)."""
    w, vl, vr = sla.eig(A, B, left=True, right=True)
    na, nb = np.linalg.norm(A, 2), np.linalg.norm(B, 2)
    return max(
        (na + abs(lam) * nb)
        * np.linalg.norm(vr[:, i])
        * np.linalg.norm(vl[:, i])
        / (abs(lam) * abs(vl[:, i].conj() @ B @ vr[:, i]))
        for i, lam in enumerate(w)
    )


def _root_condition(f, roots):
    """Largest relative condition number of the roots of polynomial f (Wilkinson)."""
    n, df = len(f) - 1, np.polyder(f)
    return max(
        np.sum(np.abs(f) * np.abs(r) ** np.arange(n, -1, -1)) / (abs(r) * abs(np.polyval(df, r)))
        for r in roots
    )


@given(cars())
def test_three_pole_methods_agree(car):
    # each route within 1e-9 or, for ill-conditioned cars, within its own error bound
    # (unit round-off times the condition number of the problem it solves, x10 / x1000
    # for the rounding of the pencil entries / of the polynomial coefficients)
    ref = np.linalg.eigvals(routes.state_space(car)[0])
    eps = np.finfo(float).eps
    conv = routes.poles_by_convolution(car)
    tol_poly = max(1e-9, 1e3 * eps * _root_condition(conv["f"], ref))
    g = routes.poles_by_generalised_eig(car)
    tol_pencil = max(1e-9, 10 * eps * _pencil_condition(g["A"], g["B"]))
    # a car so ill-conditioned that its bound says little is not a test of the routes
    assume(max(tol_poly, tol_pencil) <= 1e-6)
    assert _match(conv["poles"], ref) < tol_poly
    assert _match(routes.poles_by_residue(car)["poles"], ref) < tol_poly
    assert _match(g["poles"], ref) < tol_pencil


def test_convolution_route_is_det_z_by_hand():
    got = routes.poles_by_convolution(QuarterCar.paper())
    np.testing.assert_allclose(got["C"], [6600, 372800, 44657000, 348800000, 1881000000])
    np.testing.assert_allclose(got["e"], [1600**2, 2 * 1600 * 9000, 9000**2])
    np.testing.assert_allclose(got["f"], [6600, 372800, 42097000, 3.2e8, 1.8e9])


@given(cars())
def test_modes_agree_with_a_direct_eigensolve(car):
    M, _, K, *_ = linear_model(car).matrices
    w2, v = np.linalg.eig(np.linalg.solve(M, K))
    order = np.argsort(w2)
    lm = linear_model(car)
    w, u = lm.natural_frequencies, lm.mode_shapes
    np.testing.assert_allclose(w, np.sqrt(w2[order].real), rtol=1e-9)
    np.testing.assert_allclose(u.T @ M @ u, np.eye(2), atol=1e-9)
    for i in range(2):
        vi = v[:, order[i]].real
        cos = abs(vi @ u[:, i]) / np.linalg.norm(vi) / np.linalg.norm(u[:, i])
        assert cos == pytest.approx(1.0, abs=1e-9)
        assert u[np.argmax(np.abs(u[:, i])), i] > 0  # sign convention
    at = dict(zip(parameter_symbols(), car.as_tuple(), strict=True))
    closed = [float(e.subs(at)) for e in X.natural_frequencies_squared()]  # the closed form
    np.testing.assert_allclose(np.sqrt(closed), w, rtol=1e-9)


def test_generalised_eigenvectors_satisfy_the_quadratic_eigenproblem():
    car = QuarterCar.paper()
    M, C, K, *_ = linear_model(car).matrices
    g = routes.poles_by_generalised_eig(car)
    for lam, v in zip(g["poles"], g["vectors"].T, strict=True):
        q = v[:2]
        assert np.linalg.norm((M * lam**2 + C * lam + K) @ q) < 1e-9 * np.linalg.norm(K) * np.linalg.norm(q)
        np.testing.assert_allclose(v[2:], lam * q, rtol=1e-9)


def test_paper_residue_printout_is_the_flattened_numerator():
    r = routes.poles_by_residue(QuarterCar.paper())
    # direct term by hand: long division of 0.005 s^5 - 0.0303 s^4 + ... by the monic den
    k1 = -0.0303030303 - 0.005 * 56.4848485
    np.testing.assert_allclose(r["paper_k"], [0.005, k1], rtol=1e-8)
    np.testing.assert_allclose(r["paper_r"][[2, 3]], [-7.1146 - 15.0873j, -7.1146 + 15.0873j], atol=1e-4)
    # per-output residues reconstruct zk/fa: sum r/(s-p) at s = 2j
    s0 = 2j
    num, den = linear_model(QuarterCar.paper()).transfer_function("zk/fa")
    h = np.polyval(num, s0) / np.polyval(den, s0)
    assert abs(np.sum(r["r_zk"] / (s0 - r["poles"])) - h) < 1e-12


@given(cars())
def test_lyapunov_p_is_positive_definite_for_damped_cars(car):
    for Q in (np.eye(4), np.diag([1e4, 1e4, 1.0, 1.0])):
        res = stability.lyapunov(car, Q)
        A, _ = routes.state_space(car)
        P = res["P"]
        assert np.abs(A.T @ P + P @ A + Q).max() <= 1e-6 * np.abs(Q).max() * max(1.0, np.abs(P).max())
        assert res["positive_definite"]
        # independent: V = x^T P x decreases along trajectories, dV/dt = -x^T Q x
        x = np.array([0.01, -0.02, 0.3, 0.1])
        assert x @ (A.T @ P + P @ A) @ x < 0


def test_lyapunov_rejects_bad_q():
    with pytest.raises(ValueError, match="positive definite"):
        stability.lyapunov(QuarterCar.paper(), -np.eye(4))


def test_paper_lyapunov_c_is_a_plus_a_transpose_and_indefinite():
    chk = routes.paper_lyapunov_check(QuarterCar.paper())
    A, _ = routes.state_space(QuarterCar.paper())
    assert chk["det"] == pytest.approx(7.0942e10, rel=1e-4)  # the printed "ans"
    assert chk["eigenvalues"].min() < 0 < chk["eigenvalues"].max()
    np.testing.assert_allclose(chk["C"][0, 2], 1 - 9000 / 200)


def test_paper_state_feedback_poles():
    p = stability.closed_loop_poles(QuarterCar.paper(), routes.paper_k())
    A, B = routes.state_space(QuarterCar.paper())
    ref = control.ss(A - B[:, [0]] @ routes.paper_k(), B[:, [0]], np.eye(4), 0).poles()
    assert _match(p, ref) < 1e-10
    np.testing.assert_allclose(sorted(p.real), [-24.3567, -24.3567, -3.8842, -3.8842], atol=1e-4)


def test_routh_hurwitz_minors_by_hand():
    m1, m2, cs, k1, k2 = (sym(n) for n in ("m1", "m2", "cs", "k1", "k2"))
    H = X.hurwitz_determinants()
    # by hand: H2 = a3 a2 - a4 a1 = cs (k2 m1^2 + (m1+m2)^2 k1); H3 = a1 H2 - a3^2 a0
    assert sp.expand(H[1] - cs * (k2 * m1**2 + (m1 + m2) ** 2 * k1)) == 0
    assert sp.expand(H[2] - cs**2 * k2**2 * m1**2) == 0
    # SymPy proof: with positive symbols every condition is positive
    for name, cond in X.stability_proof().items():
        assert cond.is_positive, name


@given(cars())
def test_routh_hurwitz_matches_numeric_poles(car):
    for c in (car, car.replace(cs=0.0)):
        rh = stability.routh_hurwitz(c)["asymptotically_stable"]
        p = np.linalg.eigvals(routes.state_space(c)[0])
        assert rh == bool(np.all(p.real < -1e-9 * np.abs(p).max()))


@given(cars())
def test_controllability_and_observability(car):
    A, B = routes.state_space(car)
    res = controllability.physical(car, "fa", "zk")
    np.testing.assert_allclose(res["Qc"], control.ctrb(A, B[:, [0]]), rtol=1e-12)
    np.testing.assert_allclose(res["Qo"], control.obsv(A, np.eye(4)[:1]), rtol=1e-12)
    assert res["rank_Qc"] == 4 and res["rank_Qo"] == 4
    # independent: the symbolic determinants of the derivation at this car
    at = {sym(n): v for n, v in car.as_dict().items()}
    np.testing.assert_allclose(res["det_Qc"], float(X.ctrb_det("fa").subs(at)), rtol=1e-6)
    np.testing.assert_allclose(res["det_Qo"], float(X.obsv_det("zk").subs(at)), rtol=1e-6)


def test_rank_lost_only_on_the_boundary():
    m1, m2, cs, k1, k2 = (sym(n) for n in ("m1", "m2", "cs", "k1", "k2"))
    assert sp.simplify(X.ctrb_det("fa") + k2**2 / (m1**2 * m2**4)) == 0
    assert sp.simplify(X.obsv_det("zk") + (cs**2 * k2 + k1**2 * m2) / (m1**2 * m2)) == 0
    assert sp.simplify(X.ctrb_det("fa").subs(k2, 0)) == 0


def test_matlab_ssdata_reproduces_the_printout_entries_by_hand():
    num, den = paper.SEC6_MATLAB_TF["num"], paper.SEC6_MATLAB_TF["den"]
    A, B, C, _ = routes.matlab_ssdata(num, den)
    a = np.array(den[1:]) / den[0]
    np.testing.assert_allclose(A[0], [-a[0], -a[1] / 64, -a[2] / (64 * 32), -a[3] / (64 * 32 * 16)])
    np.testing.assert_allclose(np.diag(A, -1), [64, 32, 16])
    np.testing.assert_allclose(B.ravel(), [512, 0, 0, 0])
    np.testing.assert_allclose(C.ravel()[2:], [416.1488, 0.0163], rtol=3e-3)
    # invariant: same transfer function as the unscaled companion form
    sys = control.ss(A, B, C, 0)
    s0 = 3j
    h = np.polyval(num, s0) / np.polyval(den, s0)
    assert abs(sys(s0) - h) < 1e-9 * abs(h)


@given(cars())
def test_sensitivities_match_finite_differences(car):
    from qcar_sym.models.symbols import PARAMETERS

    und = sensitivity.undamped_log_sensitivity(car)
    dam = sensitivity.damped_log_sensitivity(car)
    rows0 = linear_model(car).damping
    # overdamped mode: zeta of a real pair is not differentiable the same way (discard the example)
    assume(not any(abs(r.pole.imag) < 1e-6 * r.wn for r in rows0))
    h = 1e-4  # central differences: truncation ~h^2, round-off ~1e-13/h
    for j, name in enumerate(PARAMETERS):
        up = car.replace(**{name: getattr(car, name) * (1 + h)})
        dn = car.replace(**{name: getattr(car, name) * (1 - h)})
        fd_w = (
            np.log(linear_model(up).natural_frequencies) - np.log(linear_model(dn).natural_frequencies)
        ) / (2 * h)
        np.testing.assert_allclose(und[:, j], fd_w, atol=1e-6)
        ru, rd = linear_model(up).damping, linear_model(dn).damping
        fd_wn = [(np.log(ru[i].wn) - np.log(rd[i].wn)) / (2 * h) for i in range(2)]
        fd_z = [(np.log(ru[i].zeta) - np.log(rd[i].zeta)) / (2 * h) for i in range(2)]
        # central differences carry an O(h^2) truncation error scaled by the curvature,
        # which grows near close modes: a relative tolerance on top of the absolute one
        np.testing.assert_allclose(dam["wn"][:, j], fd_wn, rtol=1e-4, atol=1e-5)
        np.testing.assert_allclose(dam["zeta"][:, j], fd_z, rtol=1e-4, atol=1e-5)


def test_resonance_peaks_match_a_fine_grid():
    car = QuarterCar.paper()
    for key in frequency.ROAD_RESPONSES:
        w = np.geomspace(0.1, 200, 200_000)
        mag, _ = frequency.frequency_response(car, key, w)
        for wp, hp in frequency.resonance_peaks(car, key):
            near = np.abs(np.log(w / wp)) < 0.05
            assert hp >= mag[near].max() * (1 - 1e-12)
            assert w[near][np.argmax(mag[near])] == pytest.approx(wp, rel=1e-3)


def test_frequency_response_rejects_negative_frequency():
    with pytest.raises(ValueError, match="w must be"):
        frequency.frequency_response(QuarterCar.paper(), "zk/zr", [-1.0])


def test_damping_table_routes():
    t = routes.damping_table(QuarterCar.paper())
    assert t[0]["paper"]["zeta"] == pytest.approx(0.592, abs=5e-4)  # eq. 10-11
    assert t[0]["paper"]["wd"] == pytest.approx(5.28792, abs=5e-5)
    assert t[0]["sdof"]["zeta"] == pytest.approx(1600 / (2 * np.sqrt(9000 * 200)))
    assert t[1]["sdof"]["wn"] == pytest.approx(np.sqrt(200000 / 33))
    # exact: zeta = -Re p/|p| of the eigenvalues of A
    p = np.linalg.eigvals(routes.state_space(QuarterCar.paper())[0])
    p = p[p.imag > 0][np.argsort(np.abs(p[p.imag > 0]))]
    np.testing.assert_allclose([t[i]["exact"]["zeta"] for i in range(2)], -p.real / np.abs(p))


def test_overdamped_mode_is_reported_as_a_real_pair():
    rows = linear_model(QuarterCar.paper().replace(cs=30000.0)).damping
    assert rows[0].wd == 0.0 and rows[0].zeta > 1
    p = np.linalg.eigvals(routes.state_space(QuarterCar.paper().replace(cs=30000.0))[0])
    real = np.sort(p.real[np.abs(p.imag) < 1e-9])[::-1]  # the two real poles
    assert len(real) == 2
    assert rows[0].wn ** 2 == pytest.approx(real[0] * real[1], rel=1e-9)
    assert rows[0].zeta == pytest.approx(-(real[0] + real[1]) / (2 * rows[0].wn), rel=1e-9)


def test_generalised_eig_matches_scipy_direct():
    car = QuarterCar.paper()
    g = routes.poles_by_generalised_eig(car)
    w = sla.eigvals(g["A"], g["B"])
    assert _match(g["poles"], w) < 1e-12


@given(cars())
def test_ss2tf_and_residue_agree_with_scipy_signal(car):
    import scipy.signal as sig

    A, B = routes.state_space(car)
    C = np.eye(4)[:2]
    num, den = routes.ss2tf(A, B[:, 0], C)
    num_s, den_s = sig.ss2tf(A, B[:, [0]], C, np.zeros((2, 1)))
    np.testing.assert_allclose(den, den_s, rtol=1e-13)
    np.testing.assert_allclose(num, num_s, rtol=0, atol=1e-9 * np.abs(num_s).max())
    for b in (num_s[0], num_s[1], np.trim_zeros(num_s.flatten(order="F"), "f")):
        r, p, k = routes.residue(b, den_s)
        r_s, p_s, k_s = sig.residue(b, den_s)
        assert len(p) == len(p_s) and len(r) == len(r_s)
        np.testing.assert_allclose(k, k_s, rtol=1e-12, atol=1e-12 * max(1.0, np.abs(k_s).max(initial=0)))
        for ri, pi in zip(r, p, strict=True):
            j = np.argmin(np.abs(p_s - pi))
            assert abs(pi - p_s[j]) <= 1e-9 * abs(pi)
            assert abs(ri - r_s[j]) <= 1e-7 * np.abs(r_s).max()


@pytest.mark.parametrize("roots", [[-1.0, -1.0, -3.0], [-2.0, -2.0, -2.0, -5.0]], ids=["double", "triple"])
def test_residue_hands_repeated_poles_to_scipy(roots):
    import scipy.signal as sig

    b, a = [1.0, 2.0], np.poly(roots)
    for x, y in zip(routes.residue(b, a), sig.residue(b, a), strict=True):
        np.testing.assert_allclose(x, y)
