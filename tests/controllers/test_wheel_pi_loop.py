import math

import control
import numpy as np
import pytest

from diffdrive.controllers import ParameterError
from diffdrive.controllers.wheel_pi import (
    WHEEL_PI_STATE_SIZE,
    ContinuousPIConfig,
    FirmwarePIConfig,
    WheelPI,
    ticks_per_sample,
    wheel_pi_step,
)

# first-order wheel in ticks per sample: m_{k+1} = A m_k + B u_k; DC gain B / (1 - A) = 0.05
# ticks per PWM count, so full PWM (255) gives at most 12.75 ticks per sample
A, B = 0.8, 0.01
KP, KI = 50.0, 5.0


def run_firmware(pi, references, m0=0.0):
    """Closed loop with the plant above: returns (outputs, measurements, stored outputs)."""
    m, us, ms, stored = m0, [], [], []
    for r in references:
        ms.append(m)
        u = pi(r, m, 0.1)
        us.append(u)
        stored.append(pi.state[0])
        m = A * m + B * u
    return np.array(us), np.array(ms), np.array(stored)


def test_velocity_form_recurrence():
    # u_k = u_{k-1} + Kp (e_k - e_{k-1}) + Ki e_{k-1}, from zero state
    pi = WheelPI(FirmwarePIConfig())
    assert pi(2.0, 0.0, 0.1) == 100.0  # 50 * 2
    assert pi(2.0, 1.0, 0.1) == 100.0 + 50.0 * (1.0 - 2.0) + 5.0 * 2.0
    pi.reset()
    assert not pi.state.any()
    assert pi.state.shape == (WHEEL_PI_STATE_SIZE,)


def test_reaches_a_reachable_speed_with_zero_error():
    # closed-loop poles z = 0.919, 0.381 (z^2 - 1.3 z + 0.35): settled to 1e-6 well inside 300
    # samples; integral action leaves no error and u = m (1 - A) / B = 100 for m = 5
    pi = WheelPI(FirmwarePIConfig())
    u, m, _ = run_firmware(pi, [5.0] * 300)
    assert m[-1] == pytest.approx(5.0, abs=1e-6)
    assert u[-1] == pytest.approx(100.0, abs=1e-4)


@pytest.mark.parametrize("signed", [True, False])
def test_no_integrator_growth_while_saturated(signed):
    # 20 ticks per sample is out of reach (at most 12.75): the output pins at 255 and the
    # stored output -- the velocity form's only memory of the integral -- stays exactly 255
    pi = WheelPI(FirmwarePIConfig(signed=signed))
    refs = [20.0] * 100 + [5.0] * 200
    u, m, stored = run_firmware(pi, refs)
    # the first sample saturates (Kp * 20 = 1000); as the error shrinks the Kp (e_k - e_{k-1})
    # term pulls the output briefly below the limit, then the Ki term pins it there for good
    assert u[0] == 255.0
    assert u[1] == 255.0 + KP * ((20.0 - m[1]) - 20.0) + KI * 20.0  # 227.5
    assert np.all(u[10:100] == 255.0)
    assert np.all(stored[10:100] == 255.0)
    # on the drop to 5: u = 255 + Kp (e_k - e_{k-1}) + Ki e_{k-1}, with m close to 12.75 that is
    # about 255 - 750 + 36 < 0, so the output leaves the upper limit at once
    e_prev, e_now = 20.0 - m[99], 5.0 - m[100]
    raw = 255.0 + KP * (e_now - e_prev) + KI * e_prev
    assert raw == pytest.approx(-458.75, abs=0.1)
    assert u[100] == (-255.0 if signed else 0.0)
    assert m[-1] == pytest.approx(5.0, abs=1e-3)
    # the same loop with a positional PI that integrates through the saturation stays pinned
    # at 255 long after the drop: 100 samples of ~7.25 ticks error wound up ~3600 counts
    integral, m_w, pinned = 0.0, 0.0, 0
    for k, r in enumerate(refs):
        e = r - m_w
        u_w = min(max(KP * e + integral, -255.0), 255.0)
        integral += KI * e
        if k >= 100 and u_w == 255.0:
            pinned += 1
        m_w = A * m_w + B * u_w
    assert pinned > 50


