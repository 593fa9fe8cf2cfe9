"""Synthetic exercise sets with known repetition counts and ranges, written as x-IMU3 logs.

Each set is a limb moving as the exercise's kind of movement: a **turn** about the
exercise's anatomical axis (the lifts and the rotations), a **circle** (the pendulum: the
hanging arm traces a cone, one revolution a repetition) or a **row** (the forearm flexes
about the elbow while the elbow is pulled back). A set is a rest, then full repetitions
(raise, hold, lower, pause) with varying tempo, amplitude and fatigue, partial repetitions
mixed in, wobble about a second axis, tremor, white noise, a gyroscope bias that drifts as a
random walk, timestamp jitter and dropped samples. Both IMUs see the same motion, each
strapped on at a random orientation and at its own distance from the joint. The motion is
physically consistent: the gyroscope reads the angular velocity of the limb's orientation in
the sensor's axes and the accelerometer reads gravity plus the sensor's own acceleration
(the centripetal pull of a swinging limb included), so an AHRS sees what it would on a limb.
The truth is kept: each full repetition's peak time, span and range of motion.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from .imu import write_inertial_csv

__all__ = [
    "EXERCISE_AXES",
    "EXERCISE_KINDS",
    "SyntheticSet",
    "SyntheticRecording",
    "random_set",
    "synthesize",
    "write_logged_folder",
]

Array = NDArray[np.float64]


@dataclass(frozen=True)
class _Movement:
    """How one exercise moves (see the module doc)."""

    kind: str
    """``turn``, ``circle`` or ``row``."""
    axis: tuple[float, float, float]
    """The rotation axis in a world frame (x forward, y left, z up): abduction lifts the arm
    sideways (about the forward axis), flexion forwards (about the left-right axis), the
    rotations turn the forearm about the vertical humerus, the rows flex the elbow about the
    left-right axis; the pendulum's circles have no single axis (the cone's tilt axis turns
    about the vertical), listed with the vertical."""
    amplitude_deg: tuple[float, float]
    """Range of motion of a full repetition, lowest and highest (for the pendulum: the
    circle's diameter)."""


_MOVEMENTS: dict[str, _Movement] = {
    "abduction": _Movement("turn", (1.0, 0.0, 0.0), (60.0, 150.0)),
    "flexion": _Movement("turn", (0.0, 1.0, 0.0), (60.0, 160.0)),
    "rotation": _Movement("turn", (0.0, 0.0, 1.0), (30.0, 80.0)),
    "internal_rotation": _Movement("turn", (0.0, 0.0, -1.0), (30.0, 80.0)),
    "pendulum": _Movement("circle", (0.0, 0.0, 1.0), (20.0, 50.0)),
    "trap_row": _Movement("row", (0.0, 1.0, 0.0), (40.0, 90.0)),
    "bent_over_row": _Movement("row", (0.0, 1.0, 0.0), (40.0, 90.0)),
}
EXERCISE_AXES: dict[str, tuple[float, float, float]] = {
    exercise: movement.axis for exercise, movement in _MOVEMENTS.items()
}
EXERCISE_KINDS: dict[str, str] = {
    exercise: movement.kind for exercise, movement in _MOVEMENTS.items()
}
# Where each IMU sits at rest, from the joint its limb turns about (metres, world frame):
# the lifts and the pendulum swing the straight arm from the shoulder; the rotations turn
# the bent forearm (pointing forwards) about the humerus; the rows flex the hanging forearm
# about the elbow. The upper-arm IMU sits on the humerus, a few centimetres off its axis
# for the rotations.
_LEVER_M: dict[str, dict[str, tuple[float, float, float]]] = {
    "turn_lift": {"upper_arm": (0.0, 0.0, -0.15), "wrist": (0.0, 0.0, -0.55)},
    "turn_rotation": {"upper_arm": (0.04, 0.0, 0.0), "wrist": (0.26, 0.0, 0.0)},
    "circle": {"upper_arm": (0.0, 0.0, -0.15), "wrist": (0.0, 0.0, -0.55)},
    "row": {"upper_arm": (0.0, 0.0, 0.12), "wrist": (0.0, 0.0, -0.26)},
}
_G = 9.81
_RATES_HZ = (50.0, 100.0, 200.0, 400.0)
_DEVICE_FOLDERS = {"upper_arm": "Upper Arm {serial} (USB)", "wrist": "Wrist {serial} (USB)"}


@dataclass(frozen=True)
class SyntheticSet:
    """The settings of one synthetic exercise set (all drawn by :func:`random_set`)."""

    exercise: str
    """Exercise id: ``abduction``, ``flexion`` or ``rotation``."""
    reps: int
    """Full repetitions performed: the true count."""
    seed: int
    """Seed of the noise, the strap orientations and the per-repetition variation."""
    rate_hz: float = 100.0
    """Sample rate of both IMUs."""
    amplitude_deg: float = 90.0
    """Range of motion of a full repetition, in degrees."""
    rep_s: float = 3.0
    """Time to raise and lower the arm once (without the hold), in seconds."""
    hold_s: float = 0.5
    """Time held at the top of each repetition, in seconds."""
    pause_s: float = 1.0
    """Mean rest between repetitions, in seconds."""
    long_pause_s: float = 0.0
    """An extra rest in the middle of the set (0: none), in seconds."""
    fatigue: float = 0.0
    """Fraction of the range of motion lost by the last repetition (0.3: the last is 70%)."""
    partial_reps: int = 0
    """Partial repetitions (10-35% of the range of motion) mixed in; not counted."""
    return_gap: float = 0.0
    """Largest fraction of the range of motion the arm may stay raised between repetitions."""
    wobble: float = 0.1
    """Motion about a second axis, as a fraction of the main one."""
    noise_dps: float = 1.0
    """Standard deviation of the gyroscope's white noise, degrees per second."""
    tremor_dps: float = 0.0
    """Amplitude of a 4-8 Hz tremor, degrees per second."""
    bias_dps: float = 0.5
    """Largest constant gyroscope bias per axis, degrees per second."""
    drift_dps: float = 0.05
    """Random-walk intensity of the gyroscope bias, degrees per second per root second."""
    accel_noise_g: float = 0.01
    """Standard deviation of the accelerometer's white noise, g."""
    dropped: float = 0.0
    """Fraction of samples lost in transmission (their rows are missing)."""
    edge_rest: bool = True
    """False: no rest before the first and after the last repetition, so the recording starts
    and ends in motion (as a set cropped to its repetitions, like the SPAR recordings)."""


@dataclass(frozen=True)
class SyntheticRecording:
    """A synthetic set: its settings, the true repetition times and each IMU's samples."""

    spec: SyntheticSet
    rep_times_s: list[float]
    """When each full repetition peaked (the middle of its hold), seconds from the start."""
    partial_times_s: list[float]
    """When each partial repetition peaked."""
    series: dict[str, tuple[Array, Array, Array]] = field(default_factory=dict)
    """Placement -> (time in s, gyroscope deg/s (n, 3), accelerometer g (n, 3))."""
    rep_spans_s: list[tuple[float, float]] = field(default_factory=list)
    """When each full repetition started rising and finished lowering, seconds."""
    rep_range_deg: list[float] = field(default_factory=list)
    """Each full repetition's range of motion, degrees: the spread of the main angle over
    its span (for the pendulum, the circle's diameter)."""
    rep_peak_speed_dps: list[float] = field(default_factory=list)
    """Each full repetition's largest angular speed about the main axis, degrees/s (for the
    pendulum, the swing's, about the axis the circle is seen along)."""


def random_set(rng: np.random.Generator, exercise: str | None = None) -> SyntheticSet:
    """Draw the settings of one plausible exercise set (including awkward ones)."""
    ex = exercise or str(rng.choice(list(EXERCISE_AXES)))
    lo, hi = _MOVEMENTS[ex].amplitude_deg
    reps = 0 if rng.random() < 0.05 else int(rng.integers(1, 13))
    spec = SyntheticSet(
        exercise=ex,
        reps=reps,
        seed=int(rng.integers(0, 2**31 - 1)),
        rate_hz=float(rng.choice(_RATES_HZ, p=[0.35, 0.35, 0.15, 0.15])),
        amplitude_deg=float(rng.uniform(lo, hi)),
        rep_s=float(rng.uniform(1.2, 6.0)),
        hold_s=float(rng.uniform(0.0, 1.5)),
        pause_s=float(rng.uniform(0.0, 3.0)),
        long_pause_s=float(rng.uniform(3.0, 10.0)) if rng.random() < 0.2 else 0.0,
        fatigue=float(rng.uniform(0.0, 0.3)),
        partial_reps=int(rng.choice([0, 0, 1, 2])) if reps >= 1 else 0,
        return_gap=float(rng.uniform(0.0, 0.2)),
        wobble=float(rng.uniform(0.0, 0.3)),
        noise_dps=float(rng.uniform(0.2, 4.0)),
        tremor_dps=float(rng.uniform(0.0, 6.0)) if rng.random() < 0.3 else 0.0,
        bias_dps=float(rng.uniform(0.0, 2.0)),
        drift_dps=float(rng.uniform(0.0, 0.2)),
        accel_noise_g=float(rng.uniform(0.002, 0.03)),
        dropped=float(rng.uniform(0.0, 0.02)) if rng.random() < 0.3 else 0.0,
    )
    if EXERCISE_KINDS[ex] == "circle":
        # Circles follow one another without a hold, a pause or a partial circle.
        spec = replace(spec, hold_s=0.0, pause_s=0.0, long_pause_s=0.0, partial_reps=0)
    return spec


def _ease(start: float, end: float, n: int) -> Array:
    """A smooth (half-cosine) move from ``start`` to ``end`` over ``n`` samples."""
    phase = 0.5 - 0.5 * np.cos(np.linspace(0.0, math.pi, n, endpoint=False))
    return start + (end - start) * phase


def _trajectory(
    spec: SyntheticSet, rng: np.random.Generator
) -> tuple[Array, list[float], list[float], list[tuple[float, float]]]:
    """The main rotation angle over time (degrees), the peak times of full/partial reps and
    the start and end of each full repetition."""
    rate = spec.rate_hz
    kinds = ["full"] * spec.reps
    for _ in range(spec.partial_reps):
        kinds.insert(int(rng.integers(0, len(kinds) + 1)), "partial")
    pause_after = int(rng.integers(0, len(kinds))) if kinds and spec.long_pause_s else -1
    lead = rng.uniform(1.0, 3.0)  # drawn either way, so the rest of the set stays the same
    pieces = [np.zeros(int(lead * rate) if spec.edge_rest or not kinds else 0)]
    full_times: list[float] = []
    spans: list[tuple[float, float]] = []
    partial_times: list[float] = []
    done = 0
    level = 0.0
    for i, kind in enumerate(kinds):
        tempo = spec.rep_s * rng.uniform(0.85, 1.15)
        share = rng.uniform(0.4, 0.6)
        n_up = max(2, int(tempo * share * rate))
        n_down = max(2, int(tempo * (1 - share) * rate))
        if kind == "full":
            progress = done / max(1, spec.reps - 1)
            amp = spec.amplitude_deg * (1 - spec.fatigue * progress) * rng.uniform(0.92, 1.08)
            n_hold = int(spec.hold_s * rng.uniform(0.7, 1.3) * rate)
            done += 1
        else:
            amp = level + spec.amplitude_deg * rng.uniform(0.10, 0.35)
            n_hold = int(rng.uniform(0.0, 0.5) * rate)
        # Between repetitions the arm does not always drop all the way back to rest.
        last = i == len(kinds) - 1
        low = 0.0 if last else spec.amplitude_deg * rng.uniform(0.0, spec.return_gap)
        start = sum(p.shape[0] for p in pieces)
        peak = (start + n_up + n_hold / 2) / rate
        (full_times if kind == "full" else partial_times).append(peak)
        if kind == "full":
            spans.append((start / rate, (start + n_up + n_hold + n_down) / rate))
        pieces += [_ease(level, amp, n_up), np.full(n_hold, amp), _ease(amp, low, n_down)]
        level = low
        rest = spec.pause_s * rng.uniform(0.5, 1.5) + (spec.long_pause_s if i == pause_after else 0)
        pieces.append(np.full(int(rest * rate), level))
    tail = rng.uniform(1.0, 3.0)
    if spec.edge_rest:
        pieces.append(np.zeros(int(tail * rate)))
    elif kinds:
        # The last rest piece is the pause after the last repetition: drop it too.
        pieces.pop()
    return np.concatenate(pieces), full_times, partial_times, spans


def _rotation(axis: Array, angle_rad: Array) -> Array:
    """Rotation matrices (n, 3, 3) about a unit ``axis`` by each angle (Rodrigues)."""
    k = np.array([[0.0, -axis[2], axis[1]], [axis[2], 0.0, -axis[0]], [-axis[1], axis[0], 0.0]])
    s = np.sin(angle_rad)[:, None, None]
    c = np.cos(angle_rad)[:, None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def _rotations(axes: Array, angle_rad: Array) -> Array:
    """Rotation matrices (n, 3, 3) about a unit axis per sample (rows of ``axes``)."""
    n = axes.shape[0]
    k = np.zeros((n, 3, 3))
    k[:, 0, 1], k[:, 0, 2] = -axes[:, 2], axes[:, 1]
    k[:, 1, 0], k[:, 1, 2] = axes[:, 2], -axes[:, 0]
    k[:, 2, 0], k[:, 2, 1] = -axes[:, 1], axes[:, 0]
    s = np.sin(angle_rad)[:, None, None]
    c = np.cos(angle_rad)[:, None, None]
    return np.eye(3) + s * k + (1 - c) * (k @ k)


def _random_orientation(rng: np.random.Generator) -> Array:
    """A uniformly random rotation matrix (how the strap happened to sit)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def _log(rel: Array) -> Array:
    """Rotation vectors (radians, (n, 3)) of rotation matrices (n, 3, 3)."""
    cos = np.clip((np.trace(rel, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    angle = np.arccos(cos)
    skew = np.stack(
        [rel[:, 2, 1] - rel[:, 1, 2], rel[:, 0, 2] - rel[:, 2, 0], rel[:, 1, 0] - rel[:, 0, 1]],
        axis=1,
    )
    sin = np.sin(angle)
    scale = np.divide(angle, 2.0 * sin, out=np.full_like(angle, 0.5), where=sin > 1e-9)
    out: Array = skew * scale[:, None]
    return out


def _body_rates(turn: Array, rate: float) -> Array:
    """Angular velocity (deg/s, (n, 3)) of orientations ``turn`` (n, 3, 3) in their own axes:
    what a gyroscope fixed to the body reads."""
    prev = np.concatenate([turn[:1], turn[:-1]])
    after = np.concatenate([turn[1:], turn[-1:]])
    steps = np.full(turn.shape[0], 2.0)
    steps[0] = steps[-1] = 1.0
    out: Array = np.degrees(_log(np.einsum("nji,njk->nik", prev, after))) * rate / steps[:, None]
    return out


@dataclass(frozen=True, eq=False)
class _Limb:
    """The limb's motion in the world: orientation (n, 3, 3) and the joint's position (n, 3),
    metres; the truth per full repetition."""

    turn: Array
    joint: Array
    lever: str
    full: list[float]
    partial: list[float]
    spans: list[tuple[float, float]]
    ranges: list[float]
    speeds: list[float]


def _truth_of(
    angle: Array, rate: float, spans: list[tuple[float, float]]
) -> tuple[list[float], list[float]]:
    """Each span's spread of ``angle`` and largest ``|d angle / dt|``."""
    speed = np.abs(np.gradient(angle, 1 / rate))
    ranges, speeds = [], []
    for a, b in spans:
        lo, hi = int(round(a * rate)), min(angle.shape[0], int(round(b * rate)) + 1)
        ranges.append(float(np.ptp(angle[lo:hi])))
        speeds.append(float(speed[lo:hi].max()))
    return ranges, speeds


def _turn_limb(spec: SyntheticSet, rng: np.random.Generator) -> _Limb:
    """A turn (lift, rotation) or a row: the main angle about the exercise's axis, with
    wobble about a second axis; a row also pulls the elbow back as the forearm flexes."""
    angle, full, partial, spans = _trajectory(spec, rng)
    rate = spec.rate_hz
    # Wobble follows the main motion with a lag, so it is not simply a tilted axis.
    lag = int(rng.uniform(0.0, 0.3) * rate)
    wobble = spec.wobble * np.roll(angle, lag) * rng.choice([-1.0, 1.0])
    main = np.asarray(EXERCISE_AXES[spec.exercise])
    second = np.roll(main, 1)
    turn = _rotation(main, np.radians(angle)) @ _rotation(second, np.radians(wobble))
    joint = np.zeros((angle.shape[0], 3))
    kind = EXERCISE_KINDS[spec.exercise]
    if kind == "row":
        # The elbow travels back about 2 mm per degree of elbow flexion.
        joint[:, 0] = -0.002 * angle
        lever = "row"
    else:
        lever = "turn_rotation" if abs(main[2]) > 0.5 else "turn_lift"
    ranges, speeds = _truth_of(angle, rate, spans)
    return _Limb(turn, joint, lever, full, partial, spans, ranges, speeds)


def _circle_limb(spec: SyntheticSet, rng: np.random.Generator) -> _Limb:
    """The pendulum: the hanging arm tilted by half the circle's diameter towards a
    direction that turns once about the vertical per repetition."""
    rate = spec.rate_hz
    lead = rng.uniform(1.0, 3.0)
    tail = rng.uniform(1.0, 3.0)
    phase0 = rng.uniform(0.0, 2 * math.pi)
    rest = spec.edge_rest or not spec.reps
    tilt_parts = [np.zeros(int(lead * rate) if rest else 0)]
    phase_parts = [np.full(tilt_parts[0].shape[0], phase0)]
    full: list[float] = []
    spans: list[tuple[float, float]] = []
    ranges: list[float] = []
    speeds: list[float] = []
    tilt = 0.0
    phase = phase0
    swing = max(2, int(0.25 * spec.rep_s * rate))
    for i in range(spec.reps):
        progress = i / max(1, spec.reps - 1)
        half = 0.5 * spec.amplitude_deg * (1 - spec.fatigue * progress) * rng.uniform(0.92, 1.08)
        if i == 0:
            tilt = half
            if rest:
                # From hanging still, the circles spiral out over a quarter turn first.
                tilt_parts.append(_ease(0.0, half, swing))
                phase_parts.append(phase - 0.5 * math.pi * (1 - np.arange(swing) / swing))
        n = max(4, int(spec.rep_s * rng.uniform(0.85, 1.15) * rate))
        blend = max(2, n // 10)
        tilts = np.full(n, half)
        tilts[:blend] = _ease(tilt, half, blend)
        start = sum(p.shape[0] for p in tilt_parts)
        tilt_parts.append(tilts)
        phase_parts.append(phase + 2 * math.pi * np.arange(n) / n)
        phase += 2 * math.pi
        tilt = half
        full.append((start + n / 2) / rate)
        spans.append((start / rate, (start + n) / rate))
        ranges.append(2 * half)
        speeds.append(half * 2 * math.pi * rate / n)
    if spec.reps and rest:
        # ... and spiral back in over a quarter turn after the last one.
        tilt_parts.append(_ease(tilt, 0.0, swing))
        phase_parts.append(phase + 0.5 * math.pi * np.arange(swing) / swing)
    if rest:
        tilt_parts.append(np.zeros(int(tail * rate)))
        phase_parts.append(np.full(tilt_parts[-1].shape[0], phase))
    tilt_deg = np.concatenate(tilt_parts)
    phases = np.concatenate(phase_parts)
    if tilt_deg.shape[0] < 2:
        tilt_deg, phases = np.zeros(2), np.full(2, phase0)
    axes = np.stack([np.cos(phases), np.sin(phases), np.zeros_like(phases)], axis=1)
    turn = _rotations(axes, np.radians(tilt_deg))
    return _Limb(turn, np.zeros((tilt_deg.shape[0], 3)), "circle", full, [], spans, ranges, speeds)


def _imu(
    spec: SyntheticSet, rng: np.random.Generator, limb: _Limb, placement: str
) -> tuple[Array, Array, Array]:
    """One IMU's samples for the limb's motion, strapped on at random."""
    rate = spec.rate_hz
    n = limb.turn.shape[0]
    t = np.arange(n) / rate
    strap = _random_orientation(rng)  # sensor -> limb at rest
    sensor = limb.turn @ strap  # sensor -> world
    gyro = _body_rates(sensor, rate)
    gyro += rng.uniform(-spec.bias_dps, spec.bias_dps, size=3)
    gyro += np.cumsum(rng.normal(0.0, spec.drift_dps / math.sqrt(rate), size=(n, 3)), axis=0)
    gyro += rng.normal(0.0, spec.noise_dps, size=(n, 3))
    if spec.tremor_dps:
        freq = rng.uniform(4.0, 8.0)
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        gyro += spec.tremor_dps * np.sin(2 * math.pi * freq * t)[:, None] * direction
    # The accelerometer reads +1 g along "up" at rest plus the sensor's own acceleration
    # (the centripetal pull of the swinging limb), seen from the sensor's frame.
    position = limb.joint + limb.turn @ np.asarray(_LEVER_M[limb.lever][placement])
    acceleration = np.gradient(np.gradient(position, 1 / rate, axis=0), 1 / rate, axis=0)
    force = np.array([0.0, 0.0, 1.0]) + acceleration / _G
    accel = np.einsum("nji,nj->ni", sensor, force)
    accel += rng.normal(0.0, spec.accel_noise_g, size=(n, 3))
    stamps = t + rng.uniform(-0.02, 0.02, size=n) / rate  # the device clock jitters
    keep = np.ones(n, dtype=bool)
    if spec.dropped:
        keep[1:-1] = rng.random(n - 2) >= spec.dropped
    return stamps[keep] - stamps[0], gyro[keep], accel[keep]


def synthesize(spec: SyntheticSet) -> SyntheticRecording:
    """Generate both IMUs' samples for ``spec`` (deterministic for a given ``spec.seed``)."""
    rng = np.random.default_rng(spec.seed)
    if EXERCISE_KINDS[spec.exercise] == "circle":
        limb = _circle_limb(spec, rng)
    else:
        limb = _turn_limb(spec, rng)
    series = {placement: _imu(spec, rng, limb, placement) for placement in ("upper_arm", "wrist")}
    return SyntheticRecording(
        spec, limb.full, limb.partial, series, limb.spans, limb.ranges, limb.speeds
    )


def write_logged_folder(recording: SyntheticRecording, folder: Path | str) -> Path:
    """Write ``recording`` as an x-IMU3 logged-data folder: one device folder per IMU.

    Returns:
        The folder, holding ``Upper Arm <serial> (USB)/Inertial.csv`` and
        ``Wrist <serial> (USB)/Inertial.csv``.
    """
    root = Path(folder)
    rng = np.random.default_rng(recording.spec.seed + 1)
    for placement, (t, gyro, accel) in recording.series.items():
        serial = f"{int(rng.integers(0, 2**32)):08X}"
        device = root / _DEVICE_FOLDERS[placement].format(serial=serial)
        device.mkdir(parents=True, exist_ok=True)
        start_us = int(rng.integers(1_000_000, 100_000_000))
        write_inertial_csv(device / "Inertial.csv", t, gyro, accel, start_us=start_us)
    return root
