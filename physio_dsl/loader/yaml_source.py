"""Safe YAML reading that remembers where every value came from.

Only plain YAML data is accepted: no object tags (``!!python/object`` and friends), no
duplicate keys, no anchors or aliases (they make "billion laughs" documents possible and
clinicians' plans do not need them), one document per file, at most 1 MiB.
"""

from __future__ import annotations

import hashlib
import re
import stat
from collections.abc import Iterator, Mapping
from pathlib import Path
from types import GeneratorType
from typing import Any, NamedTuple

import yaml
from yaml.events import AliasEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from ..errors import InvalidDocument, Problem
from .snapshot import remembered

__all__ = ["SourceDoc", "field_words", "read_yaml", "MAX_BYTES", "YAML_SUFFIXES"]

MAX_BYTES = 1 << 20
# What names a YAML file.
YAML_SUFFIXES = (".yaml", ".yml")
Loc = tuple[str | int, ...]
Places = Mapping[Loc, tuple[int, int]]
# A file read: its data, each value's and each key's (line, column), the digest of its bytes.
ParsedFile = tuple[Any, Places, Places, bytes]


def field_words(loc: Loc) -> str:
    """A place in a document as a message names it: keys joined by ``.``, list positions
    counted from 1 (``("blocks", 1)`` is ``blocks, item 2``; ``("space", 0, "path")`` is
    ``space, item 1, path``); ``-`` for the whole document."""
    parts: list[str] = []
    after_item = False
    for part in loc:
        if isinstance(part, int):
            parts.append(f"item {part + 1}")
            after_item = True
        elif parts and not after_item:
            parts[-1] += f".{part}"
        else:
            parts.append(str(part))
            after_item = False
    return ", ".join(parts) or "-"


class SourceDoc(NamedTuple):
    """A parsed YAML file: its data plus the (line, col) of every value and mapping key.

    A named tuple, not a dataclass, as the loader's other records on validate's path: a
    dataclass compiles its methods when its class is made, at every start of every command
    (the figures: docs/architecture.md, "How ``physio validate`` starts").
    """

    path: Path
    display: str
    data: Any
    positions: Places
    key_positions: Places
    digest: bytes = b""
    """Digest of the file's bytes (empty for a document not read from a file)."""

    def problem(self, loc: Loc, message: str, *, at_key: bool = False) -> Problem:
        """A problem at ``loc`` (or its nearest existing ancestor)."""
        line, col = self.position(loc, at_key=at_key)
        return Problem(self.display, line, col, field_words(loc), message)

    def position(self, loc: Loc, *, at_key: bool = False) -> tuple[int, int]:
        """(line, col) of ``loc``, falling back to the closest enclosing value."""
        if at_key and loc in self.key_positions:
            return self.key_positions[loc]
        probe = tuple(loc)
        while probe:
            if probe in self.positions:
                return self.positions[probe]
            probe = probe[:-1]
        return self.positions.get((), (1, 1))


_TAG_WORDS = {
    "timestamp": "a date",
    "int": "a whole number",
    "float": "a number",
    "bool": "true or false",
    "binary": "binary data",
}


class _PlainData:
    """Constructor checks shared by both parsers: no duplicate keys, hashable keys, and a
    value pyyaml cannot convert (``2026-13-45``, ``!!int x``) is a positioned problem."""

    def construct_object(self, node: Node, deep: bool = False) -> Any:
        try:
            return super().construct_object(node, deep=deep)  # type: ignore[misc]
        except (ValueError, TypeError, OverflowError) as exc:
            kind = str(node.tag).rsplit(":", 1)[-1]
            what = _TAG_WORDS.get(kind, f"a {kind} value")
            hint = " (put it in quotes to keep it as text)" if kind == "timestamp" else ""
            shown = repr(node.value) if isinstance(node, ScalarNode) else "this value"
            if len(shown) > 60:
                shown = shown[:57] + "..."
            raise yaml.constructor.ConstructorError(
                None, None, f"cannot read {shown} as {what}: {exc}{hint}", node.start_mark
            ) from None

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict[Any, Any]:
        seen: dict[Any, int] = {}
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=True)  # type: ignore[attr-defined]
            try:
                hash(key)
            except TypeError:
                raise yaml.constructor.ConstructorError(
                    None, None, "a mapping key must be a plain value", key_node.start_mark
                ) from None
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None,
                    None,
                    f"duplicate key '{key}' (first given on line {seen[key]})",
                    key_node.start_mark,
                )
            seen[key] = key_node.start_mark.line + 1
        return super().construct_mapping(node, deep=deep)  # type: ignore[misc,no-any-return]


