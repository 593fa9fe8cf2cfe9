"""Count an exercise set's repetitions as peaks along the exercise's dominant axis.

The steps (each set in the exercise catalogue): pick the exercise's IMU; resample to an even
grid; remove the gyroscope bias; low-pass; project onto the dominant axis (the first
principal component unless the catalogue names a sensor axis); integrate to an angle and
high-pass away the drift that is left; estimate the repetition period from the
autocorrelation and scale the peak spacing and width floors to it; find peaks
(scipy.signal) with a minimum prominence, spacing and width; drop partial repetitions, whose
prominence is well below the median repetition's. A set cropped in motion has no rest level
to say which way is up, so both polarities are counted, with repetitions cut by the edges of
the recording, and the smaller plausible count wins (see :func:`count_series`). Each
repetition gets a start, peak and end time, and the set a pace.

One module for the counter's steps because each feeds the next; reading recordings is in
:mod:`.recording`, the signal helpers in :mod:`.signal`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..errors import PhysioError
from ..schema.perception import ExerciseCatalogue, ExerciseSensing
from .catalogue import default_catalogue, exercise_sensing
from .imu import ImuSeries
from .orientation import (
    Orientation,
    estimate_orientation,
    limb_direction,
    limb_elevation_deg,
)
from .recording import Recording
from .revolutions import find_revolutions
from .rom import RepMotion, SetMotion, range_about_axis, rep_motion, set_motion
from .signal import (
    dominant_axis,
    highpass,
    integrate,
    lowpass,
    orient_upwards,
    rep_period_s,
    resample_uniform,
    scipy_signal,
)

__all__ = [
    "RepCount",
    "RepTiming",
    "RejectedPeak",
    "count_reps",
    "count_series",
    "rep_period_s",
    "typical_rep",
]

_AXES = {"x": 0, "y": 1, "z": 2}
# Below this rate a 0.5 s movement has too few samples to be told from noise.
MIN_RATE_HZ = 10.0
# The limb's elevation orients a lift only when it follows the counting angle this closely.
MIN_ELEVATION_CORRELATION = 0.5


@dataclass(frozen=True)
class RejectedPeak:
    """A peak that passed the thresholds but was not counted, and why."""

    time_s: float
    """When the peak happened, in seconds from the start of the recording."""
    prominence: float
    """Its prominence, in the signal's unit."""
    reason: str
    """Why it was not counted (``partial``)."""


@dataclass(frozen=True)
class RepTiming:
    """When one repetition started, peaked and ended, in seconds from the start."""

    start_s: float
    """The lowest point before the peak (or the start of the recording for a cut one)."""
    peak_s: float
    """The middle of the peak's width at half prominence (the top of the movement)."""
    end_s: float
    """The lowest point after the peak (or the end of the recording for a cut one)."""

    @property
    def duration_s(self) -> float:
        """From start to end, in seconds."""
        return self.end_s - self.start_s


