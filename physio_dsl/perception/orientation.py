"""Orientation of an IMU from its gyroscope and accelerometer, with x-io's Fusion AHRS.

``imufusion`` (the Python package of Fusion, by the maker of the x-IMU3) estimates the
sensor's orientation relative to the Earth: it integrates the gyroscope and pulls the
estimate towards gravity as seen by the accelerometer, ignoring the accelerometer while the
arm accelerates. Arrays in, arrays out; imufusion is imported on first use, as scipy is.

Also here, because they read the same orientation: the rotation between two orientations
(the angle a repetition turned through) and the limb's elevation against gravity (which way
is "up" for a lift).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import ModuleType

import numpy as np
from numpy.typing import NDArray

from .signal import CounterUnavailable

__all__ = [
    "AHRS_GAIN",
    "ACCELERATION_REJECTION_DEG",
    "Orientation",
    "estimate_orientation",
    "relative_rotation_vectors",
    "step_rotation_vectors",
    "limb_direction",
    "limb_elevation_deg",
]

Array = NDArray[np.float64]

# Fusion's own advice for most applications (its README): gain 0.5, ignore the
# accelerometer when it disagrees with the estimate by more than 10 degrees, for at most 5 s.
AHRS_GAIN = 0.5
ACCELERATION_REJECTION_DEG = 10.0
REJECTION_TIMEOUT_S = 5.0
# Fusion converges from an arbitrary start with a high gain for its first 3 seconds.
STARTUP_S = 3.0
# A sensor on a limb sits at least this far from the joint the limb turns about; a shorter
# fitted lever is noise, not a centripetal pull.
MIN_LEVER_M = 0.05
MIN_CENTRIPETAL_CORRELATION = 0.5
_G = 9.81


def _imufusion() -> ModuleType:
    """``imufusion``, or a clear error saying how to install it."""
    try:
        import imufusion
    except ImportError as exc:
        raise CounterUnavailable(
            f"range of motion needs imufusion ({exc}): pip install 'physio-dsl[perception]'"
        ) from None
    return imufusion


@dataclass(frozen=True, eq=False)
class Orientation:
    """The AHRS output for every sample of an evenly sampled series."""

    quaternion: Array
    """Sensor-to-Earth orientation, shape ``(n, 4)``, ``w, x, y, z``, unit norm."""
    gravity: Array
    """The up direction (what the accelerometer reads at rest) in sensor axes, ``(n, 3)``."""
    linear_acceleration: Array
    """The accelerometer minus gravity, in sensor axes, g, ``(n, 3)``."""


def estimate_orientation(gyro_dps: Array, accel_g: Array, rate_hz: float) -> Orientation:
    """Run Fusion's AHRS (no magnetometer) over evenly spaced samples.

    A set may start in motion, where Fusion's start-up (a high gain for three seconds, so
    the estimate jumps to the accelerometer's) would bend the first repetitions. So the AHRS
    first runs backwards in time over the first three seconds (negated angular velocity),
    which leaves it converged at the first sample, and then forwards over the whole series.

    Args:
        gyro_dps: Angular velocity, ``(n, 3)``, degrees per second, bias removed.
        accel_g: Accelerometer, ``(n, 3)``, g (+1 g up at rest).
        rate_hz: The sample rate of the even grid.
    """
    fusion = _imufusion()
    ahrs = fusion.Ahrs()
    ahrs.set_settings(
        fusion.AhrsSettings(
            sample_rate=rate_hz,
            convention=fusion.CONVENTION_NWU,
            gain=AHRS_GAIN,
            gyroscope_range=0.0,  # unknown device: never restart on a fast swing
            acceleration_rejection=ACCELERATION_REJECTION_DEG,
            magnetic_rejection=0.0,
            rejection_timeout=REJECTION_TIMEOUT_S,
        )
    )
    gyro = np.ascontiguousarray(gyro_dps, dtype=np.float64)
    accel = np.ascontiguousarray(accel_g, dtype=np.float64)
    n = gyro.shape[0]
    for i in range(min(n, int(STARTUP_S * rate_hz) + 1) - 1, -1, -1):
        ahrs.update_no_magnetometer(-gyro[i], accel[i])
    quaternion = np.empty((n, 4))
    gravity = np.empty((n, 3))
    linear = np.empty((n, 3))
    for i in range(n):
        ahrs.update_no_magnetometer(gyro[i], accel[i])
        quaternion[i] = ahrs.get_quaternion()
        gravity[i] = ahrs.get_gravity()
        linear[i] = ahrs.get_linear_acceleration()
    return Orientation(quaternion, gravity, linear)


def _conjugate(q: Array) -> Array:
    return q * np.array([1.0, -1.0, -1.0, -1.0])


def _multiply(a: Array, b: Array) -> Array:
    """Hamilton product of quaternions (rows, ``w, x, y, z``), broadcasting."""
    aw, ax, ay, az = np.moveaxis(a, -1, 0)
    bw, bx, by, bz = np.moveaxis(b, -1, 0)
    return np.stack(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ],
        axis=-1,
    )


def relative_rotation_vectors(quaternion: Array, reference: Array) -> Array:
    """The rotation from ``reference`` to each orientation, as rotation vectors in degrees.

    In the sensor's own axes (the body frame): an arm turning about a fixed axis ``a`` of the
    sensor by an angle θ gives ``θ a``, however the sensor was oriented at the reference.

    Args:
        quaternion: Orientations, ``(n, 4)``.
        reference: One orientation, ``(4,)``.
    """
    return _rotation_vectors(_multiply(_conjugate(reference)[None, :], quaternion))


def step_rotation_vectors(quaternion: Array) -> Array:
    """The rotation from each orientation to the next, as rotation vectors in degrees in the
    sensor's own axes, ``(n - 1, 3)``."""
    return _rotation_vectors(_multiply(_conjugate(quaternion[:-1]), quaternion[1:]))


