"""Linearised error dynamics (eqs 4.32, 4.52) against closed forms."""

import numpy as np
import pytest

from diffdrive.analysis import stability as st

RNG = np.random.default_rng(20240611)
GAINS = [tuple(x) for x in RNG.uniform(-2.0, 2.0, size=(25, 2))]


@pytest.mark.parametrize(("k_s", "k_theta"), GAINS)
def test_cartesian_eigenvalues_closed_form(k_s, k_theta):
    # Eq 4.32 is diagonal: eigenvalues -k_s and k_s - k_theta.
    eig = np.sort(st.cartesian_eigenvalues(k_s, k_theta).real)
    assert eig == pytest.approx(np.sort([-k_s, k_s - k_theta]))


@pytest.mark.parametrize(("k_s", "k_theta"), GAINS)
def test_cartesian_linearisation_of_nonlinear_errors(k_s, k_theta):
    # Differentiating d' = -k_s d cos^2 e, e' = k_s sin e cos e - k_theta e at e = 0 gives
    # diag(-k_s, k_s - k_theta): the matrix of eq 4.32.
    jac = st.cartesian_error_jacobian(k_s, k_theta, distance=0.7)
    np.testing.assert_allclose(jac, st.cartesian_matrix(k_s, k_theta), atol=1e-7)


@pytest.mark.parametrize(("k_s", "k_theta"), GAINS)
def test_posture_polynomial_factors(k_s, k_theta):
    # det(sI - A) for eq 4.52 = (s + k_s)(s^2 - (k_s - k_theta) s + k_s k_theta)
    #   = s^3 + (k_theta) s^2 + (k_s k_theta - k_s^2 + k_s k_theta) s + k_s^2 k_theta
    expected = [1.0, k_theta, 2 * k_s * k_theta - k_s**2, k_s**2 * k_theta]
    np.testing.assert_allclose(
        st.posture_characteristic_polynomial(k_s, k_theta), expected, atol=1e-10
    )
    np.testing.assert_allclose(st.posture_factored_polynomial(k_s, k_theta), expected, atol=1e-12)


@pytest.mark.parametrize(("k_s", "k_theta"), GAINS)
def test_posture_eigenvalues_are_the_factor_roots(k_s, k_theta):
    eig = st.posture_eigenvalues(k_s, k_theta)
    roots = np.concatenate([[-k_s], np.roots([1.0, -(k_s - k_theta), k_s * k_theta])])
    key = lambda z: (round(z.real, 8), round(z.imag, 8))  # noqa: E731
    np.testing.assert_allclose(sorted(eig, key=key), sorted(roots, key=key), atol=1e-8)


def test_hardware_gains_give_complex_posture_roots():
    # (k_theta - k_s)^2 = 0.01 < 4 k_s k_theta = 0.8: complex pair with real part -0.05.
    eig = st.posture_eigenvalues(0.4, 0.5)
    assert np.max(np.abs(eig.imag)) == pytest.approx(np.sqrt(0.8 - 0.01) / 2)
    assert np.max(eig.real) == pytest.approx(-0.05)


@pytest.mark.parametrize("system", ["cartesian", "posture"])
def test_stability_map_matches_analytic_condition(system):
    # Grid offset so that no point lies on the boundaries k_s = 0 or k_theta = k_s.
    ks = np.linspace(-1.013, 2.007, 31)
    kt = np.linspace(-1.021, 2.011, 29)
    m = st.stability_map(ks, kt, system)
    assert m.shape == (31, 29)
    expected = st.analytic_condition(ks[:, None], kt[None, :])
    np.testing.assert_array_equal(m, expected)
    assert m.any()
    assert not m.all()


def test_stability_map_rejects_unknown_system():
    with pytest.raises(ValueError, match="cartesian"):
        st.stability_map([0.1], [0.2], "polar")  # type: ignore[arg-type]


def test_thesis_simulation_gains():
    # Section 4.3.3: k_theta = 0.4 with k_s = 0.1, 0.3 stable; 0.5, 0.7 not.
    assert st.analytic_condition([0.1, 0.3, 0.5, 0.7], 0.4).tolist() == [True, True, False, False]