@dataclass(frozen=True)
class RepCount:
    """The repetitions counted in one recording of one exercise set."""

    exercise: str
    """Exercise id from the catalogue."""
    reps: int
    """Number of full repetitions."""
    rep_times_s: list[float]
    """When each repetition happened (the middle of its peak), seconds from the start."""
    sensor: str
    """Placement of the IMU used (``upper_arm`` or ``wrist``)."""
    device: str
    """Name of the device (logged-data folder) that was read."""
    signal: str
    """``gyroscope`` (rotation angle) or ``accelerometer`` (tilt)."""
    axis: str
    """``auto`` (principal component) or the sensor axis ``x``, ``y`` or ``z``."""
    axis_vector: tuple[float, float, float]
    """The counting axis in sensor coordinates (unit vector)."""
    duration_s: float
    """Length of the recording, in seconds."""
    sample_rate_hz: float
    """Median sample rate of the device, in Hz."""
    prominences: list[float] = field(default_factory=list)
    """Prominence of each counted repetition (degrees or g): its range of motion."""
    rejected: list[RejectedPeak] = field(default_factory=list)
    """Peaks left out as partial repetitions."""
    timing: list[RepTiming] = field(default_factory=list)
    """Start, peak and end of each counted repetition."""
    period_s: float | None = None
    """The set's repetition period from the autocorrelation (None: not periodic, or no rep)."""
    motion: list[RepMotion] = field(default_factory=list)
    """Range of motion, peak angular speed and duration of each counted repetition."""
    rom: SetMotion | None = None
    """The set's range of motion: mean, spread and trend (None without a whole repetition)."""
    recording_range_deg: float = 0.0
    """How far the limb turned about the counting axis over the whole recording, degrees
    (about 0 for a sensor at rest)."""
    polarity: str = "rest_level"
    """What told which way is up: ``rest_level`` (the still ends of the recording),
    ``limb_elevation`` (gravity), ``edges`` (the smaller count of a set cropped in motion)
    or ``circle`` (revolutions have no up)."""

    @property
    def seconds_per_rep(self) -> float | None:
        """Mean time between consecutive peaks (one repetition's duration for a single rep)."""
        if len(self.timing) >= 2:
            return (self.timing[-1].peak_s - self.timing[0].peak_s) / (len(self.timing) - 1)
        if self.timing:
            return self.timing[0].duration_s or None
        return None

    @property
    def reps_per_minute(self) -> float | None:
        """The pace: repetitions per minute (None without a repetition)."""
        spr = self.seconds_per_rep
        return 60.0 / spr if spr else None

    def to_json(self) -> dict[str, Any]:
        """A JSON-ready dict (times and prominences rounded for reading)."""
        return {
            "exercise": self.exercise,
            "reps": self.reps,
            "rep_times_s": [round(t, 3) for t in self.rep_times_s],
            "sensor": self.sensor,
            "device": self.device,
            "signal": self.signal,
            "axis": self.axis,
            "axis_vector": [round(v, 4) for v in self.axis_vector],
            "duration_s": round(self.duration_s, 3),
            "sample_rate_hz": round(self.sample_rate_hz, 3),
            "prominences": [round(p, 3) for p in self.prominences],
            "repetitions": [
                {
                    "start_s": round(r.start_s, 3),
                    "peak_s": round(r.peak_s, 3),
                    "end_s": round(r.end_s, 3),
                }
                for r in self.timing
            ],
            "pace": {
                "reps_per_minute": _rounded(self.reps_per_minute, 2),
                "mean_s_per_rep": _rounded(self.seconds_per_rep, 3),
                "period_s": _rounded(self.period_s, 3),
            },
            "partial_reps": [
                {"time_s": round(r.time_s, 3), "prominence": round(r.prominence, 3)}
                for r in self.rejected
                if r.reason == "partial"
            ],
            "polarity": self.polarity,
            "motion": [m.to_json() for m in self.motion],
            "rom": self.rom.to_json() if self.rom is not None else None,
            "recording_range_deg": round(self.recording_range_deg, 2),
        }


def _rounded(value: float | None, digits: int) -> float | None:
    return None if value is None else round(value, digits)


def _counting_signal(
    series: ImuSeries, spec: ExerciseSensing
) -> tuple[NDArray[np.float64], NDArray[np.float64], float, NDArray[np.float64]]:
    """The 1-D signal whose peaks are repetitions: (grid times, signal, rate, axis)."""
    rate = series.sample_rate_hz
    raw = series.gyro if spec.signal == "gyroscope" else series.accel
    grid, x = resample_uniform(series.time_s, raw, rate)
    if spec.signal == "gyroscope" and spec.drift.remove_bias:
        x = x - np.median(x, axis=0)
    x = lowpass(x, rate, spec.filter.lowpass_hz, spec.filter.order)
    if spec.axis == "auto":
        axis = dominant_axis(x)
    else:
        axis = np.zeros(3)
        axis[_AXES[spec.axis]] = 1.0
    y = x @ axis
    if spec.signal == "gyroscope":
        y = integrate(y, rate)
        y = highpass(y, rate, spec.drift.highpass_hz)
    y, sign = orient_upwards(y, rate)
    return grid, y, rate, sign * axis


def typical_rep(prominences: NDArray[np.float64]) -> float:
    """The median prominence of the full-sized candidates (those at least half the largest).

    Taking the median of every candidate would let a set with as many partial repetitions
    as full ones call a partial one typical, and then count the partial ones.
    """
    big = prominences[prominences >= 0.5 * float(prominences.max())]
    return float(np.median(big))


@dataclass(frozen=True)
class _Peaks:
    """Candidate peaks of one polarity of the counting signal (indices on the grid)."""

    sign: float
    index: NDArray[np.int64]
    prominence: NDArray[np.float64]
    start: NDArray[np.float64]
    end: NDArray[np.float64]
    keep: NDArray[np.bool_]


