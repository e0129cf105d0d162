"""Reading and writing mrrt's files as plain Python values.

Scenarios are JSON or YAML (``.yaml``/``.yml``; anything else is read as JSON), results are
JSON. This module knows file formats and nothing about planning: it turns a path into a dict
(or a dict into a file) and reports every failure as a :class:`DocumentError` whose message
starts with the path. :mod:`mrrt.api` builds scenarios and results on top of it and raises
them as :class:`mrrt.ScenarioError`.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import stat
import tempfile
import threading
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Union

import yaml

PathLike = Union[str, "os.PathLike[str]"]

YAML_SUFFIXES = (".yaml", ".yml")


class DocumentError(ValueError):
    """A file could not be read, parsed or written. The message reads ``path: what went wrong``."""


def is_yaml(path: PathLike) -> bool:
    """Whether ``path`` is read and written as YAML (by its suffix)."""
    return Path(path).suffix.lower() in YAML_SUFFIXES


#: The largest file :func:`read_document` reads (a result with a big tree is a few MB).
MAX_DOCUMENT_BYTES = 512 * 1024 * 1024

#: How deeply lists and mappings may nest in a document (mrrt's own files nest 6 deep at most).
MAX_DEPTH = 64

_NESTED = f"lists and mappings nested more than {MAX_DEPTH} deep"


class _StrictLoader(yaml.SafeLoader):
    """YAML as mrrt reads it: no aliases (``*name``: a few bytes could expand into gigabytes),
    no key given twice in one mapping (the second would silently win), nothing nested more
    than :data:`MAX_DEPTH` deep (the scanner's cost grows with the square of the depth of
    ``[[[...]]]``), and numbers written as YAML 1.2 writes them (``1e-3`` is a number, which
    YAML 1.1 reads as text)."""

    def __init__(self, stream: Any) -> None:
        super().__init__(stream)
        self._depth = 0

    def fetch_flow_collection_start(self, token_class: Any) -> None:
        if self.flow_level >= MAX_DEPTH:
            raise yaml.scanner.ScannerError(None, None, _NESTED, self.get_mark())
        super().fetch_flow_collection_start(token_class)

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(
                None, None, "an alias (*name); write the value out instead", mark
            )
        if self._depth >= MAX_DEPTH:
            raise yaml.composer.ComposerError(None, None, _NESTED, self.peek_event().start_mark)
        self._depth += 1
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: Any, deep: bool = False) -> Any:
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)):
                continue
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"the key {key!r} given twice", key_node.start_mark
                )
            seen.add(key)
        return super().construct_mapping(node, deep)


class _Dumper(yaml.SafeDumper):
    """YAML as mrrt writes it: text that :class:`_StrictLoader` would read as a number
    (``1e5``) is quoted, so that it reads back as the same text."""


# YAML 1.2 numbers with an exponent and no point (``1e-3``, ``2E5``), which YAML 1.1 (and so
# PyYAML) reads as text.
for _cls in (_StrictLoader, _Dumper):
    _cls.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9][0-9_]*)(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"),
    )


class DuplicateKey(ValueError):
    """A JSON object with a key given twice."""


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise DuplicateKey(k)
        out[k] = v
    return out


def shown(path: PathLike) -> str:
    """``path`` as an error message shows it: on one line, control characters escaped."""
    text = os.fspath(path)
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def check_input(path: PathLike) -> os.stat_result:
    """Check that ``path`` names a regular file mrrt may read whole: not a directory, a device
    or a pipe (which could block or never end), and at most :data:`MAX_DOCUMENT_BYTES`."""
    p = Path(path)
    try:
        info = p.stat()
    except FileNotFoundError:
        raise DocumentError(f"{shown(p)}: no such file") from None
    except OSError as e:
        raise DocumentError(f"{shown(p)}: cannot read ({e.strerror or e})") from None
    if stat.S_ISDIR(info.st_mode):
        raise DocumentError(f"{shown(p)}: is a directory, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise DocumentError(f"{shown(p)}: not a regular file (a device or a pipe); name a file")
    if info.st_size > MAX_DOCUMENT_BYTES:
        raise DocumentError(
            f"{shown(p)}: {info.st_size:,} bytes, more than the {MAX_DOCUMENT_BYTES:,} a "
            "scenario, map, result or log file may hold"
        )
    return info


def read_text(path: PathLike) -> str:
    """The UTF-8 text of the file at ``path`` (checked by :func:`check_input`), without a
    leading byte-order mark."""
    p = Path(path)
    check_input(p)
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as e:
        raise DocumentError(f"{shown(p)}: not UTF-8 text (byte {e.start})") from None
    except OSError as e:
        raise DocumentError(f"{shown(p)}: cannot read ({e.strerror or e})") from None
    return text[1:] if text.startswith("\ufeff") else text


def read_document(path: PathLike) -> Any:
    """Parse the JSON or YAML file at ``path`` into Python values."""
    p = Path(path)
    text = read_text(p)
    if is_yaml(p):
        try:
            return yaml.load(text, Loader=_StrictLoader)
        except yaml.YAMLError as e:
            raise DocumentError(f"{shown(p)}: not valid YAML ({_yaml_problem(e)})") from None
        except RecursionError:
            raise DocumentError(f"{shown(p)}: not valid YAML (nested too deeply)") from None
        except ValueError as e:  # a tag's value it cannot be (`!!int abc`), an int too long
            raise DocumentError(f"{shown(p)}: not valid YAML ({_value_problem(e)})") from None
    try:
        data = json.loads(text, object_pairs_hook=_no_duplicates)
    except DuplicateKey as e:
        raise DocumentError(
            f"{shown(p)}: the key {e.args[0]!r} is given twice in one object (give each key once)"
        ) from None
    except json.JSONDecodeError as e:
        raise DocumentError(
            f"{shown(p)}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})"
        ) from None
    except RecursionError:
        raise DocumentError(f"{shown(p)}: not valid JSON (nested too deeply)") from None
    except ValueError as e:  # an integer of more digits than Python converts
        raise DocumentError(f"{shown(p)}: not valid JSON ({_value_problem(e)})") from None
    if _nested_deeper(data, MAX_DEPTH):
        raise DocumentError(f"{shown(p)}: not an mrrt file ({_NESTED})")
    return data


def _value_problem(e: ValueError) -> str:
    """A parser's ValueError in a few words (Python's advice on its own limits left out)."""
    return shown(str(e).split("; use sys.", 1)[0])


def _nested_deeper(value: Any, limit: int) -> bool:
    """Whether lists and dicts nest more than ``limit`` deep in ``value`` (without recursion,
    visiting each container once)."""
    level = [value] if isinstance(value, (list, dict)) else []
    depth = 0
    while level:
        depth += 1
        if depth > limit:
            return True
        inner = []
        for v in level:
            for c in v.values() if isinstance(v, dict) else v:
                if isinstance(c, (list, dict)):
                    inner.append(c)
        level = inner
    return False


def _yaml_problem(e: yaml.YAMLError) -> str:
    mark = getattr(e, "problem_mark", None)
    problem = getattr(e, "problem", None) or str(e).splitlines()[0]
    if mark is not None:
        return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return problem


def scenario_text(data: Any, path: PathLike) -> str:
    """A scenario dict as the text of a file at ``path``: YAML or indented JSON."""
    if is_yaml(path):
        return yaml.dump(data, Dumper=_Dumper, sort_keys=False, default_flow_style=None, width=100)
    return _json_with_flat_leaves(data) + "\n"


def _json_with_flat_leaves(data: Any, indent: str = "  ") -> str:
    """Indented JSON in which each innermost list of numbers stays on one line. Strings are
    written by :func:`json.dumps` as they are, so they read back exactly."""

    def text(value: Any, pad: str) -> str:
        if isinstance(value, dict) and value:
            inner = pad + indent
            items = [f"{inner}{json.dumps(str(k))}: {text(v, inner)}" for k, v in value.items()]
            return "{\n" + ",\n".join(items) + "\n" + pad + "}"
        if isinstance(value, (list, tuple)) and value:
            if all(_is_number(v) for v in value):
                return "[" + ", ".join(json.dumps(v, allow_nan=False) for v in value) + "]"
            inner = pad + indent
            return "[\n" + ",\n".join(inner + text(v, inner) for v in value) + "\n" + pad + "]"
        return json.dumps(value, allow_nan=False)

    return text(data, "")


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def write_text(path: PathLike, text: str) -> Path:
    """Write ``text`` to ``path``, creating missing parent directories. The text goes to a
    temporary file beside it, flushed to disk, then renamed over ``path``: a file that was there
    is replaced whole or not at all (a full disk leaves it as it was, and no temporary file).
    A path that is not a regular file (``/dev/null``, ``/dev/full``) is written in place, and
    its errors reported all the same."""
    return write_bytes(path, text.encode("utf-8"))


_TEMPORARY: set[str] = set()
_TEMPORARY_LOCK = threading.Lock()


def remove_temporaries() -> None:
    """Remove the temporary files of writes still under way (a process ending at once, on
    Ctrl-C or at its wall-clock limit, leaves none behind)."""
    with _TEMPORARY_LOCK:
        left = list(_TEMPORARY)
    for tmp in left:
        with contextlib.suppress(OSError):
            os.unlink(tmp)


def write_bytes(path: PathLike, data: bytes | Sequence[bytes]) -> Path:
    """Write ``data`` (bytes, or a list of pieces written one after another) to ``path`` as
    :func:`write_text` does."""
    pieces = [data] if isinstance(data, (bytes, bytearray, memoryview)) else list(data)
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        if p.exists() and not p.is_file():
            with open(p, "wb") as f:
                for piece in pieces:
                    f.write(piece)
                f.flush()
            return p
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
        with _TEMPORARY_LOCK:
            _TEMPORARY.add(tmp)
        try:
            with os.fdopen(fd, "wb") as f:
                for piece in pieces:
                    f.write(piece)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, p)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
        finally:
            with _TEMPORARY_LOCK:
                _TEMPORARY.discard(tmp)
    except OSError as e:
        raise DocumentError(f"{p}: cannot write ({e.strerror or e})") from None
    return p


def save_figure(fig: Any, path: PathLike, dpi: float) -> Path:
    """Render a matplotlib figure in memory, in the format its suffix names (png without
    one), and write it as :func:`write_bytes` does."""
    import io as _bytes

    suffix = Path(path).suffix.lstrip(".").lower() or "png"
    buffer = _bytes.BytesIO()
    fig.savefig(buffer, format=suffix, dpi=dpi)
    return write_bytes(path, buffer.getvalue())


def prepare_folder(path: PathLike) -> Path:
    """Check that ``path`` is, or can become, a folder to write into, before a long job."""
    p = Path(path)
    if p.exists() and not p.is_dir():
        raise DocumentError(f"{p}: is a file; --out names a folder to write into")
    try:
        p.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise DocumentError(f"{p}: cannot create the folder ({e.strerror or e})") from None
    return p


def same_file(a: PathLike, b: PathLike) -> bool:
    """Whether ``a`` and ``b`` name the same file (through links and ``..``, or as one file
    under two names)."""
    try:
        if os.path.exists(a) and os.path.exists(b):
            return os.path.samefile(a, b)
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def input_files(
    scenario_file: PathLike | None, map_file: Any = None, polygon_file: Any = None
) -> list[tuple[str, str]]:
    """What a command reads, as ``(what, path)``: the scenario file, the map file and the
    polygon file it names (or that are given) and, for a Nav2 map, its image."""
    out = []
    if scenario_file is not None:
        out.append(("the scenario file", os.fspath(scenario_file)))
    if isinstance(map_file, (str, os.PathLike)) and os.fspath(map_file):
        out.append(("the map file", os.fspath(map_file)))
    if isinstance(polygon_file, (str, os.PathLike)) and os.fspath(polygon_file):
        out.append(("the polygon file", os.fspath(polygon_file)))
    for _, path in list(out):
        if is_yaml(path):
            try:
                with open(path, encoding="utf-8") as f:
                    image = (yaml.safe_load(f.read(1 << 20)) or {}).get("image")
            except (OSError, ValueError, AttributeError, yaml.YAMLError):
                continue
            if isinstance(image, str) and image:
                out.append(("the map's image", os.path.join(os.path.dirname(path), image)))
    return out


def refuse_overwriting(outputs: dict[str, Any], inputs: list[tuple[str, str]]) -> None:
    """No output (``{flag: path or None}``) may be one of the ``inputs``: what the user gave
    is never overwritten."""
    for flag, target in outputs.items():
        if target is None:
            continue
        if not os.fspath(target):
            raise DocumentError(f"{flag}: is empty; name a file to write")
        for what, source in inputs:
            if same_file(target, source):
                raise DocumentError(
                    f"{flag}: {shown(target)} is {what}; name another file (an input is never "
                    "overwritten)"
                )


def prepare_output(path: PathLike) -> Path:
    """Check that ``path`` can be written (creating its parent directories) before a long job."""
    if not os.fspath(path):
        raise DocumentError("the output file name is empty: name a file to write")
    p = Path(path)
    if p.is_dir():
        raise DocumentError(f"{p}: is a directory; name a file to write")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise DocumentError(f"{p}: cannot create its directory ({e.strerror or e})") from None
    return p