def _rotation_vectors(rel: Array) -> Array:
    rel = np.where(rel[:, :1] < 0.0, -rel, rel)  # the shorter way round
    vec = rel[:, 1:]
    norm = np.linalg.norm(vec, axis=1)
    angle = 2.0 * np.arctan2(norm, rel[:, 0])
    scale = np.divide(angle, norm, out=np.full_like(norm, 2.0), where=norm > 1e-12)
    out: Array = np.degrees(vec * scale[:, None])
    return out


def limb_direction(gyro_dps: Array, linear_acceleration: Array) -> Array | None:
    """The limb's direction from the sensor towards the joint it turns about, or None.

    A sensor on a limb that swings about the shoulder (or elbow) feels a centripetal
    acceleration ``ω² r`` pointing at the joint; the least-squares fit of the linear
    acceleration on ``ω²`` gives that direction in sensor axes, whatever the strap's
    orientation. None when the limb never turned fast enough to tell, or when the fitted
    distance to the joint is under :data:`MIN_LEVER_M`.
    """
    w2 = np.sum(np.radians(gyro_dps) ** 2, axis=1)
    weight = float(np.sum(w2 * w2))
    if weight <= 1e-9:
        return None
    towards = (linear_acceleration * w2[:, None]).sum(axis=0) / weight
    norm = float(np.linalg.norm(towards))
    if norm * _G < MIN_LEVER_M:
        return None
    # The pull must stand out of the other accelerations and the noise: along the fitted
    # direction, the linear acceleration has to follow ω² clearly.
    along = linear_acceleration @ (towards / norm)
    if float(np.corrcoef(along, w2)[0, 1]) < MIN_CENTRIPETAL_CORRELATION:
        return None
    direction: Array = towards / norm
    return direction


def limb_elevation_deg(gravity: Array, direction: Array) -> Array:
    """The limb's elevation at each sample, degrees: 0 hanging down, 90 horizontal, 180 up.

    ``direction`` points from the sensor to the joint, so a hanging limb has it pointing up,
    along the accelerometer's reading at rest.
    """
    up = gravity / np.maximum(np.linalg.norm(gravity, axis=1), 1e-12)[:, None]
    out: Array = np.degrees(np.arccos(np.clip(up @ direction, -1.0, 1.0)))
    return out