def _find(
    z: NDArray[np.float64],
    spec: ExerciseSensing,
    rate: float,
    period: float | None,
    sign: float = 1.0,
) -> _Peaks:
    """Peaks of ``z`` (``sign`` times the angle) that pass the thresholds, with their
    repetitions' start and end.

    The thresholds are scipy's ``find_peaks`` ones, applied in its order (spacing, then
    prominence, then width), except that a repetition whose rise the recording's edge cut
    off is measured on the side it shows (:func:`_edge_prominences`).
    """
    peaks_spec = spec.peaks
    distance = peaks_spec.min_distance_s
    min_width = peaks_spec.min_rep_duration_s
    if period is not None:
        # Fast movers (about 1 s a repetition) are not knocks: scale the floors to the tempo.
        # A quick pull that is held low (a row) peaks for only a fifth of its period.
        distance = min(distance, 0.5 * period)
        min_width = min(min_width, 0.2 * period)
    sp = scipy_signal()
    found, _ = sp.find_peaks(z, distance=max(1, int(round(distance * rate))))
    found = np.asarray(found, dtype=np.int64)
    prominences, left_bases, right_bases = _edge_prominences(z, found, rate, period)
    passed = prominences >= peaks_spec.min_prominence
    found, prominences = found[passed], prominences[passed]
    left_bases, right_bases = left_bases[passed], right_bases[passed]
    if found.size:
        widths = sp.peak_widths(
            z, found, rel_height=0.5, prominence_data=(prominences, left_bases, right_bases)
        )[0]
        wide = (widths >= min_width * rate) & (widths <= peaks_spec.max_rep_duration_s * rate)
        found, prominences = found[wide], prominences[wide]
        left_bases, right_bases = left_bases[wide], right_bases[wide]
    keep = np.ones(found.shape[0], dtype=bool)
    if found.size and peaks_spec.partial_fraction > 0:
        keep = prominences >= peaks_spec.partial_fraction * typical_rep(prominences)
    start, end = _bounds(z, found, (prominences, left_bases, right_bases))
    return _Peaks(sign, found, prominences, start, end, keep)


def _edge_prominences(
    z: NDArray[np.float64], found: NDArray[np.int64], rate: float, period: float | None
) -> tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]]:
    """Each peak's prominence and bases (as ``scipy.signal.peak_prominences``), with the
    repetitions cut by the recording's edge measured on their whole side.

    A set cropped in motion can start while the limb is still rising into its first
    repetition: that peak's low point before it lies before the recording, so its base on
    that side is just the first sample and its prominence, the higher of the two bases, is
    only the part of the rise that was recorded. Its descent, though, is whole. So in a
    periodic set, a peak whose base on one side is the recording's edge is measured from
    the lowest point within one period on its other side (likewise at the end).
    """
    if not found.size:
        empty = np.zeros(0, dtype=np.int64)
        return np.zeros(0), empty, empty
    prominences, left, right = scipy_signal().peak_prominences(z, found)
    prominences = np.asarray(prominences, dtype=np.float64)
    left = np.asarray(left, dtype=np.int64)
    right = np.asarray(right, dtype=np.int64)
    if period is None:
        return prominences, left, right
    last = z.shape[0] - 1
    reach = max(1, int(round(period * rate)))
    for i, peak in enumerate(found):
        peak = int(peak)
        if left[i] == 0 and right[i] != last:
            stop = min(last, peak + reach)
            base = peak + int(np.argmin(z[peak : stop + 1]))
            prominences[i], right[i] = z[peak] - z[base], base
        elif right[i] == last and left[i] != 0:
            begin = max(0, peak - reach)
            base = begin + int(np.argmin(z[begin : peak + 1]))
            prominences[i], left[i] = z[peak] - z[base], base
    return prominences, left, right


