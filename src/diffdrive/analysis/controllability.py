"""Controllability of the unicycle (thesis section 4.2.1, eqs 4.13-4.17).

The unicycle ``p' = h1(p) v + h2(p) omega`` with ``p = (x, y, theta)`` has input fields
``h1 = (cos theta, sin theta, 0)`` and ``h2 = (0, 0, 1)`` (eq 4.13). Their Lie bracket
(eq 4.16) ``[h1, h2] = (dh2/dp) h1 - (dh1/dp) h2`` is ``(sin theta, -cos theta, 0)``: the
sideways direction. The matrix ``[h1, h2, [h1, h2]]`` of eq 4.15 has determinant
``cos^2 theta + sin^2 theta = 1`` at every state, so rank 3 everywhere and the system is
(small-time locally) controllable.

Linearised about a rest state ``(p0, u = 0)`` the drift Jacobian ``A`` is zero and ``B`` is
the input matrix at ``p0`` (eq 4.17 at ``theta0 = 0``), so the controllability matrix
``[B, AB, A^2 B] = [B, 0, 0]`` has rank 2 < 3: the linearisation is not controllable.

Derivatives are central differences in numpy; closed forms are given alongside for checks.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "bracket_matrix",
    "bracket_rank",
    "h1",
    "h2",
    "lie_bracket",
    "lie_bracket_closed_form",
    "linear_controllability_rank",
    "linearise",
    "unicycle_rates",
]

VectorField = Callable[[NDArray[np.float64]], NDArray[np.float64]]


def h1(p: ArrayLike) -> NDArray[np.float64]:
    """Forward-speed input field ``(cos theta, sin theta, 0)`` at ``p = (x, y, theta)``."""
    q = np.asarray(p, dtype=float)
    return np.array([np.cos(q[2]), np.sin(q[2]), 0.0])


def h2(p: ArrayLike) -> NDArray[np.float64]:
    """Turn-rate input field ``(0, 0, 1)`` (independent of ``p``)."""
    del p
    return np.array([0.0, 0.0, 1.0])


def _jacobian(f: VectorField, p: NDArray[np.float64], eps: float) -> NDArray[np.float64]:
    n = p.size
    jac = np.empty((n, n))
    for i in range(n):
        step = np.zeros(n)
        step[i] = eps
        jac[:, i] = (f(p + step) - f(p - step)) / (2.0 * eps)
    return jac


def lie_bracket(
    f: VectorField, g: VectorField, p: ArrayLike, eps: float = 1e-6
) -> NDArray[np.float64]:
    """Lie bracket ``[f, g](p) = (dg/dp) f(p) - (df/dp) g(p)`` (eq 4.16), by central differences.

    Parameters
    ----------
    f, g : callable
        Vector fields ``R^n -> R^n``.
    p : array_like, shape (n,)
        State at which to evaluate.
    eps : float
        Difference step.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The bracket at ``p``.
    """
    q = np.asarray(p, dtype=float)
    return _jacobian(g, q, eps) @ f(q) - _jacobian(f, q, eps) @ g(q)


def lie_bracket_closed_form(theta: float) -> NDArray[np.float64]:
    """Closed form of ``[h1, h2]`` at heading ``theta`` [rad]: ``(sin, -cos, 0)``."""
    return np.array([np.sin(theta), -np.cos(theta), 0.0])


def bracket_matrix(p: ArrayLike) -> NDArray[np.float64]:
    """Return the 3x3 matrix ``[h1, h2, [h1, h2]]`` of eq 4.15 at ``p`` (numerical bracket)."""
    q = np.asarray(p, dtype=float)
    return np.column_stack([h1(q), h2(q), lie_bracket(h1, h2, q)])


def bracket_rank(states: ArrayLike) -> NDArray[np.int_]:
    """Rank of the eq 4.15 matrix at each state.

    Parameters
    ----------
    states : array_like, shape (..., 3)
        States ``(x [m], y [m], theta [rad])``.

    Returns
    -------
    numpy.ndarray of int, shape (...)
        Ranks (3 everywhere for the unicycle).

    Examples
    --------
    >>> bracket_rank([[0.0, 0.0, 0.0], [1.0, -2.0, 2.5]]).tolist()
    [3, 3]
    """
    q = np.asarray(states, dtype=float)
    flat = q.reshape(-1, 3)
    ranks = np.array([np.linalg.matrix_rank(bracket_matrix(s)) for s in flat], dtype=int)
    return ranks.reshape(q.shape[:-1])


def unicycle_rates(p: ArrayLike, u: ArrayLike) -> NDArray[np.float64]:
    """Unicycle rates ``h1(p) v + h2(p) omega`` (eq 4.13) for ``u = (v [m/s], omega [rad/s])``."""
    q = np.asarray(p, dtype=float)
    w = np.asarray(u, dtype=float)
    return h1(q) * w[0] + h2(q) * w[1]


def linearise(
    p0: ArrayLike, u0: ArrayLike = (0.0, 0.0), eps: float = 1e-6
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Jacobians ``A = df/dp``, ``B = df/du`` of the unicycle at ``(p0, u0)``, by differences.

    Parameters
    ----------
    p0 : array_like, shape (3,)
        Operating state.
    u0 : array_like, shape (2,)
        Operating input (default at rest, which makes ``p0`` an equilibrium).
    eps : float
        Difference step.

    Returns
    -------
    A : numpy.ndarray, shape (3, 3)
    B : numpy.ndarray, shape (3, 2)
        At ``p0 = 0``, ``u0 = 0``: ``A = 0`` and ``B = [[1, 0], [0, 0], [0, 1]]`` (eq 4.17).
    """
    p = np.asarray(p0, dtype=float)
    u = np.asarray(u0, dtype=float)
    a = _jacobian(lambda q: unicycle_rates(q, u), p, eps)
    b = np.empty((3, 2))
    for i in range(2):
        step = np.zeros(2)
        step[i] = eps
        b[:, i] = (unicycle_rates(p, u + step) - unicycle_rates(p, u - step)) / (2.0 * eps)
    return a, b


def linear_controllability_rank(p0: ArrayLike = (0.0, 0.0, 0.0), tol: float = 1e-8) -> int:
    """Rank of ``[B, AB, A^2 B]`` for the linearisation at rest at ``p0`` (2 for the unicycle).

    Examples
    --------
    >>> linear_controllability_rank()
    2
    """
    a, b = linearise(p0)
    ctrb = np.hstack([b, a @ b, a @ a @ b])
    return int(np.linalg.matrix_rank(ctrb, tol=tol))
