"""Linearised error dynamics of the cartesian (eq 4.32) and posture (eq 4.52) laws.

Cartesian law ``v = k_s e_s``, ``omega = k_theta e_theta`` linearised about the goal
(eq 4.32)::

    d/dt [e_s, e_theta] = diag(-k_s, k_s - k_theta) [e_s, e_theta]

so the eigenvalues are ``-k_s`` and ``k_s - k_theta``: stable iff ``k_s > 0`` and
``k_theta > k_s`` (eq 4.33).

Posture law (running reference), states ``(e_s, alpha_d, alpha)``, linearised (eq 4.52)::

    A = [[-k_s, -k_theta, -k_theta],
         [   0,        0,      k_s],
         [   0, -k_theta, k_s - k_theta]]

The first column is ``(-k_s, 0, 0)``, so ``det(sI - A)`` factors as
``(s + k_s)(s^2 - (k_s - k_theta) s + k_s k_theta)``. By Routh-Hurwitz on the quadratic it is
stable iff ``k_s > 0`` and ``k_theta > k_s`` (which makes ``k_s k_theta > 0``), the
condition of eq 4.53. The thesis says the roots are then "negative real"; they are in the
left half-plane but complex whenever ``(k_theta - k_s)^2 < 4 k_s k_theta`` (for instance at
the hardware gains ``k_s = 0.4``, ``k_theta = 0.5``), so the approach oscillates.

:func:`cartesian_error_jacobian` linearises the nonlinear polar error dynamics numerically,
as an independent check of eq 4.32.
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "analytic_condition",
    "cartesian_eigenvalues",
    "cartesian_error_jacobian",
    "cartesian_error_rates",
    "cartesian_matrix",
    "posture_characteristic_polynomial",
    "posture_eigenvalues",
    "posture_factored_polynomial",
    "posture_matrix",
    "stability_map",
]

System = Literal["cartesian", "posture"]


def cartesian_matrix(k_s: float, k_theta: float) -> NDArray[np.float64]:
    """Return the closed-loop matrix of eq 4.32 for gains ``k_s``, ``k_theta`` [1/s]."""
    return np.array([[-k_s, 0.0], [0.0, k_s - k_theta]])


def cartesian_eigenvalues(k_s: float, k_theta: float) -> NDArray[np.complex128]:
    """Return the eigenvalues [1/s] of eq 4.32 (they are ``-k_s`` and ``k_s - k_theta``).

    Examples
    --------
    >>> cartesian_eigenvalues(0.4, 0.5).real.tolist()
    [-0.4, -0.09999999999999998]
    """
    return np.linalg.eigvals(cartesian_matrix(k_s, k_theta)).astype(np.complex128)


def cartesian_error_rates(state: ArrayLike, k_s: float, k_theta: float) -> NDArray[np.float64]:
    """Nonlinear closed-loop rates of the polar errors ``(d, e_theta)`` under the cartesian law.

    With ``d`` the distance to the goal and ``e_theta`` the heading error, the unicycle gives
    ``d' = -v cos(e_theta)`` and ``e_theta' = v sin(e_theta) / d - omega``; with
    ``v = k_s d cos(e_theta)`` and ``omega = k_theta e_theta`` (eqs 4.23-4.27)::

        d'       = -k_s d cos(e_theta)^2
        e_theta' =  k_s sin(e_theta) cos(e_theta) - k_theta e_theta

    Parameters
    ----------
    state : array_like, shape (..., 2)
        ``(d [m], e_theta [rad])``.
    k_s, k_theta : float
        Gains [1/s].

    Returns
    -------
    numpy.ndarray, shape (..., 2)
        ``(d' [m/s], e_theta' [rad/s])``.
    """
    x = np.asarray(state, dtype=float)
    d, e = x[..., 0], x[..., 1]
    c = np.cos(e)
    return np.stack([-k_s * d * c**2, k_s * np.sin(e) * c - k_theta * e], axis=-1)


def cartesian_error_jacobian(
    k_s: float, k_theta: float, distance: float = 1.0, eps: float = 1e-6
) -> NDArray[np.float64]:
    """Central-difference Jacobian of :func:`cartesian_error_rates` at ``e_theta = 0``.

    Parameters
    ----------
    k_s, k_theta : float
        Gains [1/s].
    distance : float
        Distance [m] at which to linearise (the rates are linear in ``d`` there).
    eps : float
        Difference step.

    Returns
    -------
    numpy.ndarray, shape (2, 2)
        Should equal :func:`cartesian_matrix` ``(k_s, k_theta)``.
    """
    x0 = np.array([distance, 0.0])
    jac = np.empty((2, 2))
    for i in range(2):
        step = np.zeros(2)
        step[i] = eps
        jac[:, i] = (
            cartesian_error_rates(x0 + step, k_s, k_theta)
            - cartesian_error_rates(x0 - step, k_s, k_theta)
        ) / (2.0 * eps)
    return jac


def posture_matrix(k_s: float, k_theta: float) -> NDArray[np.float64]:
    """Return the closed-loop matrix of eq 4.52, states ``(e_s, alpha_d, alpha)``."""
    return np.array(
        [
            [-k_s, -k_theta, -k_theta],
            [0.0, 0.0, k_s],
            [0.0, -k_theta, k_s - k_theta],
        ]
    )


def posture_eigenvalues(k_s: float, k_theta: float) -> NDArray[np.complex128]:
    """Return the eigenvalues [1/s] of eq 4.52 for gains ``k_s``, ``k_theta`` [1/s]."""
    return np.linalg.eigvals(posture_matrix(k_s, k_theta)).astype(np.complex128)


def posture_characteristic_polynomial(k_s: float, k_theta: float) -> NDArray[np.float64]:
    """Coefficients (highest power first) of ``det(sI - A)`` for the matrix of eq 4.52."""
    return np.real(np.poly(posture_matrix(k_s, k_theta)))


def posture_factored_polynomial(k_s: float, k_theta: float) -> NDArray[np.float64]:
    """Coefficients of ``(s + k_s)(s^2 - (k_s - k_theta) s + k_s k_theta)``, expanded."""
    return np.asarray(np.polymul([1.0, k_s], [1.0, -(k_s - k_theta), k_s * k_theta]), dtype=float)


def analytic_condition(k_s: ArrayLike, k_theta: ArrayLike) -> NDArray[np.bool_]:
    """Return the closed-form stability condition ``k_s > 0 and k_theta > k_s`` (4.33, 4.53).

    Examples
    --------
    >>> analytic_condition([0.1, 0.5], [0.4, 0.4]).tolist()
    [True, False]
    """
    ks = np.asarray(k_s, dtype=float)
    kt = np.asarray(k_theta, dtype=float)
    return np.asarray((ks > 0.0) & (kt > ks))


def stability_map(
    k_s_values: ArrayLike, k_theta_values: ArrayLike, system: System = "cartesian"
) -> NDArray[np.bool_]:
    """Analytic stability of the linearised error dynamics over a gain grid.

    Parameters
    ----------
    k_s_values : array_like, shape (n,)
        Distance gains [1/s].
    k_theta_values : array_like, shape (m,)
        Heading gains [1/s].
    system : {"cartesian", "posture"}
        Which linearisation: eq 4.32 or eq 4.52.

    Returns
    -------
    numpy.ndarray of bool, shape (n, m)
        ``out[i, j]`` is True when every eigenvalue at ``(k_s_values[i], k_theta_values[j])``
        has a negative real part (``indexing="ij"``).
    """
    eig = {"cartesian": cartesian_eigenvalues, "posture": posture_eigenvalues}.get(system)
    if eig is None:
        raise ValueError(f"system must be 'cartesian' or 'posture', got {system!r}")
    ks = np.atleast_1d(np.asarray(k_s_values, dtype=float))
    kt = np.atleast_1d(np.asarray(k_theta_values, dtype=float))
    out = np.zeros((ks.size, kt.size), dtype=bool)
    for i, a in enumerate(ks):
        for j, b in enumerate(kt):
            out[i, j] = bool(np.max(eig(float(a), float(b)).real) < 0.0)
    return out
