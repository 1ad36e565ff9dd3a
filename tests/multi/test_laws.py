"""Reciprocal avoidance (ORCA) and formation laws against the published conditions."""

import math

import numpy as np
import pytest

from diffdrive.multi.laws import orca_halfplane, orca_solve
from diffdrive.params import ParameterError
from diffdrive.registry import make_controller


def _min_distance(p, w, tau):
    """Least |p - w t| over t in [0, tau] (closed form: the nearest point of a segment)."""
    ww = float(w @ w)
    t = 0.0 if ww == 0.0 else min(max(float(p @ w) / ww, 0.0), tau)
    return float(np.linalg.norm(p - w * t))


def _random_pair(rng):
    radius = rng.uniform(0.1, 0.3)
    p = rng.normal(size=2)
    p *= rng.uniform(radius * 1.05, 2.0) / np.linalg.norm(p)
    ua, ub = rng.uniform(-0.3, 0.3, size=(2, 2))
    return p, ua, ub, radius


def test_orca_halfplanes_are_reciprocal():
    # robot a sees b at p with relative velocity ua - ub; b sees a at -p with ub - ua: the
    # change each must make is the other's, negated (van den Berg et al. 2011, sec. 4)
    rng = np.random.default_rng(1)
    for _ in range(500):
        p, ua, ub, radius = _random_pair(rng)
        ca = np.array(orca_halfplane(*p, *(ua - ub), radius, 3.0, 0.05))
        cb = np.array(orca_halfplane(*(-p), *(ub - ua), radius, 3.0, 0.05))
        np.testing.assert_allclose(ca[:2], -cb[:2], atol=1e-12)
        np.testing.assert_allclose(ca[2:], -cb[2:], atol=1e-12)


def test_velocities_inside_both_halfplanes_do_not_collide_within_the_horizon():
    # the guarantee of ORCA: if each robot picks a velocity in its half-plane (each taking
    # half of the change), their discs stay apart for tau. Checked on the closed form of
    # the relative motion, with velocities chosen by the LP towards random preferences
    rng = np.random.default_rng(2)
    tau = 2.0
    checked = 0
    for _ in range(2000):
        p, ua, ub, radius = _random_pair(rng)
        ca = orca_halfplane(*p, *(ua - ub), radius, tau, 0.05)
        cb = orca_halfplane(*(-p), *(ub - ua), radius, tau, 0.05)
        lines_a = np.array([[ua[0] + 0.5 * ca[0], ua[1] + 0.5 * ca[1], ca[2], ca[3]]])
        lines_b = np.array([[ub[0] + 0.5 * cb[0], ub[1] + 0.5 * cb[1], cb[2], cb[3]]])
        pa, pb = rng.uniform(-0.3, 0.3, size=(2, 2))
        na = orca_solve(lines_a, 1, 0.5, *pa)
        nb = orca_solve(lines_b, 1, 0.5, *pb)
        if na[2] or nb[2]:  # no feasible velocity: no guarantee claimed
            continue
        w = np.array(na[:2]) - np.array(nb[:2])
        # b relative to a moves as p - w t
        assert _min_distance(p, w, tau) >= radius - 1e-9
        checked += 1
    assert checked > 1900


def _enumerated_optimum(lines, speed, g):
    """The nearest feasible point to ``g`` by enumeration of the optimum's candidates.

    The optimum of a 2-D convex problem with linear and disc constraints lies at ``g``, at
    ``g``'s projection onto one boundary (a line or the circle), or where two boundaries
    meet: try them all and keep the nearest feasible one.
    """

    def feasible(u):
        return u @ u <= speed**2 + 1e-12 and np.all(
            np.sum((u - lines[:, :2]) * lines[:, 2:], axis=1) >= -1e-12
        )

    cands = [g, g * min(1.0, speed / max(np.linalg.norm(g), 1e-300))]
    for q, n in zip(lines[:, :2], lines[:, 2:], strict=True):
        cands.append(g - ((g - q) @ n) * n)
        d = np.array([-n[1], n[0]])
        b, c = q @ d, q @ q - speed**2
        if b * b - c >= 0:
            cands += [q + (-b + sgn * math.sqrt(b * b - c)) * d for sgn in (-1, 1)]
    for i in range(len(lines)):
        for j in range(i + 1, len(lines)):
            a = np.array([lines[i, 2:], lines[j, 2:]])
            if abs(np.linalg.det(a)) > 1e-12:
                rhs = np.array([lines[i, :2] @ lines[i, 2:], lines[j, :2] @ lines[j, 2:]])
                cands.append(np.linalg.solve(a, rhs))
    best = [u for u in cands if feasible(u)]
    return min(best, key=lambda u: float((u - g) @ (u - g)))


def test_lp_solution_is_feasible_and_optimal_against_enumeration():
    rng = np.random.default_rng(3)
    for _ in range(300):
        m = int(rng.integers(1, 6))
        lines = np.zeros((m, 4))
        for i in range(m):  # half-planes that keep a neighbourhood of 0 feasible
            n = rng.normal(size=2)
            n /= np.linalg.norm(n)
            q = -n * rng.uniform(0.0, 0.2)
            lines[i] = (*q, *n)
        speed = rng.uniform(0.2, 1.0)
        g = rng.uniform(-1.5, 1.5, size=2)
        ux, uy, bad = orca_solve(lines, m, speed, *g)
        assert bad == 0
        u = np.array([ux, uy])
        assert np.linalg.norm(u) <= speed + 1e-9
        assert np.all(np.sum((u - lines[:, :2]) * lines[:, 2:], axis=1) >= -1e-9)
        ref = _enumerated_optimum(lines, speed, g)
        np.testing.assert_allclose(u, ref, atol=1e-9)


def test_lp_without_a_feasible_velocity_violates_the_worst_halfplane_least():
    # two opposite half-planes with a gap: u . (1, 0) >= 0.3 and u . (-1, 0) >= 0.1 can
    # not both hold; the least worst violation moves each back by 0.2, giving u_x = 0.1
    lines = np.array([[0.3, 0.0, 1.0, 0.0], [-0.1, 0.0, -1.0, 0.0]])
    ux, uy, bad = orca_solve(lines, 2, 1.0, 0.0, 0.5)
    assert bad == 1
    assert ux == pytest.approx(0.1, abs=1e-9)
    assert uy == pytest.approx(0.5, abs=1e-9)


def test_formation_config_refuses_a_slot_on_its_own_axle():
    with pytest.raises(ParameterError, match="l_d"):
        make_controller("formation", l_d=0.04, d=0.05)
    assert make_controller("formation", l_d=0.3, d=0.05).config.l_d == 0.3
    with pytest.raises(ParameterError, match="k_l"):
        make_controller("formation", k_l=0.0)


def test_team_laws_without_a_team_block_are_safe():
    from diffdrive.law import Observation

    follower = make_controller("formation")
    cmd = follower(Observation(0.0, 0.05, np.zeros(3), np.array([1.0, 0.0]), None))
    assert (cmd.v, cmd.omega) == (0.0, 0.0)
    orca = make_controller("orca", u_max=0.1, d=0.05)
    cmd = orca(Observation(0.0, 0.05, np.zeros(3), np.array([1.0, 0.0]), None))
    # alone, ORCA drives its point straight at the goal at u_max: v = u_max, omega = 0
    assert cmd.v == pytest.approx(0.1)
    assert cmd.omega == pytest.approx(0.0, abs=1e-15)
    assert math.isfinite(cmd.v)
