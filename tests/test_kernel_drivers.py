"""The kernel drivers share one session start, and the kernels' logs hold every SetLog field."""

from __future__ import annotations

import ast
from importlib import resources

import numpy as np
from numba import njit

from physio_dsl.kernels.buffers import SetLog, log_fields
from physio_dsl.sim.records import record_arrays

_TEMPLATE = resources.files("physio_dsl.kernels").joinpath("session_template.py").read_text()
_FUNCTIONS = {
    node.name: node for node in ast.parse(_TEMPLATE).body if isinstance(node, ast.FunctionDef)
}


def _callers(name: str) -> set[str]:
    """The template's functions that call ``name``."""
    return {
        f
        for f, node in _FUNCTIONS.items()
        for call in ast.walk(node)
        if isinstance(call, ast.Call) and ast.unparse(call.func) == name
    }


def _streams_seeded_in(function: str) -> set[str]:
    """The STREAM_* generators ``function`` seeds with ``stream_state``."""
    return {
        ast.unparse(call.args[2])
        for call in ast.walk(_FUNCTIONS[function])
        if isinstance(call, ast.Call) and ast.unparse(call.func) == "stream_state"
    }


def test_only_episode_start_starts_a_session():
    # The baselines, every session generator, the carried digit and the session's noise
    # are each made in one helper; a driver that re-grew its own start would show here.
    assert _callers("sample_baselines") == {"episode_start"}
    assert _callers("carried_code") == {"carried_digit"}
    assert _callers("carried_digit") == {"episode_start", "session_state"}
    seeding = {f for f in _FUNCTIONS if _streams_seeded_in(f)}
    assert seeding == {"episode_start", "q_learning"}
    assert _streams_seeded_in("q_learning") == {"np.uint64(STREAM_TRAIN)"}
    noise_reads = {
        f
        for f, node in _FUNCTIONS.items()
        for sub in ast.walk(node)
        if isinstance(sub, ast.Subscript) and ast.unparse(sub.value).endswith("cohort.noise_sd")
    }
    assert noise_reads == {"session_noise"}
    # A batch's session is made by cell_at only (q_learning draws its own cells).
    assert _callers("Cell") == {"cell_at", "q_learning"}


def test_every_driver_starts_its_sessions_with_episode_start():
    drivers = {"play_episodes", "replay_actions", "q_learning", "batch_begin", "session_start"}
    assert drivers <= _callers("episode_start")
    # And reads the state with observed_state (the stepped ones through session_state).
    assert {"play_episodes", "replay_actions", "q_learning", "session_state"} <= _callers(
        "observed_state"
    )
    assert "batch_states" in _callers("session_state")


def _distinct_log(model, n: int) -> SetLog:
    """A record_arrays log whose every field holds values distinct per session."""
    log = record_arrays(model, n)
    for k, field in enumerate(log):
        field[...] = (np.arange(field.size) + 1000 * k).reshape(field.shape)
    return log


def test_the_kernel_row_has_every_setlog_field(paper_model):
    kernels = paper_model.kernels()
    log = _distinct_log(paper_model, 3)
    log_row = kernels.log_row  # compiled for the kernels only: no Python wrapper
    row = njit(lambda log, e: log_row(log, e))(log, 1)
    assert type(row) is SetLog
    for name in SetLog._fields:
        np.testing.assert_array_equal(getattr(row, name), getattr(log, name)[1], err_msg=name)
        assert np.shares_memory(getattr(row, name), getattr(log, name)), name


def test_the_kernel_session_log_is_what_record_arrays_makes(paper_model):
    # One declaration: the kernels' own one-session log has each field's dtype, per-set
    # shape (n_terms reward columns) and fill exactly as the Python records' arrays.
    kernels = paper_model.kernels()
    n_sets = paper_model.session.n_sets
    ours = kernels.session_log(n_sets, len(paper_model.term_names))
    theirs = record_arrays(paper_model, 1)
    assert list(log_fields()) == list(SetLog._fields)
    for name in SetLog._fields:
        a, b = getattr(ours, name), getattr(theirs, name)[0]
        assert a.dtype == b.dtype, name
        assert a.shape == b.shape, name
        np.testing.assert_array_equal(a, b, err_msg=name)
