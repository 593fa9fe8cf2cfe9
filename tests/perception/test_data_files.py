"""The interpreter's vocabulary and examples are data files: shipped, validated, read lazily.

The lexicon (``data/lexicon.yaml``), the near-English word list (``data/english_near.txt``)
and the labelled examples (``data/pe_examples.csv``) are package data; these tests check
that the loader rejects a phrase listed twice, that the generated files match their
sources, that nothing is read at import, and that no perception module holds a table.
"""

from __future__ import annotations

import ast
import fnmatch
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from physio_dsl.errors import InvalidDocument
from physio_dsl.perception._data import data_file
from physio_dsl.perception.examples import SOURCES, labelled_examples, write_examples
from physio_dsl.perception.lexicon import lexicon, load_lexicon
from physio_dsl.perception.spelling import near_words

ROOT = Path(__file__).resolve().parents[2]
PACKAGE = ROOT / "physio_dsl" / "perception"
SHIPPED = data_file("lexicon.yaml").read_text(encoding="utf-8")
_MAX_TABLE = 50


def _edited(tmp_path: Path, old: str, new: str) -> Path:
    """The shipped lexicon with one edit, written to a temporary file."""
    assert SHIPPED.count(old) >= 1, old
    path = tmp_path / "lexicon.yaml"
    path.write_text(SHIPPED.replace(old, new, 1), encoding="utf-8")
    return path


def _problem(path: Path) -> str:
    with pytest.raises(InvalidDocument) as caught:
        load_lexicon(path)
    return str(caught.value)


def _line_of(path: Path, text: str, nth: int = 1) -> int:
    lines = path.read_text(encoding="utf-8").splitlines()
    found = [i + 1 for i, line in enumerate(lines) if line == text]
    return found[nth - 1]


# --- the lexicon file


def test_the_shipped_lexicon_holds_the_cr10_anchors_and_the_chosen_scores() -> None:
    cues = lexicon().cues
    # Borg CR10's verbal anchors (docs/perception.md, "CR10's own words").
    assert cues["nothing at all"] == (0.0, "effort")
    assert cues["moderate"] == (3.0, "neutral")
    assert cues["hard"] == (5.0, "effort")
    assert cues["maximal"] == (10.0, "effort")
    # The three phrases the old Python table listed twice, as chosen in lexicon.yaml.
    assert cues["stinging"] == (5.0, "pain")
    assert cues["done for"] == (8.0, "fatigue")
    assert cues["weak"] == (2.0, "effort")
    assert len(cues) > 1500


def test_a_phrase_listed_twice_in_one_kind_is_rejected(tmp_path: Path) -> None:
    path = _edited(tmp_path, "    stings: 5\n", "    stings: 5\n    stings: 6\n")
    message = _problem(path)
    line = _line_of(path, "    stings: 6")
    assert f"{path}:{line}:" in message
    assert "duplicate key 'stings'" in message and f"line {line - 1}" in message


def test_a_phrase_under_two_kinds_is_rejected_naming_both(tmp_path: Path) -> None:
    path = _edited(tmp_path, "  neutral:\n", "  neutral:\n    stinging: 3\n")
    message = _problem(path)
    assert str(path) in message
    assert "'stinging' is listed twice" in message
    assert f"neutral (3, line {_line_of(path, '    stinging: 3')})" in message
    assert f"pain (5, line {_line_of(path, '    stinging: 5')})" in message


def test_a_word_listed_twice_in_a_word_set_is_rejected(tmp_path: Path) -> None:
    path = _edited(tmp_path, "hedges:\n", "hedges:\n  - hard to say\n")
    message = _problem(path)
    assert "'hard to say' is listed twice in hedges" in message


def test_a_phrase_that_is_also_a_hedge_is_rejected(tmp_path: Path) -> None:
    path = _edited(tmp_path, "hedges:\n", "hedges:\n  - stings\n")
    assert "'stings' is both a hedge" in _problem(path)