class _SafeLoader(_PlainData, yaml.SafeLoader):
    """The reference parser (pure Python): rejects duplicate keys and aliases."""

    def compose_node(self, parent: Node | None, index: Any) -> Node | None:
        if self.check_event(AliasEvent):
            event = self.peek_event()
            raise yaml.composer.ComposerError(
                None,
                None,
                "anchors and aliases (&name / *name) are not supported; write the value out",
                event.start_mark,
            )
        return super().compose_node(parent, index)  # type: ignore[no-any-return]


_TAG = "tag:yaml.org,2002:"
_STR, _SEQ, _MAP = f"{_TAG}str", f"{_TAG}seq", f"{_TAG}map"


class _RememberedTags:
    """The tag of each plain scalar's text, remembered across documents: libyaml asks the
    resolver once per scalar, and a resolver without path resolvers (the safe loader's)
    decides a plain scalar's tag from its text alone (a quoted one is a string)."""

    _tags: dict[str, str] = {}

    def resolve(self, kind: Any, value: str, implicit: tuple[bool, bool]) -> str:
        if kind is not ScalarNode or self.yaml_path_resolvers:  # type: ignore[attr-defined]
            return super().resolve(kind, value, implicit)  # type: ignore[misc,no-any-return]
        if not implicit[0]:
            return _STR
        tag = self._tags.get(value)
        if tag is None:
            if len(self._tags) >= _TAGS_KEPT:
                self._tags.clear()
            tag = self._tags[value] = super().resolve(kind, value, implicit)  # type: ignore[misc]
        return tag


_TAGS_KEPT = 4096

# libyaml's parser when PyYAML was built with it (aliases are caught after composing).
_CLoader: Any = getattr(yaml, "CSafeLoader", None)
_FastLoader: Any = (
    type("_FastLoader", (_RememberedTags, _PlainData, _CLoader), {})
    if _CLoader is not None
    else None
)


def _line_col(text: str, offset: int) -> tuple[int, int]:
    before = text[:offset]
    line = before.count("\n") + 1
    col = offset - (before.rfind("\n") + 1) + 1
    return line, col


# What pyyaml's parser found where a mapping or list should have ended, in words.
_FOUND = {
    "'<block mapping start>'": "keys of one mapping must start in the same column",
    "'<block sequence start>'": "items of one list must start in the same column",
    "'<scalar>'": (
        "lines that belong together (keys of one mapping, lines of one text) must start in "
        "the same column"
    ),
}


def _indentation_problem(text: str, exc: yaml.MarkedYAMLError) -> tuple[int, int, str] | None:
    """The common indentation slips, in words: (line, col, message), or None.

    pyyaml reports a key or list item indented more or less than its siblings as "expected
    <block end>, but found ..." (or, after a plain value, "mapping values are not allowed
    here" at the colon): say which line is indented differently and how the lines above
    it are indented.
    """
    mark = exc.problem_mark
    problem = exc.problem or ""
    if mark is None:
        return None
    lines = text.splitlines()
    if not 0 <= mark.line < len(lines):
        return None
    line_text = lines[mark.line]
    indent = len(line_text) - len(line_text.lstrip(" "))
    scanner = problem.startswith("mapping values are not allowed here")
    if scanner:
        # After ``name: x``, a more indented ``title: y`` continues the text "x title": the
        # colon is then the first one on its line.
        if ":" in line_text[indent : mark.column] or line_text[indent:].startswith("- "):
            return None
        hint = _FOUND["'<block mapping start>'"] + " (and text holding ': ' must be in quotes)"
    else:
        found = problem.rsplit("but found ", 1)[-1]
        if not (
            problem.startswith(("expected <block end>, but found", "expected '<document start>'"))
            and found in _FOUND
            and mark.column == indent
        ):
            return None
        context = exc.context_mark
        if context is not None and context.column == indent:
            return None  # lined up with its mapping: not an indentation slip
        hint = _FOUND[found]
    above = _lines_above(lines, mark.line)
    if not above or above[0][1] == indent + 1:
        return None  # lined up with the line above: some other mistake
    if scanner and lines[above[0][0] - 1].lstrip(" ").startswith("- "):
        return None  # text of a list item continued: perhaps its ':' is missing
    shown = [f"line {n} in column {c}" for n, c in _around(above, indent + 1)]
    message = (
        f"line {mark.line + 1} is indented differently from the lines above it: it starts in "
        f"column {indent + 1}, {' and '.join(shown)}; {hint}"
    )
    return mark.line + 1, indent + 1, message