def test_signed_output_reverses_unsigned_cannot():
    # encoders that tell direction: -5 ticks is followed, u -> -100
    signed = WheelPI(FirmwarePIConfig(signed=True))
    u, m, _ = run_firmware(signed, [-5.0] * 300)
    assert m[-1] == pytest.approx(-5.0, abs=1e-6)
    assert u[-1] == pytest.approx(-100.0, abs=1e-4)
    # single-channel encoders: the reference is treated as zero and the output never < 0
    unsigned = WheelPI(FirmwarePIConfig(signed=False))
    u, m, _ = run_firmware(unsigned, [-5.0] * 50 + [3.0] * 50 + [-1.0] * 200, m0=0.0)
    assert np.all(u >= 0.0)
    assert u[:50].max() == 0.0
    assert u[60:100].max() > 0.0
    assert m[-1] == pytest.approx(0.0, abs=1e-3)


def test_ticks_per_sample():
    # 1 rev/s with 20 ticks per rev at 100 ms: 2 ticks per sample
    assert ticks_per_sample(2 * math.pi, 20, 0.1) == pytest.approx(2.0)
    np.testing.assert_allclose(ticks_per_sample([0.0, math.pi], 20, 0.1), [0.0, 1.0])


def continuous_step(cfg, n):
    pi = WheelPI(cfg)
    return np.array([pi(1.0, 0.0, cfg.sample_time) for _ in range(n)])


def test_zoh_discretisation_is_exact_at_the_samples():
    # a step is held constant between samples, so the zero-order-hold equivalent reproduces
    # the continuous step response of eq 4.2 at t = k Ts to rounding
    cfg = ContinuousPIConfig(g=7.5, z=1.0, method="zoh")
    n = 500
    t = np.arange(n) * cfg.sample_time
    _, yc = control.step_response(control.tf(*cfg.transfer_function()), t)
    np.testing.assert_allclose(continuous_step(cfg, n), yc, atol=1e-9 * np.abs(yc).max())


@pytest.mark.parametrize(("g", "z"), [(7.5, 1.0), (5.0, 5.0), (9.0, 5.5)])
def test_tustin_discretisation_matches_continuous_step_response(g, z):
    # the bilinear map sees a step as a ramp over the first sample, so it leads the continuous
    # response by about half a sample: |y_k - y(k Ts)| <= (Ts / 2) max|y'| (+ O(Ts^2))
    cfg = ContinuousPIConfig(g=g, z=z)
    n = 500
    ts = cfg.sample_time
    t = np.arange(n) * ts
    k_s = control.tf(*cfg.transfer_function())
    _, yc = control.step_response(k_s, t)
    _, dy = control.impulse_response(k_s, t)
    y = continuous_step(cfg, n)
    assert np.abs(y - yc).max() <= 1.1 * 0.5 * ts * np.abs(dy).max()
    # and the same difference equation as python-control's own Tustin sampling
    _, yd = control.step_response(control.sample_system(k_s, ts, "tustin"), t)
    np.testing.assert_allclose(y, yd, atol=1e-9 * np.abs(yd).max())
    # the integrator: a unit error makes the output climb at g z per second (filter DC gain 1)
    slope = (y[-1] - y[-101]) / (100 * ts)
    assert slope == pytest.approx(g * z, rel=1e-3)


def test_continuous_form_holds_its_state_while_saturated():
    cfg = ContinuousPIConfig(u_max=10.0)
    pi = WheelPI(cfg)
    ts = cfg.sample_time
    outs = [pi(1.0, 0.0, ts) for _ in range(3000)]  # unbounded ramp without the limit
    assert outs[-1] == 10.0
    frozen = pi.state.copy()
    pi(1.0, 0.0, ts)
    np.testing.assert_array_equal(pi.state, frozen)  # no growth while pushed into the limit
    # the error reverses: the state moves again and the output comes off the limit at once
    out = pi(-1.0, 0.0, ts)
    assert out < 10.0
    assert not np.array_equal(pi.state, frozen)


def test_continuous_form_rejects_a_wrong_dt_and_bad_config():
    cfg = ContinuousPIConfig()
    state = np.zeros(WHEEL_PI_STATE_SIZE)
    with pytest.raises(ValueError, match="sample_time"):
        wheel_pi_step(cfg.pack(), state, 1.0, 0.0, 0.01)
    with pytest.raises(ParameterError, match="filter_pole"):
        ContinuousPIConfig(sample_time=0.02)
    with pytest.raises(ParameterError, match="method"):
        ContinuousPIConfig(method="euler")
    with pytest.raises(ParameterError, match="kp"):
        FirmwarePIConfig(kp=0.0)
    with pytest.raises(ParameterError, match="signed"):
        FirmwarePIConfig(signed="yes")
