"""Lie-bracket rank condition (4.15) and the linearisation's rank loss (4.17)."""

import numpy as np
import pytest

from diffdrive.analysis import controllability as ct

RNG = np.random.default_rng(7)
STATES = np.column_stack(
    [RNG.uniform(-3, 3, 200), RNG.uniform(-3, 3, 200), RNG.uniform(-4 * np.pi, 4 * np.pi, 200)]
)


def test_bracket_matches_closed_form():
    # [h1, h2] = dh2/dp h1 - dh1/dp h2 = 0 - (0, 0, -sin; 0, 0, cos; 0 0 0)(0,0,1)
    #          = (sin theta, -cos theta, 0).
    for p in STATES[:50]:
        np.testing.assert_allclose(
            ct.lie_bracket(ct.h1, ct.h2, p), ct.lie_bracket_closed_form(p[2]), atol=1e-8
        )


def test_generic_bracket_of_linear_fields():
    # For f = A x, g = B x: [f, g] = B A x - A B x.
    a = np.array([[0.0, 1.0, 0.0], [-2.0, 0.3, 1.0], [0.5, 0.0, -1.0]])
    b = np.array([[1.0, 0.0, 2.0], [0.0, -1.0, 0.0], [3.0, 1.0, 0.0]])
    x = np.array([0.3, -1.2, 2.0])
    got = ct.lie_bracket(lambda q: a @ q, lambda q: b @ q, x)
    np.testing.assert_allclose(got, (b @ a - a @ b) @ x, atol=1e-7)


def test_rank_three_at_every_sampled_state():
    ranks = ct.bracket_rank(STATES)
    assert ranks.shape == (200,)
    assert np.all(ranks == 3)
    # det [h1, h2, [h1, h2]] = cos^2 + sin^2 = 1 everywhere.
    dets = [np.linalg.det(ct.bracket_matrix(p)) for p in STATES]
    np.testing.assert_allclose(dets, 1.0, atol=1e-8)


def test_without_bracket_rank_is_two():
    # The input fields alone span only 2 directions: the bracket supplies the third.
    for p in STATES[:20]:
        assert np.linalg.matrix_rank(np.column_stack([ct.h1(p), ct.h2(p)])) == 2


def test_linearisation_at_origin_is_eq_4_17():
    a, b = ct.linearise((0.0, 0.0, 0.0))
    np.testing.assert_allclose(a, np.zeros((3, 3)), atol=1e-12)
    np.testing.assert_allclose(b, [[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]], atol=1e-9)
    assert ct.linear_controllability_rank() == 2


@pytest.mark.parametrize("p0", [(1.0, -2.0, 0.7), (0.0, 0.0, np.pi / 2), (3.0, 3.0, -2.5)])
def test_linearisation_rank_two_at_any_rest_state(p0):
    # At rest A = 0, B = [[cos, 0], [sin, 0], [0, 1]]: rank [B, 0, 0] = 2 < 3.
    a, b = ct.linearise(p0)
    np.testing.assert_allclose(a, 0.0, atol=1e-12)
    np.testing.assert_allclose(b[:, 0], [np.cos(p0[2]), np.sin(p0[2]), 0.0], atol=1e-9)
    assert ct.linear_controllability_rank(p0) == 2


def test_moving_linearisation_regains_rank():
    # Linearised about forward motion (v0 = 1) the drift couples theta into y: rank 3.
    a, b = ct.linearise((0.0, 0.0, 0.0), (1.0, 0.0))
    ctrb = np.hstack([b, a @ b, a @ a @ b])
    assert np.linalg.matrix_rank(ctrb) == 3
