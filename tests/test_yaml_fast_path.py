"""The libyaml path of the YAML reader builds what the reference parser (pure-Python PyYAML)
builds: the same values of the same types, the same positions; anything unusual it hands
to the reference parser."""

from __future__ import annotations

from pathlib import Path

import pytest

from physio_dsl.errors import InvalidDocument
from physio_dsl.loader import yaml_source

ROOT = Path(__file__).resolve().parents[1]
SHIPPED = sorted(
    p
    for folder in ("plans", "patients", "policies", "perception", "tests/data")
    for p in (ROOT / folder).rglob("*")
    if p.suffix in (".yaml", ".yml") and p.is_file()
)

# Plain documents: the libyaml path reads them itself.
PLAIN = {
    "scalars": (
        "a: 1\nb: 1.5\nc: -2e3\nd: .inf\ne: .nan\nf: true\ng: no\nh: ~\ni:\nj: 0x1f\n"
        "k: 1_000\nl: 0o17\nm: 1:30\nn: '3'\no: \"x: y\"\np: 2026-01-02\n"
        "q: 2026-01-02 10:00:00\nr: !!str 12\ns: !!float 3\nt: !!binary aGVsbG8=\n"
    ),
    "keys of every kind": "1: a\n2.5: b\nfalse: c\nnull: d\n2026-01-01: e\n'1': f\n",
    "nested": "a:\n  - {x: 1, y: [1, 2, {z: 3}]}\n  - - 1\n    - 2\n  - b: |\n      text\n",
    "empty collections": "a: []\nb: {}\nc: ''\n",
    "a top-level list": "- 1\n- a: 2\n",
    "a top-level scalar": "just text\n",
    "an anchor never used": "a: &one 1\nb: 2\n",
    "collections tagged as what they are": "a: !!map {x: 1}\nb: !!seq [1]\nc: ! [2]\n",
    "an explicit document": "---\na: 1\n...\n",
    "keys tagged or explicit": "!!str 1: a\n? b\n: c\n~: d\n",
    "an anchored list and mapping": "a: &l [1]\nb: &m {x: 2}\n",
}

# Documents the reference parser decides (an error, or values built in a way of their own).
UNUSUAL = {
    "alias": "a: &x 1\nb: *x\n",
    "merge key": "a:\n  <<: {x: 1}\n  y: 2\n",
    "equals key": "=: 1\n",
    "equals value": "a: =\n",
    "duplicate key": "a: 1\na: 2\n",
    "keys equal as numbers": "1: a\n1.0: b\n",
    "true and one": "1: a\ntrue: b\n",
    "mapping as key": "? {a: 1}\n: b\n",
    "list as key": "? [a]\n: b\n",
    "set": "a: !!set {x, y}\n",
    "omap": "a: !!omap [x: 1, y: 2]\n",
    "object tag": "a: !!python/object:os.system x\n",
    "local tag": "a: !thing 1\n",
    "bad date": "a: 2026-13-45\n",
    "bad int": "a: !!int x\n",
    "too deep": "a: " + "[" * 70 + "]" * 70 + "\n",
    "two documents": "a: 1\n---\nb: 2\n",
    "a second document after an end": "a: 1\n...\n---\nb: 2\n",
    "no document": "# nothing here\n",
    "an alias as a key": "a: &k x\n*k : 1\n",
    "an alias in a list": "a: &k x\nb: [*k]\n",
    "syntax error": "a: [1, 2\nb: 3\n",
    "a scalar tagged as a mapping": "a: !!map x\n",
    "a scalar tagged as a list": "a: !!seq x\n",
    "a scalar tagged as a set": "a: !!set x\n",
    "a key tagged as a mapping": "!!map x: 1\n",
    "a bad float": "a: !!float x\n",
    "a bad timestamp as a key": "2026-02-30: x\n",
}


def _reference(text: str) -> tuple[str, object, object]:
    data, positions, key_positions = yaml_source._parse(text, "doc.yaml")
    return repr(data), positions, key_positions


def _fast(text: str) -> tuple[str, object, object] | None:
    parsed = yaml_source._parse_fast(text)
    if parsed is None:
        return None
    data, positions, key_positions = parsed
    return repr(data), positions, key_positions


def test_the_shipped_documents_are_found():
    assert len(SHIPPED) > 30


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: str(p.relative_to(ROOT)))
def test_each_shipped_document_is_read_by_libyaml_as_by_the_reference(path):
    text = path.read_text(encoding="utf-8-sig")
    fast = _fast(text)
    try:
        reference = _reference(text)
    except InvalidDocument:
        assert fast is None  # a broken document: the reference parser reports it
        return
    if fast is None:
        # Handed on only for what the reference parser must decide.
        assert "\t" in text or "*" in text or "<<" in text
    else:
        assert fast == reference


@pytest.mark.parametrize("text", PLAIN.values(), ids=PLAIN.keys())
def test_plain_documents_are_read_by_libyaml_as_by_the_reference(text):
    fast = _fast(text)
    assert fast is not None
    assert fast == _reference(text)


@pytest.mark.parametrize("text", UNUSUAL.values(), ids=UNUSUAL.keys())
def test_unusual_documents_go_to_the_reference_parser(text):
    assert _fast(text) is None
