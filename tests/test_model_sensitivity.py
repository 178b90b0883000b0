"""Sensitivities of any model (issue 9): one generic path; the quarter car's against the
symbolic closed forms of qcar_sym.derivation.analysis and .rms; scaling laws for all."""

import numpy as np
import pytest
import sympy as sp

from qcar_sym import models
from qcar_sym.analysis import sensitivity
from qcar_sym.analysis.lti import linear_model
from qcar_sym.analysis.model_sensitivity import log_sensitivities
from qcar_sym.derivation import analysis as X
from qcar_sym.derivation import model as DM
from qcar_sym.derivation import rms as DR
from qcar_sym.models.params import QuarterCar
from qcar_sym.models.symbols import GRAVITY, parameter_symbols, sym
from qcar_sym.models.vehicle import Vehicle


def _closed_form(car):
    """The quarter car's sensitivities from the symbolic closed forms of derivation.analysis:
    d ln w_i / d ln theta of the roots of det(K - w^2 M), and the implicit derivative
    dp/d theta = -(dP/d theta)/(dP/ds) of each pole p of P = det Z(s)."""
    at = dict(zip(parameter_symbols(), car.as_tuple(), strict=True))
    theta = np.array(car.as_tuple())
    und = np.array([[float(e.subs(at)) for e in row] for row in X.natural_frequency_log_sensitivity()])
    wn, zeta = np.empty((2, 5)), np.empty((2, 5))
    for i, r in enumerate(linear_model(car).damping):
        p = r.pole
        dp = np.array([complex(e.subs({**at, DM.s: p})) for e in X.pole_sensitivity()])
        dmod = (np.conj(p) * dp).real / abs(p)
        wn[i] = theta * dmod / abs(p)
        zeta[i] = theta * -(dp.real * abs(p) - p.real * dmod) / abs(p) ** 2 / r.zeta
    return und, wn, zeta


@pytest.mark.parametrize(
    "car",
    [
        QuarterCar.paper(),
        QuarterCar(250.0, 40.0, 1200.0, 16000.0, 180000.0),
        QuarterCar(450.0, 50.0, 3000.0, 30000.0, 300000.0),
    ],
)
def test_quarter_sensitivities_are_the_generic_path_and_match_the_closed_forms(car):
    s = log_sensitivities(linear_model(car).vehicle)
    assert s.parameters == ("m1", "m2", "cs", "k1", "k2")
    und, dam = sensitivity.undamped_log_sensitivity(car), sensitivity.damped_log_sensitivity(car)
    np.testing.assert_array_equal(und, s.natural_frequencies)  # one path: the same numbers
    np.testing.assert_array_equal(dam["zeta"], s.damping_ratios)
    np.testing.assert_array_equal(dam["wn"], s.pole_moduli)
    c_und, c_wn, c_zeta = _closed_form(car)
    np.testing.assert_allclose(und, c_und, atol=1e-8)
    np.testing.assert_allclose(dam["wn"], c_wn, atol=1e-8)
    np.testing.assert_allclose(dam["zeta"], c_zeta, atol=1e-7)


def test_a_zero_parameter_has_zero_sensitivity_columns():
    car = QuarterCar.paper().replace(cs=0.0)
    und = sensitivity.undamped_log_sensitivity(car)
    np.testing.assert_array_equal(und[:, 2], 0.0)
    np.testing.assert_allclose(und, _closed_form(QuarterCar.paper())[0], atol=1e-8)  # w ignores cs


def test_quarter_model_rms_sensitivities_match_the_symbolic_gradients():
    car = QuarterCar.paper()
    s = log_sensitivities(Vehicle.default("quarter"), q=8e-4)
    subs = {**dict(zip(parameter_symbols(), car.as_tuple(), strict=True)), sym("q"): 8e-4, sym("g"): GRAVITY}
    for i, name in enumerate(DR.RMS_OUTPUTS):
        value = float(DR.rms(name).subs(subs))
        grad = [float(sp.N(gr.subs(subs))) for gr in DR.gradient(name)]
        exact = np.array(grad) * np.array(car.as_tuple()) / value
        np.testing.assert_allclose(s.rms[i], exact, atol=1e-7)


@pytest.mark.parametrize("model", models.names())
def test_scaling_laws_hold_for_every_model(model):
    m = models.get(model)
    v = Vehicle.default(model)
    if model == "quarter":
        v = v.replace(ct=300.0)  # every parameter non-zero
    s = log_sensitivities(v)
    unit = {p.name: p.unit for p in m.parameters}
    stiff = [i for i, n in enumerate(s.parameters) if unit[n] == "N/m"]
    mass = [i for i, n in enumerate(s.parameters) if unit[n] in ("kg", "kg m^2")]
    # K -> lambda K scales every w by sqrt(lambda); M -> lambda M by 1/sqrt(lambda)
    np.testing.assert_allclose(s.natural_frequencies[:, stiff].sum(axis=1), 0.5, atol=1e-6)
    np.testing.assert_allclose(
        s.natural_frequencies[:, mass].sum(axis=1), -0.5, atol=1e-6
    )  # FD near the wheel-hop near-crossing
    # damping does not enter the undamped frequencies; lengths enter only through K
    none = [i for i, n in enumerate(s.parameters) if unit[n] == "N s/m"]
    np.testing.assert_array_equal(s.natural_frequencies[:, none], 0.0)
