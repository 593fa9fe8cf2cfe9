"""Signal processing for repetition counting: resampling, filters, dominant axis, angle.

Arrays in, arrays out; scipy is imported on first use so that reading recordings and
interpreting exertion work without the ``perception`` extra.
"""

from __future__ import annotations

from types import ModuleType
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PhysioError

__all__ = [
    "CounterUnavailable",
    "scipy_signal",
    "resample_uniform",
    "lowpass",
    "highpass",
    "dominant_axis",
    "integrate",
    "orient_upwards",
    "rep_period_s",
]

Array = NDArray[np.float64]


class CounterUnavailable(PhysioError):
    """The repetition counter cannot run here: scipy is missing or broken."""


def scipy_signal() -> ModuleType:
    """``scipy.signal``, or a clear error saying how to install it.

    Raises:
        CounterUnavailable: scipy cannot be imported.
    """
    try:
        import scipy.signal
    except ImportError as exc:
        raise CounterUnavailable(
            f"repetition counting needs scipy ({exc}): pip install 'physio-dsl[perception]'"
        ) from None
    return scipy.signal


def resample_uniform(time_s: Array, values: Array, rate_hz: float) -> tuple[Array, Array]:
    """Resample ``values`` (rows per sample) onto an even grid at ``rate_hz``.

    The x-IMU3 stamps every sample with its own clock, so spacing jitters and packets can be
    dropped; filters and peak distances assume an even grid.
    """
    n = max(2, int(np.floor((time_s[-1] - time_s[0]) * rate_hz)) + 1)
    grid = time_s[0] + np.arange(n) / rate_hz
    cols = [np.interp(grid, time_s, values[:, j]) for j in range(values.shape[1])]
    return grid, np.stack(cols, axis=1)


def _filtfilt(sos: Any, x: Array) -> Array:
    signal = scipy_signal()
    # Default padding needs a few filter lengths of data; short recordings use what they have.
    pad = min(3 * (2 * len(sos) + 1), x.shape[0] - 1)
    if pad < 1:
        return x
    out: Array = signal.sosfiltfilt(sos, x, axis=0, padlen=pad)
    return out


def lowpass(x: Array, rate_hz: float, cutoff_hz: float, order: int) -> Array:
    """Zero-phase Butterworth low-pass along axis 0 (cut-off kept below Nyquist)."""
    cutoff = min(cutoff_hz, 0.45 * rate_hz)
    sos = scipy_signal().butter(order, cutoff, btype="low", fs=rate_hz, output="sos")
    return _filtfilt(sos, x)


def highpass(x: Array, rate_hz: float, cutoff_hz: float, order: int = 2) -> Array:
    """Zero-phase Butterworth high-pass along axis 0; ``cutoff_hz <= 0`` leaves ``x`` as is."""
    if cutoff_hz <= 0:
        return x
    sos = scipy_signal().butter(order, cutoff_hz, btype="high", fs=rate_hz, output="sos")
    return _filtfilt(sos, x)


def dominant_axis(x: Array) -> Array:
    """Unit vector of the first principal component of the rows of ``x`` (shape ``(n, 3)``).

    The sign is arbitrary; :func:`orient_upwards` fixes the sign of the projected signal.
    """
    centred = x - x.mean(axis=0)
    if not np.any(centred):
        return np.array([1.0, 0.0, 0.0])
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    axis: Array = vt[0]
    return axis / np.linalg.norm(axis)


def integrate(x: Array, rate_hz: float) -> Array:
    """Cumulative trapezoid integral of evenly spaced samples, starting at 0."""
    steps = 0.5 * (x[1:] + x[:-1]) / rate_hz
    return np.concatenate([np.zeros(1), np.cumsum(steps)])


def orient_upwards(y: Array, rate_hz: float, edge_s: float = 0.5) -> tuple[Array, float]:
    """Flip ``y`` if needed so repetitions are peaks rising from the resting level.

    A set starts and ends with the arm at rest, so the rest level is the signal at both
    ends; repetitions move away from it. Returns the oriented signal and the sign used.
    """
    k = max(1, min(int(edge_s * rate_hz), y.shape[0] // 4))
    rest = 0.5 * (float(np.median(y[:k])) + float(np.median(y[-k:])))
    up = float(np.percentile(y, 99)) - rest
    down = rest - float(np.percentile(y, 1))
    sign = 1.0 if up >= down else -1.0
    return sign * y, sign


def rep_period_s(y: Array, rate: float, min_s: float = 0.4) -> float | None:
    """The repetition period of ``y`` from its autocorrelation, or None when not periodic.

    The first autocorrelation peak after ``min_s`` that reaches 0.3 of the zero-lag value:
    a set of similar repetitions is close to periodic, whatever its tempo.
    """
    centred = y - y.mean()
    if centred.shape[0] < 4 or not np.any(centred):
        return None
    ac = scipy_signal().correlate(centred, centred, mode="full", method="fft")[
        centred.shape[0] - 1 :
    ]
    ac = ac / ac[0]
    lags, _ = scipy_signal().find_peaks(ac, height=0.3)
    lags = lags[lags >= min_s * rate]
    return float(lags[0] / rate) if lags.size else None