def _bounds(
    z: NDArray[np.float64],
    found: NDArray[np.int64],
    prominence_data: tuple[NDArray[np.float64], NDArray[np.int64], NDArray[np.int64]],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Start and end (fractional grid index) of each peak's repetition.

    Where the signal crosses 5% of the prominence above the base on each side: the arm
    leaving and coming back to its low point, not the middle of a rest.
    """
    if not found.size:
        return np.zeros(0), np.zeros(0)
    _, _, left, right = scipy_signal().peak_widths(
        z, found, rel_height=0.95, prominence_data=prominence_data
    )
    return np.asarray(left, dtype=np.float64), np.asarray(right, dtype=np.float64)


def _edge_peaks(
    z: NDArray[np.float64], peaks: _Peaks, spec: ExerciseSensing, rate: float, period: float
) -> tuple[bool, bool, bool]:
    """Whether a repetition cut by the start / end of the recording counts, and whether this
    polarity of the signal is plausible at all.

    A recording cropped in mid-set starts (or ends) in motion, in the middle of a repetition
    whose peak lies at the very edge. That repetition counts when the edge is in motion (the
    angle changes by at least a tenth of a typical repetition near the edge), it
    is at least ``partial_fraction`` of a typical repetition above the trough next to it and
    that trough is within three quarters of a period of the edge. An edge that is still but
    as high as a peak is a rest with the arm "raised": then the signal is upside down (the
    rest is the low point of a repetition) and this polarity is not plausible. Motion is
    judged over the first quarter period or half second, whichever is shorter.
    """
    kept = peaks.index[peaks.keep]
    if kept.size == 0:
        return False, False, False  # the other polarity's peaks, if any, win
    typical = typical_rep(peaks.prominence[peaks.keep])
    need = max(spec.peaks.min_prominence, spec.peaks.partial_fraction * typical)
    window = max(2, int(0.25 * period * rate))
    still_window = max(2, int(0.5 * rate))  # a rest is still for at least half a second
    out = []
    plausible = True
    for seg in (z[: kept[0] + 1], z[kept[-1] :][::-1]):
        trough = int(np.argmin(seg))
        head = seg[: max(1, min(window, still_window, trough)) + 1]
        moving = float(np.ptp(head)) >= 0.1 * typical
        if not moving and float(seg[0] - seg[trough]) >= need:
            plausible = False
        if trough == 0 or trough > 0.75 * period * rate:
            out.append(False)
            continue
        top = int(np.argmax(seg[: trough + 1]))
        out.append(moving and top <= window and float(seg[top] - seg[trough]) >= need)
    return out[0], out[1], plausible


@dataclass(frozen=True)
class _Option:
    """One polarity of the counting signal: its peaks, cut edges and whether it is plausible."""

    peaks: _Peaks
    edges: tuple[bool, bool]
    plausible: bool
    rank: int

    @property
    def total(self) -> int:
        return int(self.peaks.keep.sum()) + sum(self.edges)


def _choose(options: list[_Option], rest: str, up: float | None) -> _Option:
    """The polarity to count by (see :func:`count_series`)."""
    if rest == "limb_down" and up is not None:
        return next(o for o in options if o.peaks.sign == up)
    return min(options, key=lambda o: (not o.plausible, o.total, sum(o.edges) * 2 + o.rank))


@dataclass(frozen=True, eq=False)
class _Motion:
    """The orientation of the set and the angular velocity on the counting signal's grid."""

    orientation: Orientation
    gyro: NDArray[np.float64]
    """Bias-removed angular velocity, deg/s, ``(n, 3)``."""
    smooth_gyro: NDArray[np.float64]
    """The same, low-passed as the counting signal."""


def _motion(series: ImuSeries, spec: ExerciseSensing, rate: float) -> _Motion:
    _, gyro = resample_uniform(series.time_s, series.gyro, rate)
    _, accel = resample_uniform(series.time_s, series.accel, rate)
    if spec.drift.remove_bias:
        gyro = gyro - np.median(gyro, axis=0)
    smooth = lowpass(gyro, rate, spec.filter.lowpass_hz, spec.filter.order)
    return _Motion(estimate_orientation(gyro, accel, rate), gyro, smooth)


def _up_sign(y: NDArray[np.float64], motion: _Motion) -> float | None:
    """+1 when the counting signal rises as the limb rises against gravity, -1 when it
    falls, None when the limb's direction or elevation cannot be told."""
    direction = limb_direction(motion.gyro, motion.orientation.linear_acceleration)
    if direction is None:
        return None
    elevation = limb_elevation_deg(motion.orientation.gravity, direction)
    if float(np.std(elevation)) < 1e-6 or float(np.std(y)) < 1e-12:
        return None
    corr = float(np.corrcoef(y, elevation)[0, 1])
    # Fast swings with no rest leave gravity poorly observed: only a clear agreement between
    # the counting angle and the elevation decides.
    return float(np.sign(corr)) if abs(corr) >= MIN_ELEVATION_CORRELATION else None


def _windows(z: NDArray[np.float64], tops: list[tuple[int, bool]]) -> list[tuple[int, int, bool]]:
    """Each repetition's first and last sample: the low points on either side of its top."""
    out = []
    last = z.shape[0] - 1
    for i, (top, cut) in enumerate(tops):
        before = tops[i - 1][0] if i else 0
        after = tops[i + 1][0] if i + 1 < len(tops) else last
        start = before + int(np.argmin(z[before : top + 1]))
        end = top + int(np.argmin(z[top : after + 1]))
        out.append((start, end, cut))
    return out


def count_series(series: ImuSeries, spec: ExerciseSensing, exercise: str = "") -> RepCount:
    """Count repetitions in one device's samples with one exercise's settings, and measure
    each repetition's range of motion.

    Both polarities of the counting signal are tried, since a set cropped in motion has no
    still rest to tell "raised" from "lowered": each counts its peaks plus any repetition cut
    by an edge (:func:`_edge_peaks`). Which one counts depends on the exercise's ``rest``:
    ``limb_down`` takes the polarity whose peaks are the limb's highest elevation;
    ``edges`` (and ``limb_down`` when the elevation cannot be told) takes, of the plausible
    polarities, the smaller count (a set that starts and ends lowered but in motion reads,
    upside down, as one repetition fewer plus two cut ones), then the one without cut
    repetitions, then the rest-level one. ``counting: revolutions`` counts turns of the
    circle instead (:func:`_count_revolutions`).
    """
    rate = series.sample_rate_hz
    if rate < MIN_RATE_HZ:
        raise PhysioError(
            f"{series.source}: sample rate {rate:.1f} Hz is too low to count repetitions "
            f"(at least {MIN_RATE_HZ:.0f} Hz needed)"
        )
    if spec.counting == "revolutions":
        found = _count_revolutions(series, spec, rate)
    else:
        found = _count_peaks(series, spec)
    return _measured(series, spec, exercise, found)


def _count_peaks(series: ImuSeries, spec: ExerciseSensing) -> _Counted:
    """Count the peaks of the counting signal, of the polarity :func:`count_series` says."""
    grid, y, rate, axis = _counting_signal(series, spec)
    motion = _motion(series, spec, rate)
    period = rep_period_s(y, rate)
    up = _up_sign(y, motion) if spec.rest == "limb_down" else None
    options: list[_Option] = []
    # Without a clear period (a few slow repetitions, rests between them) the rest level
    # orients the signal and no repetition is taken to be cut by an edge; only the limb's
    # elevation may turn it over.
    signs = (1.0, -1.0) if period is not None or up is not None else (1.0,)
    for rank, sign in enumerate(signs):
        z = sign * y
        found = _find(z, spec, rate, period, sign)
        edges, plausible = (False, False), True
        if period is not None:
            start_cut, end_cut, plausible = _edge_peaks(z, found, spec, rate, period)
            edges = (start_cut, end_cut)
        options.append(_Option(found, edges, plausible, rank))
    best = _choose(options, spec.rest, up)
    peaks = best.peaks
    edge_start, edge_end = best.edges
    z = peaks.sign * y
    keep = peaks.keep
    t0 = grid[0]

    def at(index: NDArray[np.float64]) -> NDArray[np.float64]:
        return np.interp(index, np.arange(grid.shape[0]), grid) - t0

    if peaks.index.size:
        # A repetition's time is the middle of its width at half prominence: the raw maximum
        # wanders along the plateau while the arm is held up.
        _, _, left, right = scipy_signal().peak_widths(z, peaks.index, rel_height=0.5)
        times = at(0.5 * (left + right))
    else:
        times = np.zeros(0)
    reps = [
        RepTiming(float(a), float(p), float(b))
        for a, p, b in zip(at(peaks.start[keep]), times[keep], at(peaks.end[keep]), strict=True)
    ]
    proms = [float(p) for p in peaks.prominence[keep]]
    tops = [(int(i), False) for i in peaks.index[keep]]
    if edge_start:
        first = int(peaks.index[keep][0])
        trough = int(np.argmin(z[: first + 1]))
        top = int(np.argmax(z[: trough + 1]))
        reps.insert(
            0, RepTiming(0.0, float(at(np.array([top]))[0]), float(at(np.array([trough]))[0]))
        )
        proms.insert(0, float(z[top] - z[trough]))
        tops.insert(0, (top, True))
    if edge_end:
        last = int(peaks.index[keep][-1])
        trough = last + int(np.argmin(z[last:]))
        top = trough + int(np.argmax(z[trough:]))
        end_t = float(grid[-1] - t0)
        reps.append(
            RepTiming(float(at(np.array([trough]))[0]), float(at(np.array([top]))[0]), end_t)
        )
        proms.append(float(z[top] - z[trough]))
        tops.append((top, True))
    rejected = [
        RejectedPeak(float(t), float(p), "partial")
        for t, p, k in zip(times, peaks.prominence, keep, strict=True)
        if not k
    ]
    signed_axis = peaks.sign * axis
    # The range is about the rotation axis: the counting axis, unless counting on the tilt.
    rom_axis = signed_axis if spec.signal == "gyroscope" else dominant_axis(motion.smooth_gyro)
    return _Counted(
        rate,
        motion,
        counting_axis=signed_axis,
        rom_axis=rom_axis,
        timing=reps,
        spans=_windows(z, tops),
        prominences=proms,
        period_s=period if reps else None,
        polarity=_polarity(spec, period, up),
        rejected=rejected,
    )


def _count_revolutions(series: ImuSeries, spec: ExerciseSensing, rate: float) -> _Counted:
    """Count the turns of a circling limb (:mod:`.revolutions`) and measure each one."""
    motion = _motion(series, spec, rate)
    found = find_revolutions(motion.smooth_gyro, rate, spec)
    times = np.arange(found.angle.shape[0]) / rate
    timing = [
        RepTiming(float(times[a]), float(0.5 * (times[a] + times[b])), float(times[b]))
        for a, b, _ in found.spans
    ]
    durations = [
        r.duration_s for r, (_, _, cut) in zip(timing, found.spans, strict=True) if not cut
    ]
    return _Counted(
        rate,
        motion,
        counting_axis=found.axis,
        rom_axis=found.axis,
        timing=timing,
        spans=found.spans,
        prominences=[float(np.ptp(found.angle[a : b + 1])) for a, b, _ in found.spans],
        period_s=float(np.mean(durations)) if durations else None,
        polarity="circle",
    )


@dataclass(frozen=True, eq=False)
class _Counted:
    """What a counting method found, before each repetition's motion is measured."""

    rate: float
    """The rate of the grid the repetitions were found on, Hz."""
    motion: _Motion
    counting_axis: np.ndarray
    rom_axis: np.ndarray
    """The axis ranges of motion are measured about."""
    timing: list[RepTiming]
    spans: list[tuple[int, int, bool]]
    """Each repetition's first and last sample and whether an edge cuts it."""
    prominences: list[float]
    period_s: float | None
    polarity: str
    rejected: list[RejectedPeak] = field(default_factory=list)


def _measured(series: ImuSeries, spec: ExerciseSensing, exercise: str, found: _Counted) -> RepCount:
    """The count of either counting method, with each repetition's motion measured about
    its ``rom_axis`` from the set's orientation."""
    quaternion = found.motion.orientation.quaternion
    rom_axis, axis = found.rom_axis, found.counting_axis
    rep_motions = rep_motion(
        quaternion, found.motion.smooth_gyro @ rom_axis, rom_axis, found.spans, found.rate
    )
    return RepCount(
        exercise=exercise,
        reps=len(found.timing),
        rep_times_s=[r.peak_s for r in found.timing],
        sensor=spec.sensor,
        device=series.device,
        signal=spec.signal,
        axis=spec.axis,
        axis_vector=(float(axis[0]), float(axis[1]), float(axis[2])),
        duration_s=series.duration_s,
        sample_rate_hz=found.rate,
        prominences=found.prominences,
        rejected=found.rejected,
        timing=found.timing,
        period_s=found.period_s,
        motion=rep_motions,
        rom=set_motion(rep_motions),
        recording_range_deg=range_about_axis(quaternion, rom_axis, 0, quaternion.shape[0] - 1),
        polarity=found.polarity,
    )


def _polarity(spec: ExerciseSensing, period: float | None, up: float | None) -> str:
    if spec.rest == "limb_down" and up is not None:
        return "limb_elevation"
    if period is None:
        return "rest_level"
    return "edges"


def count_reps(
    recording: Recording, exercise: str, catalogue: ExerciseCatalogue | None = None
) -> RepCount:
    """Count the repetitions of ``exercise`` in ``recording``.

    Args:
        recording: From :func:`load_recording`.
        exercise: An exercise id of the catalogue, e.g. ``abduction``.
        catalogue: How to sense each exercise (default: the built-in catalogue, the same as
            the shipped ``perception/exercises.yaml``).

    Raises:
        PhysioError: for an unknown exercise, a missing sensor or too low a sample rate.
    """
    cat = catalogue or default_catalogue()
    spec = exercise_sensing(cat, exercise)
    series = recording.for_sensor(spec.sensor, cat.devices)
    return count_series(series, spec, exercise)