def _lines_above(lines: list[str], index: int) -> list[tuple[int, int]]:
    """(line, column) of the lines above ``index`` that start further left each time: the
    line just above, the one it is nested in, and so on up to column 1."""
    out: list[tuple[int, int]] = []
    for i in range(index - 1, -1, -1):
        stripped = lines[i].lstrip(" ")
        if not stripped or stripped.startswith("#") or stripped.startswith("\t"):
            continue
        col = len(lines[i]) - len(stripped) + 1
        if not out or col < out[-1][1]:
            out.append((i + 1, col))
            if col == 1:
                break
    return out


def _around(above: list[tuple[int, int]], col: int) -> list[tuple[int, int]]:
    """The lines above whose columns are nearest to ``col`` on either side."""
    right = [a for a in above if a[1] > col]
    left = [a for a in above if a[1] < col]
    return right[-1:] + left[:1]


def _tab_problem(text: str, exc: yaml.MarkedYAMLError) -> tuple[int, int, str] | None:
    """A tab in a line's indentation (YAML indents with spaces only)."""
    mark = exc.problem_mark
    if mark is None or "found character '\\t'" not in (exc.problem or ""):
        return None
    lines = text.splitlines()
    if not 0 <= mark.line < len(lines) or lines[mark.line][: mark.column].strip(" \t"):
        return None
    return (
        mark.line + 1,
        mark.column + 1,
        f"line {mark.line + 1} is indented with a tab; YAML indents with spaces only",
    )


# Patterns for a YAML error's message, compiled (and cached by re) when one is reported.
# A line that names a field: its indentation, any list dashes, and the key before ': '.
_KEY_LINE = r"^(?P<indent> *)(?:- +)*(?P<key>[A-Za-z_][\w-]*) *:(?: |$)"
# A field written without its colon: ``sets_per_block 3`` (one name, then a value).
_NO_COLON = r"^(?P<indent> *)(?:- +)*(?P<key>[A-Za-z_][\w-]*) +(?P<value>[^\s#:][^#:]*?) *(?:#.*)?$"


def _line_key(line: str) -> tuple[int, str] | None:
    """(column of the key, the key) of a ``key: ...`` line, or None."""
    match = re.match(_KEY_LINE, line)
    return (match.start("key"), match.group("key")) if match else None


def _field_at(lines: list[str], index: int, key: str | None = None, parents: bool = True) -> str:
    """The field a YAML problem on line ``index`` (0-based) belongs to, as ``safety.max_reps``:
    the key written on that line (or ``key``) under the keys it is indented beneath, or for
    a list item the field holding the list. ``parents=False`` names the line's own key only
    (a line indented by mistake has no certain parent). ``-`` when no field is named."""
    line = lines[index] if 0 <= index < len(lines) else ""
    stripped = line.lstrip(" ")
    path: list[str] = []
    if key is None:
        found = _line_key(line)
        if found is not None:
            col, key = found
        elif stripped.startswith("- "):
            col, parents = len(line) - len(stripped), True  # a list item: the list's field
        else:
            return "-"
    else:
        col = len(line) - len(line.lstrip(" -"))
    if key is not None:
        path.append(key)
    for i in range(index - 1, -1, -1) if parents else ():
        if col == 0:
            break
        text = lines[i].lstrip(" ")
        above = _line_key(lines[i])
        indent = len(lines[i]) - len(text)
        if text and not text.startswith("#") and above is not None and indent < col:
            path.insert(0, above[1])
            col = indent
    return ".".join(path) or "-"