@pytest.mark.parametrize(
    ("old", "new", "said"),
    [
        ("    stings: 5\n", "    stings: 11\n", "must be at most 10"),
        ("    stings: 5\n", "    can't go on: 8\n", "contractions expanded"),
        ("    stings: 5\n", "    Stings: 5\n", "lower case"),
        ("not, never, 'no',", "not, never, no,", "put it in quotes"),
        ("  neutral:\n", "  nuetral:\n    meh: 3\n  neutral:\n", "did you mean 'neutral'"),
    ],
)
def test_a_bad_entry_is_named_with_its_line(tmp_path: Path, old: str, new: str, said: str) -> None:
    path = _edited(tmp_path, old, new)
    message = _problem(path)
    assert said in message
    assert message.startswith(f"{path}:")
    assert int(message.split(":")[1]) > 1  # the line of the entry, not of the file


def test_the_loader_returns_what_the_file_says(tmp_path: Path) -> None:
    assert "a dull throb in my wrist" not in lexicon().cues
    path = _edited(
        tmp_path, "    stings: 5\n", "    stings: 5\n    a dull throb in my wrist: 4.5\n"
    )
    assert load_lexicon(path).cues["a dull throb in my wrist"] == (4.5, "pain")


# --- generated files and their sources


def test_the_examples_file_matches_the_development_csvs() -> None:
    # Regenerate from perception/*.csv: a CSV edited without regenerating fails here.
    regenerated = write_examples(ROOT / "perception", SOURCES)
    assert regenerated == data_file("pe_examples.csv").read_text(encoding="utf-8"), (
        "data/pe_examples.csv is out of date: python -m physio_dsl.perception.examples perception"
    )
    counted = sum(
        len((ROOT / "perception" / f"{name}.csv").read_text(encoding="utf-8-sig").splitlines()) - 1
        for name in SOURCES
    )
    assert len(labelled_examples()) == counted  # no answer spans two lines in these files


def test_every_near_english_word_still_guards_a_correction() -> None:
    # A listed word the speller would no longer change means the lexicon moved on since
    # the list was made: regenerate it (the word lists are not on every machine).
    lines = data_file("english_near.txt").read_text(encoding="utf-8").splitlines()
    words = [ln for ln in lines if ln[:1] != "#"]
    assert len(words) > 3000 and all(w.isalpha() and w.islower() for w in words)
    assert near_words(words) == sorted(set(words))


_DICTS = [Path("/usr/share/dict/american-english"), Path("/usr/share/dict/british-english")]


@pytest.mark.skipif(
    not all(p.is_file() for p in _DICTS), reason="the SCOWL word lists are not installed"
)
def test_the_near_english_list_matches_the_word_lists() -> None:
    english: set[str] = set()
    for path in _DICTS:
        english.update(path.read_text(encoding="utf-8", errors="ignore").split())
    shipped = [ln for ln in data_file("english_near.txt").read_text().splitlines() if ln[:1] != "#"]
    assert near_words(english) == shipped


# --- lazy loading and packaging


