"""The per-wheel speed loop (section 4.1.1, Appendix A): two forms of one PI controller.

This is the inner loop under the outer controllers, not an outer controller itself: it is not
in the registry. Both forms share one compiled step,
``wheel_pi_step(params, state, reference, measured, dt) -> output``, with ``params`` from a
config's ``pack()`` and ``state`` a float array of :data:`WHEEL_PI_STATE_SIZE` zeros per wheel.

**Firmware form** (:class:`FirmwarePIConfig`). The velocity-form PI that the robot's firmware
runs every sample on encoder ticks per sample:

    e_k = r_k - m_k
    u_k = clamp(u_{k-1} + K_p (e_k - e_{k-1}) + K_i e_{k-1},  u_lo,  u_hi)

with the integral taken on the previous error (forward Euler), as on the robot. The state is
the last output itself, stored after clamping, so nothing integrates while the output sits on
a limit: a saturated output stays exactly on the limit and leaves it on the first sample at
which the increment points back inside. With encoders that tell direction the output is a
signed PWM duty in ``[-pwm_max, pwm_max]``; with single-channel encoders (which count ticks but
cannot tell direction) it is ``[0, pwm_max]`` and a negative reference is treated as zero.

**Continuous design** (:class:`ContinuousPIConfig`). Eq 4.2,

    K(s) = g (s + z) / s * (p / (s + p))^2,   p = 100 rad/s,

turned into a state-space difference equation at a fixed sample time (Tustin by default, or a
zero-order hold) with :func:`scipy.signal.cont2discrete`:

    u_k = C x_k + D e_k,   x_{k+1} = A x_k + B e_k.

When the output would pass ``u_max`` in the direction the error pushes it, the state is held
(conditional integration), so the integrator does not wind up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from .._jit import WITH_REFCOUNT
from ..params import ParameterError, check_positive

__all__ = [
    "CONTINUOUS_FORM",
    "FIRMWARE_FORM",
    "WHEEL_PI_STATE_SIZE",
    "ContinuousPIConfig",
    "FirmwarePIConfig",
    "WheelPI",
    "ticks_per_sample",
    "wheel_pi_step",
]

FIRMWARE_FORM = 0
CONTINUOUS_FORM = 1
#: Floats of state per wheel (the continuous design of eq 4.2 has three).
WHEEL_PI_STATE_SIZE = 4
_ORDER = 3  # states of K(s) = g (s + z) p^2 / (s (s + p)^2)
_METHODS = {"tustin": "bilinear", "zoh": "zoh"}


def ticks_per_sample(
    wheel_speed: ArrayLike, ticks_per_rev: float, dt: float
) -> NDArray[np.float64] | float:
    """Convert wheel speeds [rad/s] to encoder ticks per sample of ``dt`` [s].

    Examples
    --------
    >>> round(ticks_per_sample(2 * math.pi, 20, 0.1), 12)  # one rev/s, 20 ticks/rev, 100 ms
    2.0
    """
    ticks = np.asarray(wheel_speed, dtype=float) * (ticks_per_rev * dt / (2.0 * math.pi))
    return float(ticks) if ticks.ndim == 0 else ticks


@dataclass(frozen=True)
class FirmwarePIConfig:
    """Gains and output range of the firmware's velocity-form PI (ticks per sample -> PWM).

    Attributes
    ----------
    kp : float
        Proportional gain [PWM counts per tick/sample], > 0 (firmware: 50). Too high for the
        coarse 20-tick encoder and the quantisation of one tick is amplified into PWM chatter.
    ki : float
        Integral gain [PWM counts per tick/sample, per sample], > 0 (firmware: 5). Zero would
        leave a steady-state speed error; too high and the loop oscillates.
    pwm_max : float
        Largest PWM duty [counts], > 0 (8-bit PWM: 255).
    signed : bool
        True where the encoders tell direction: the output is in ``[-pwm_max, pwm_max]``.
        False for single-channel encoders: the output is in ``[0, pwm_max]`` and negative
        references are treated as zero, as on the thesis robot.
    """

    kp: float = 50.0
    ki: float = 5.0
    pwm_max: float = 255.0
    signed: bool = True

    def __post_init__(self) -> None:
        check_positive(self, "kp", "ki", "pwm_max")
        if not isinstance(self.signed, bool):
            raise ParameterError(f"signed must be true or false, got {self.signed!r}")

    def pack(self) -> NDArray[np.float64]:
        """Parameters in the order :func:`wheel_pi_step` reads them."""
        return np.array(
            [float(FIRMWARE_FORM), self.kp, self.ki, self.pwm_max, 1.0 if self.signed else 0.0]
        )


@dataclass(frozen=True)
class ContinuousPIConfig:
    """The PI with second-order filter of eq 4.2, and how it is discretised.

    Attributes
    ----------
    g : float
        Loop gain [output units per rad/s], > 0 (Table 4.1: 7.5, 5 or 9). Too high and the
        closed loop overshoots; too low and it is slow.
    z : float
        PI zero [rad/s], > 0 (Table 4.1: 1, 5 or 5.5); the integral gain is ``g z``. Far above
        the plant's slow pole the response overshoots.
    filter_pole : float
        Pole of the double low-pass filter [rad/s], > 0 (eq 4.2: 100). It must lie well below
        ``pi / sample_time`` or the discretisation warps it.
    sample_time : float
        Sample time [s], > 0, at which the difference equation runs; the step must be called
        with this ``dt``.
    method : {"tustin", "zoh"}
        Tustin (bilinear) maps the stable region onto itself and keeps the frequency response
        well below ``pi / sample_time``, but sees a step half a sample early; a zero-order hold
        is exact at the samples for inputs held constant between them.
    u_max : float
        Output limit [output units], > 0; ``inf`` (the default) means no limit. With a limit,
        the state is held while the output is saturated in the direction of the error.
    """

    g: float = 7.5
    z: float = 1.0
    filter_pole: float = 100.0
    sample_time: float = 1e-3
    method: Literal["tustin", "zoh"] = "tustin"
    u_max: float = math.inf

    def __post_init__(self) -> None:
        check_positive(self, "g", "z", "filter_pole", "sample_time")
        if not (isinstance(self.u_max, int | float) and not isinstance(self.u_max, bool)):
            raise ParameterError(f"u_max must be a number, got {self.u_max!r}")
        if not self.u_max > 0:
            raise ParameterError(f"u_max must be > 0 (or omitted for no limit), got {self.u_max}")
        if self.method not in _METHODS:
            raise ParameterError(f"method must be one of {sorted(_METHODS)}, got {self.method!r}")
        if self.filter_pole * self.sample_time >= 1.0:
            raise ParameterError(
                f"filter_pole * sample_time = {self.filter_pole * self.sample_time:g} must be "
                "below 1: sample at least ten times faster than the filter pole allows"
            )

    def transfer_function(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Numerator and denominator of ``K(s)`` (eq 4.2), highest power first."""
        p = self.filter_pole
        num = self.g * p * p * np.array([1.0, self.z])
        den = np.array([1.0, 2.0 * p, p * p, 0.0])
        return num, den

    def discretise(
        self,
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], float]:
        """Return ``(A, B, C, D)`` of the difference equation at ``sample_time``."""
        from scipy import signal

        a, b, c, d = signal.tf2ss(*self.transfer_function())
        ad, bd, cd, dd, _ = signal.cont2discrete(
            (a, b, c, d), self.sample_time, method=_METHODS[self.method]
        )
        return (
            np.asarray(ad, dtype=float),
            np.asarray(bd, dtype=float).ravel(),
            np.asarray(cd, dtype=float).ravel(),
            float(np.asarray(dd).ravel()[0]),
        )

    def pack(self) -> NDArray[np.float64]:
        """Parameters in the order :func:`wheel_pi_step` reads them."""
        a, b, c, d = self.discretise()
        head = [float(CONTINUOUS_FORM), float(_ORDER), self.u_max, self.sample_time]
        return np.concatenate([head, a.ravel(), b, c, [d]])