def _text_owner(lines: list[str], index: int, col: int) -> str:
    """The field whose text holds the ': ' at line ``index``, column ``col`` (0-based): the
    key before it on that line (``title: Strength: bands``), or the key whose text runs on
    to that line (``title:`` then ``Strength`` then ``bands: resistive``)."""
    own = _line_key(lines[index])
    if own is not None and lines[index].index(":", own[0]) < col:
        return _field_at(lines, index)
    indent = len(lines[index]) - len(lines[index].lstrip(" "))
    for i in range(index - 1, -1, -1):
        text = lines[i].strip()
        if not text or text.startswith("#"):
            continue
        found = _line_key(lines[i])
        if found is not None and len(lines[i]) - len(lines[i].lstrip(" ")) < indent:
            return _field_at(lines, i)
        if found is not None:
            break
    return "-"


def _in_key_position(lines: list[str], index: int) -> bool:
    """Whether line ``index`` reads ``name value`` where a key belongs: just below a sibling
    key or an opened mapping (``safety:``), not inside a text running on from above."""
    line = lines[index]
    if re.match(_NO_COLON, line) is None:
        return False
    indent = len(line) - len(line.lstrip(" "))
    for i in range(index - 1, -1, -1):
        text = lines[i].strip()
        if not text or text.startswith("#"):
            continue
        found = _line_key(lines[i])
        if found is None:
            return False
        col = len(lines[i]) - len(lines[i].lstrip(" "))
        opened = lines[i].split("#", 1)[0].rstrip().endswith(":")
        return col == indent or (col < indent and opened)
    return indent == 0


def _missing_colon(text: str, exc: yaml.MarkedYAMLError) -> tuple[int, int, str, str] | None:
    """A field written without its ':' (``sets_per_block 3``): (line, col, field, message)
    at the line where the colon is missing, with the fix. pyyaml notices only on the next
    line ("while scanning a simple key: could not find expected ':'")."""
    lines = text.splitlines()
    problem = exc.problem or ""
    if "could not find expected ':'" in problem and exc.context_mark is not None:
        index, col = exc.context_mark.line, exc.context_mark.column
    elif problem.startswith("mapping values are not allowed here") and exc.problem_mark:
        # A nested ``min_reps 3`` runs on into the next line's key as one text: the colon
        # is missing on the line above the one pyyaml names.
        above = [i for i in range(exc.problem_mark.line) if lines[i].strip()]
        if not above or not _in_key_position(lines, above[-1]):
            return None
        index, col = above[-1], 0
    else:
        return None
    if not 0 <= index < len(lines):
        return None
    line = lines[index]
    match = re.match(_NO_COLON, line)
    if match is None:
        return (
            index + 1,
            col + 1,
            "-",
            f"line {index + 1} ('{line.strip()}') has no ':'; a field is written as name: value",
        )
    key, value = match.group("key"), match.group("value")
    return (
        index + 1,
        match.end("key") + 1,
        _field_at(lines, index, key),
        f"the ':' after '{key}' is missing on line {index + 1}; write {key}: {value}",
    )


_FLOW = {"sequence": ("list", "[", "]"), "mapping": ("mapping", "{", "}")}


def _unclosed_flow(text: str, exc: yaml.MarkedYAMLError) -> tuple[int, int, str, str] | None:
    """A ``[`` or ``{`` never closed: (line, col, field, message) where it was opened
    (pyyaml names the line where it gave up, often the next field's)."""
    context, mark = exc.context or "", exc.context_mark
    kind = context.removeprefix("while parsing a flow ")
    if mark is None or kind not in _FLOW or not (exc.problem or "").startswith("expected ','"):
        return None
    what, opening, closing = _FLOW[kind]
    lines = text.splitlines()
    return (
        mark.line + 1,
        mark.column + 1,
        _field_at(lines, mark.line),
        f"the {what} opened with '{opening}' on line {mark.line + 1} is not closed: end it "
        f"with '{closing}' (or separate its items with ',')",
    )


_PERCENT_TOKEN = re.compile(r"%(\d+(?:\.\d+)?)")


