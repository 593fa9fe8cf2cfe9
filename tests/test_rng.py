"""The counter-based generator: SplitMix64 reference values and sane distributions."""

from __future__ import annotations

import numpy as np

from physio_dsl.kernels.rng import next_normal_pair, next_u64, next_uniform, stream_state
from physio_dsl.twins.reference import SplitMix


def test_splitmix64_matches_the_published_sequence():
    # SplitMix64 from state 0 (Vigna's reference implementation).
    expected = [0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4, 0x06C45D188009454F]
    state = np.uint64(0)
    got = []
    for _ in range(3):
        state, bits = next_u64(state)
        state = np.uint64(state)
        got.append(int(bits))
    assert got == expected


def test_kernel_streams_match_the_python_twin():
    for seed, episode, stream in [(0, 0, 1), (7, 123, 2), (2**63 - 1, 10**9, 3)]:
        state = np.uint64(stream_state(np.uint64(seed), np.uint64(episode), np.uint64(stream)))
        twin = SplitMix(seed, episode, stream)
        assert int(state) == twin.state
        for _ in range(5):
            state, u = next_uniform(state)
            state = np.uint64(state)
            assert u == twin.uniform()


def test_uniform_and_normal_moments():
    state = np.uint64(stream_state(np.uint64(1), np.uint64(2), np.uint64(3)))
    us, zs = [], []
    for _ in range(20000):
        state, u = next_uniform(np.uint64(state))
        us.append(u)
        state, a, b = next_normal_pair(np.uint64(state))
        zs.extend([a, b])
    us, zs = np.array(us), np.array(zs)
    assert us.min() >= 0 and us.max() < 1
    assert abs(us.mean() - 0.5) < 0.01 and abs(us.var() - 1 / 12) < 0.003
    assert abs(zs.mean()) < 0.02 and abs(zs.std() - 1) < 0.02


def test_streams_are_independent_of_each_other():
    a = SplitMix(0, 5, 1)
    b = SplitMix(0, 5, 2)
    c = SplitMix(0, 6, 1)
    xs = [a.uniform() for _ in range(100)]
    assert xs != [b.uniform() for _ in range(100)]
    assert xs != [c.uniform() for _ in range(100)]