@njit(cache=True)
def _clamp(value: float, lo: float, hi: float) -> float:  # pragma: no cover - compiled
    if value > hi:
        return hi
    if value < lo:
        return lo
    return value


@njit(cache=True, **WITH_REFCOUNT)
def wheel_pi_step(
    params: NDArray[np.float64],
    state: NDArray[np.float64],
    reference: float,
    measured: float,
    dt: float,
) -> float:  # pragma: no cover - compiled
    """Advance one wheel's speed loop by one sample; return its output.

    Firmware form: ``reference`` and ``measured`` in ticks per sample, output in PWM counts,
    ``dt`` not used (the gains are per sample). Continuous form: speeds [rad/s], ``dt`` [s]
    must equal the configured sample time.
    """
    if params[0] == 0.0:
        kp, ki, pwm_max = params[1], params[2], params[3]
        signed = params[4] != 0.0
        lo = -pwm_max if signed else 0.0
        if not signed and reference < 0.0:
            reference = 0.0
        error = reference - measured
        out = _clamp(state[0] + kp * (error - state[1]) + ki * state[1], lo, pwm_max)
        state[0] = out
        state[1] = error
        return out
    n = int(params[1])
    u_max, ts = params[2], params[3]
    if abs(dt - ts) > 1e-9 * ts:
        raise ValueError("wheel_pi_step: dt differs from the configured sample_time")
    a0 = 4
    b0 = a0 + n * n
    c0 = b0 + n
    d_idx = c0 + n
    error = reference - measured
    raw = params[d_idx] * error
    for i in range(n):
        raw += params[c0 + i] * state[i]
    out = _clamp(raw, -u_max, u_max)
    held = (raw > u_max and error > 0.0) or (raw < -u_max and error < 0.0)
    if not held:
        new = np.empty(n)
        for i in range(n):
            acc = params[b0 + i] * error
            for j in range(n):
                acc += params[a0 + i * n + j] * state[j]
            new[i] = acc
        for i in range(n):
            state[i] = new[i]
    return out


class WheelPI:
    """One wheel's speed loop: a config, its state, ``reset()`` and ``__call__``.

    Examples
    --------
    >>> pi = WheelPI(FirmwarePIConfig())
    >>> pi(3.0, 0.0, 0.1)  # 3 ticks short: Kp * 3
    150.0
    >>> pi(3.0, 1.0, 0.1)  # u + Kp (2 - 3) + Ki * 3
    115.0
    >>> WheelPI(FirmwarePIConfig(signed=False))(-2.0, 0.0, 0.1)  # cannot drive backwards
    0.0
    """

    def __init__(self, config: FirmwarePIConfig | ContinuousPIConfig) -> None:
        self.config = config
        self.params = np.ascontiguousarray(config.pack(), dtype=np.float64)
        self.state = np.zeros(WHEEL_PI_STATE_SIZE)

    def reset(self) -> None:
        """Clear the loop's state; the configuration is kept."""
        self.state[:] = 0.0

    def __call__(self, reference: float, measured: float, dt: float) -> float:
        """Return the output for one sample (units as in :func:`wheel_pi_step`)."""
        return float(wheel_pi_step(self.params, self.state, reference, measured, dt))

    def __repr__(self) -> str:
        return f"WheelPI({self.config!r})"