def _token_start(text: str, exc: yaml.MarkedYAMLError) -> tuple[int, int, str, str] | None:
    """A value starting with a character YAML reserves (``%20``, ``@x``, a backquote):
    (line, col, field, message) with the value to write instead."""
    mark = exc.problem_mark
    problem = exc.problem or ""
    if mark is None or "that cannot start any token" not in problem:
        return None
    lines = text.splitlines()
    if not 0 <= mark.line < len(lines):
        return None
    line = lines[mark.line]
    token = re.split(r"[\s,\]}#]", line[mark.column :], maxsplit=1)[0]
    field = _field_at(lines, mark.line)
    key = field.rsplit(".", 1)[-1]
    percent = _PERCENT_TOKEN.fullmatch(token)
    if percent is not None:
        fixed = f'"{percent.group(1)}%"'
        message = f"'{token}' is not a value: a percentage is written number first, in quotes"
    else:
        fixed = f'"{token}"'
        message = f"a value cannot start with '{token[:1]}': put it in quotes"
    fix = f"write {key}: {fixed}" if field != "-" and line.lstrip(" -").startswith(key) else ""
    return mark.line + 1, mark.column + 1, field, f"{message}; {fix or f'write {fixed}'}"


def _yaml_problem(display: str, text: str, exc: yaml.YAMLError) -> Problem:
    if isinstance(exc, yaml.MarkedYAMLError):
        lines = text.splitlines()
        slip = _indentation_problem(text, exc)
        if slip is not None:
            field = _field_at(lines, slip[0] - 1, parents=False)
            return Problem(display, slip[0], slip[1], field, slip[2])
        tab = _tab_problem(text, exc)
        if tab is not None:
            untabbed = [ln.replace("\t", " ") for ln in lines]
            field = _field_at(untabbed, tab[0] - 1, parents=False)
            return Problem(display, tab[0], tab[1], field, f"YAML syntax error: {tab[2]}")
        written = _missing_colon(text, exc) or _token_start(text, exc) or _unclosed_flow(text, exc)
        if written is not None:
            line, col, field, message = written
            return Problem(display, line, col, field, f"YAML syntax error: {message}")
        mark = exc.problem_mark or exc.context_mark
        line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
        problem = exc.problem or exc.context or "invalid YAML"
        if "could not determine a constructor for the tag" in problem:
            tag = problem.split("tag", 1)[1].strip().strip("'")
            tag = tag.replace("tag:yaml.org,2002:", "!!")
            problem = f"the YAML tag {tag} is not allowed: only plain data (no object tags)"
        elif exc.context and "expected a single document" in exc.context:
            problem = "the file holds more than one YAML document ('---'); keep one per file"
        elif exc.context and exc.problem and "duplicate" not in problem:
            problem = f"{exc.context}: {exc.problem}"
        if not isinstance(exc, yaml.constructor.ConstructorError | yaml.composer.ComposerError):
            problem = f"YAML syntax error: {problem}"
        if problem.endswith("mapping values are not allowed here"):
            field = _text_owner(lines, line - 1, col - 1)
            if field != "-":
                problem += " (text holding ': ' must be in quotes)"
        else:
            field = _field_at(lines, line - 1)
        return Problem(display, line, col, field, problem)
    if isinstance(exc, yaml.reader.ReaderError):
        line, col = _line_col(text, int(exc.position))
        return Problem(
            display, line, col, "-", "the file contains a control character YAML does not allow"
        )
    return Problem(display, 1, 1, "-", f"YAML error: {exc}")


def _fail(display: str, message: str, line: int = 1, col: int = 1) -> InvalidDocument:
    return InvalidDocument([Problem(display, line, col, "-", message)])


def _unreadable(display: str, exc: OSError) -> InvalidDocument:
    if isinstance(exc, FileNotFoundError):
        return _fail(display, "file not found")
    return _fail(display, f"cannot read the file: {exc.strerror or exc}")


def read_yaml(path: Path, display: str | None = None) -> SourceDoc:
    """Read and parse one YAML file, raising :class:`InvalidDocument` on any problem (once
    per file inside a :func:`~.snapshot.snapshot`, whatever path names it)."""
    shown = display or str(path)
    # By the path as written, then by the file: a run names the same files many times.
    key = ("read_yaml", str(path))
    data, positions, key_positions, digest = remembered(key, lambda: _read_file(path, shown))
    return SourceDoc(path, shown, data, positions, key_positions, digest)


def _read_file(path: Path, shown: str) -> ParsedFile:
    try:
        found = path.stat()
    except OSError as exc:
        raise _unreadable(shown, exc) from None
    if stat.S_ISDIR(found.st_mode):
        raise _fail(shown, "this is a folder, not a YAML file")
    key = ("read_yaml", found.st_dev, found.st_ino)
    return remembered(key, lambda: _read(path, shown))