def test_importing_the_package_reads_no_data_file() -> None:
    code = (
        "import sys\n"
        "import physio_dsl.perception as p\n"
        "from physio_dsl.perception import examples, lexicon, spelling\n"
        "caches = (lexicon.lexicon, spelling._speller, examples.labelled_examples)\n"
        "assert all(c.cache_info().currsize == 0 for c in caches), 'read at import'\n"
        "assert 'physio_dsl.loader' not in sys.modules\n"
        "p.make_interpreter('rules').interpret('That was hard.')\n"
        "assert lexicon.lexicon.cache_info().currsize == 1\n"
        "assert spelling._speller.cache_info().currsize == 1\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_every_data_file_is_declared_package_data() -> None:
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    patterns = config["tool"]["setuptools"]["package-data"]["physio_dsl.perception"]
    files = [p.relative_to(PACKAGE).as_posix() for p in (PACKAGE / "data").iterdir()]
    assert {"data/lexicon.yaml", "data/english_near.txt", "data/pe_examples.csv"} <= set(files)
    for name in files:
        assert any(fnmatch.fnmatch(name, pat) for pat in patterns), name


# --- no tables in code


def _tables(source: str) -> list[str]:
    """Literal tables in ``source``: collections of more than 50 entries, calls given more
    than 50 arguments (``dict(a=1, ...)``), dicts built from ``**_many("a|b|c", ...)``
    spreads, word lists written as one string (more than 50 words or ``|``-separated entries
    and no sentence punctuation) and rows written as one (more than 50 lines, a CSV pasted
    in); docstrings and prose such as a prompt are not tables."""
    tree = ast.parse(source)
    docstrings = {
        id(node.value)
        for node in ast.walk(tree)
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)
    }
    found = []
    for node in ast.walk(tree):
        size = None
        if isinstance(node, ast.Dict):
            size = len(node.keys)
            spreads = [
                v
                for k, v in zip(node.keys, node.values)
                if k is None
                and isinstance(v, ast.Call)
                and v.args
                and isinstance(v.args[0], ast.Constant)
                and isinstance(v.args[0].value, str)
            ]
            if spreads:
                found.append(f"line {node.lineno}: a dict built from ** spreads of literals")
        elif isinstance(node, ast.List | ast.Tuple | ast.Set):
            size = len(node.elts)
        elif isinstance(node, ast.Call):
            size = len(node.args) + len(node.keywords)
        elif (
            isinstance(node, ast.Constant)
            and isinstance(node.value, str)
            and id(node) not in docstrings
        ):
            rows = len(node.value.splitlines())
            words = max(len(node.value.split()), len(node.value.split("|")))
            if rows > _MAX_TABLE:
                found.append(f"line {node.lineno}: a string of {rows} lines")
            elif words > _MAX_TABLE and not any(mark in node.value for mark in ".,;:?!"):
                found.append(f"line {node.lineno}: a string of {words} words")
        if size is not None and size > _MAX_TABLE:
            found.append(f"line {node.lineno}: a literal of {size} entries")
    return found


def test_the_table_finder_finds_tables() -> None:
    # The check below would pass vacuously if this one could not fail.
    assert _tables("X = {" + ", ".join(f"'w{i}': 1" for i in range(51)) + "}")
    assert _tables("X = frozenset({" + ", ".join(f"'w{i}'" for i in range(51)) + "})")
    assert _tables('X = {**_many("a|b", 5.0, "pain"), **_many("c", 6.0, "pain")}')
    assert _tables("X = ('" + " ".join(f"w{i}" for i in range(51)) + "').split()")
    assert _tables("X = _many('" + "|".join(f"w {i}" for i in range(51)) + "', 5.0, 'pain')")
    assert not _tables('"""' + " ".join(f"w{i}" for i in range(99)) + '"""\nX = (1, 2)')
    assert not _tables("PROMPT = '" + "A sentence of words. " * 20 + "'")
    assert not _tables("X = {'n': 1, **_score(rows)}")
    assert _tables("X = dict(" + ", ".join(f"w{i}=1" for i in range(51)) + ")")
    rows = "".join(f"w{i},{i}.5\\n" for i in range(51))
    assert _tables(f"ROWS = '{rows}'")
    assert not _tables(f"ROWS = '{rows.split('w50')[0]}'")


@pytest.mark.parametrize(
    "module", sorted(str(p.relative_to(PACKAGE)) for p in PACKAGE.rglob("*.py"))
)
def test_no_perception_module_holds_a_table(module: str) -> None:
    found = _tables((PACKAGE / module).read_text(encoding="utf-8"))
    assert not found, f"{module}: move the data to physio_dsl/perception/data/: {found}"