def _read(path: Path, shown: str) -> ParsedFile:
    """The parsed data, positions and digest of the bytes of the file ``path``."""
    try:
        raw = path.read_bytes()
    except OSError as exc:
        raise _unreadable(shown, exc) from None
    if len(raw) > MAX_BYTES:
        raise _fail(shown, f"the file is larger than {MAX_BYTES // 1024} KiB")
    if b"\x00" in raw:
        raise _fail(shown, "this is not a text file (it contains binary data)")
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise _fail(
            shown, f"the file is not UTF-8 text (bad byte at offset {exc.start})", line
        ) from None
    if not text.strip() or all(
        not ln.strip() or ln.lstrip().startswith("#") for ln in text.splitlines()
    ):
        raise _fail(shown, "the file is empty (expected a YAML mapping with a 'kind:' field)")
    digest = hashlib.blake2b(raw, digest_size=20).digest()
    parsed = _PARSED.get(digest)
    if parsed is None:
        parsed = _parse_fast(text) or _parse(text, shown)
        if len(_PARSED) >= _CACHE_SIZE:
            del _PARSED[next(iter(_PARSED))]
        _PARSED[digest] = parsed
    return (*parsed, digest)


_Parsed = tuple[Any, Places, Places]

# Digest of the file's bytes -> parsed data and positions: a plan, its policies and
# ``physio validate`` read the same patient and pattern files many times. Keyed by content,
# so an edited file is parsed again; the data is shared, and nothing modifies it.
_PARSED: dict[bytes, _Parsed] = {}
_CACHE_SIZE = 256
# Deeper documents go to the reference parser, which reports when they are too deep.
_FAST_DEPTH = 64


def _parse_fast(text: str) -> _Parsed | None:
    """Parse with libyaml; None when the document is not plainly valid.

    Anything unusual (a YAML error, an alias, deep nesting, a merge key, a tagged list or
    mapping) goes to :func:`_parse`, the reference parser, so every problem is reported
    exactly as it would be without libyaml.
    """
    if _FastLoader is None or "\t" in text:
        return None  # libyaml accepts tabs as separators where PyYAML's parser does not
    loader = _FastLoader(text)
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        data = _PlainDocument(loader).value(node, ())
    except (yaml.YAMLError, RecursionError, _NotPlain):
        return None
    finally:
        loader.dispose()
    places = _NodePlaces(node, data)
    return data, _Positions(places, 0), _Positions(places, 1)


_KEY_TAGS_ASIDE = (f"{_TAG}merge", f"{_TAG}value")  # keys pyyaml rewrites before it builds


class _NotPlain(Exception):
    """The document holds something the reference parser must decide."""


class _PlainDocument:
    """One walk of libyaml's nodes that builds each value as pyyaml's safe constructor does
    (the same values); the places of values and keys are found later, if asked for."""

    def __init__(self, loader: Any) -> None:
        self.loader = loader
        self.constructors: dict[str, Any] = loader.yaml_constructors
        self.seen: set[int] = set()

    def value(self, node: Node, loc: Loc) -> Any:
        """The value of ``node``, found at ``loc``.

        Raises:
            _NotPlain: at a node reached twice (an alias), nesting deeper than
                :data:`_FAST_DEPTH`, a list or mapping with a tag of its own, a key that is
                not a scalar, is repeated, or is a merge (``<<``) or ``=`` key, or a scalar
                the safe constructor does not build plainly (an unknown tag, a bad value).
        """
        seen = self.seen
        if id(node) in seen or len(loc) > _FAST_DEPTH:
            raise _NotPlain
        seen.add(id(node))
        if type(node) is ScalarNode:
            return node.value if node.tag == _STR else self.scalar(node)
        if type(node) is SequenceNode and node.tag == _SEQ:
            return [self.value(item, (*loc, i)) for i, item in enumerate(node.value)]
        if not (type(node) is MappingNode and node.tag == _MAP):
            raise _NotPlain
        data: dict[Any, Any] = {}
        for key_node, value_node in node.value:
            if type(key_node) is not ScalarNode or id(key_node) in seen:
                raise _NotPlain
            seen.add(id(key_node))
            tag = key_node.tag
            key = key_node.value if tag == _STR else self.scalar(key_node)
            if key in data or tag in _KEY_TAGS_ASIDE:
                raise _NotPlain
            if type(value_node) is ScalarNode and id(value_node) not in seen:
                # Most values are scalars: built here, without a call of their own.
                seen.add(id(value_node))
                tag = value_node.tag
                data[key] = value_node.value if tag == _STR else self.scalar(value_node)
            else:
                data[key] = self.value(value_node, (*loc, key))
        return data

    def scalar(self, node: ScalarNode) -> Any:
        """What the safe constructor builds of a scalar that is not plain text."""
        construct = self.constructors.get(node.tag)
        if construct is None:
            raise _NotPlain
        try:
            built = construct(self.loader, node)
        except (ValueError, TypeError, OverflowError, yaml.YAMLError):
            raise _NotPlain from None  # the reference parser reports it, positioned
        if isinstance(built, GeneratorType):
            raise _NotPlain  # a collection's constructor (``!!map x``): not a scalar's
        return built


class _NodePlaces:
    """Where each value and key of a document starts, read off its nodes when first asked:
    most documents are valid, and nothing asks (recording them as the documents were built
    cost ``physio validate`` 7 M instructions, nearly 1% of its start)."""

    __slots__ = ("_node", "_data", "_tables")

    def __init__(self, node: Node, data: Any) -> None:
        self._node: Node | None = node
        self._data = data
        self._tables: tuple[dict[Loc, tuple[int, int]], dict[Loc, tuple[int, int]]] | None = None

    def tables(self) -> tuple[dict[Loc, tuple[int, int]], dict[Loc, tuple[int, int]]]:
        """(values' places, keys' places), found once."""
        if self._tables is None:
            values: dict[Loc, tuple[int, int]] = {}
            keys: dict[Loc, tuple[int, int]] = {}
            assert self._node is not None
            _record_positions(self._node, self._data, (), values, keys)
            self._tables = (values, keys)
            self._node = self._data = None  # the nodes are not needed again
        return self._tables


class _Positions(Mapping[Loc, tuple[int, int]]):
    """The (line, col) of a document's values (``which`` 0) or keys (1), by location."""

    __slots__ = ("_places", "_which")

    def __init__(self, places: _NodePlaces, which: int) -> None:
        self._places = places
        self._which = which

    def __getitem__(self, loc: Loc) -> tuple[int, int]:
        return self._places.tables()[self._which][loc]

    def __iter__(self) -> Iterator[Loc]:
        return iter(self._places.tables()[self._which])

    def __len__(self) -> int:
        return len(self._places.tables()[self._which])


def _parse(text: str, shown: str) -> _Parsed:
    loader = _SafeLoader(text)
    try:
        node = loader.get_single_node()  # type: ignore[no-untyped-call]
        if node is None:
            raise _fail(shown, "the file is empty (expected a YAML mapping with a 'kind:' field)")
        data = loader.construct_document(node)  # type: ignore[no-untyped-call]
        positions: dict[Loc, tuple[int, int]] = {}
        key_positions: dict[Loc, tuple[int, int]] = {}
        _record_positions(node, data, (), positions, key_positions)
    except yaml.YAMLError as exc:
        raise InvalidDocument([_yaml_problem(shown, text, exc)]) from None
    except RecursionError:
        raise _fail(shown, "the document is nested too deeply") from None
    finally:
        loader.dispose()  # type: ignore[no-untyped-call]
    return data, positions, key_positions


def _record_positions(
    node: Node,
    data: Any,
    loc: Loc,
    positions: dict[Loc, tuple[int, int]],
    key_positions: dict[Loc, tuple[int, int]],
) -> None:
    """Record the (line, col) of every value and key of a document built from ``node``."""
    positions[loc] = (node.start_mark.line + 1, node.start_mark.column + 1)
    if isinstance(node, MappingNode) and isinstance(data, dict):
        for (key_node, value_node), key in zip(node.value, data.keys(), strict=False):
            child = (*loc, key)
            key_positions[child] = (key_node.start_mark.line + 1, key_node.start_mark.column + 1)
            _record_positions(value_node, data[key], child, positions, key_positions)
    elif isinstance(node, SequenceNode) and isinstance(data, list):
        for i, (item_node, item) in enumerate(zip(node.value, data, strict=False)):
            _record_positions(item_node, item, (*loc, i), positions, key_positions)
