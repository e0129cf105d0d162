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


class _StrictLoader(yaml.SafeLoader):
    """YAML as mrrt reads it: no aliases (``*name``: a few bytes could expand into gigabytes)
    and no key given twice in one mapping (the second would silently win)."""

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            mark = self.peek_event().start_mark
            raise yaml.composer.ComposerError(
                None, None, "an alias (*name); write the value out instead", mark
            )
        return super().compose_node(parent, index)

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


class DuplicateKey(ValueError):
    """A JSON object with a key given twice."""


def _no_duplicates(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise DuplicateKey(k)
        out[k] = v
    return out


def read_document(path: PathLike) -> Any:
    """Parse the JSON or YAML file at ``path`` into Python values."""
    p = Path(path)
    try:
        info = p.stat()
        if stat.S_ISDIR(info.st_mode):
            raise IsADirectoryError
        if not stat.S_ISREG(info.st_mode):
            raise DocumentError(f"{p}: not a regular file (a device or a pipe); name a file")
        if info.st_size > MAX_DOCUMENT_BYTES:
            raise DocumentError(
                f"{p}: {info.st_size:,} bytes, more than the {MAX_DOCUMENT_BYTES:,} a "
                "scenario, result or log file may hold"
            )
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise DocumentError(f"{p}: no such file") from None
    except IsADirectoryError:
        raise DocumentError(f"{p}: is a directory, not a file") from None
    except UnicodeDecodeError as e:
        raise DocumentError(f"{p}: not UTF-8 text (byte {e.start})") from None
    except OSError as e:
        raise DocumentError(f"{p}: cannot read ({e.strerror or e})") from None
    if is_yaml(p):
        try:
            return yaml.load(text, Loader=_StrictLoader)
        except yaml.YAMLError as e:
            raise DocumentError(f"{p}: not valid YAML ({_yaml_problem(e)})") from None
        except RecursionError:
            raise DocumentError(f"{p}: not valid YAML (nested too deeply)") from None
    try:
        return json.loads(text, object_pairs_hook=_no_duplicates)
    except DuplicateKey as e:
        raise DocumentError(
            f"{p}: the key {e.args[0]!r} is given twice in one object (give each key once)"
        ) from None
    except json.JSONDecodeError as e:
        raise DocumentError(
            f"{p}: not valid JSON (line {e.lineno}, column {e.colno}: {e.msg})"
        ) from None
    except RecursionError:
        raise DocumentError(f"{p}: not valid JSON (nested too deeply)") from None


def _yaml_problem(e: yaml.YAMLError) -> str:
    mark = getattr(e, "problem_mark", None)
    problem = getattr(e, "problem", None) or str(e).splitlines()[0]
    if mark is not None:
        return f"line {mark.line + 1}, column {mark.column + 1}: {problem}"
    return problem


def scenario_text(data: Any, path: PathLike) -> str:
    """A scenario dict as the text of a file at ``path``: YAML or indented JSON."""
    if is_yaml(path):
        return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    return _json_with_flat_leaves(data) + "\n"


def _json_with_flat_leaves(data: Any) -> str:
    """Indented JSON in which each innermost list of numbers stays on one line."""
    text = json.dumps(data, indent=2, allow_nan=False)
    flat = re.compile(r"\[\s*((?:-?[\d.eE+-]+,\s*)*-?[\d.eE+-]+)\s*\]")
    return flat.sub(lambda m: "[" + ", ".join(re.split(r",\s*", m.group(1))) + "]", text)


def write_text(path: PathLike, text: str) -> Path:
    """Write ``text`` to ``path``, creating missing parent directories. The text goes to a
    temporary file beside it, flushed to disk, then renamed over ``path``: a file that was there
    is replaced whole or not at all (a full disk leaves it as it was, and no temporary file).
    A path that is not a regular file (``/dev/null``, ``/dev/full``) is written in place, and
    its errors reported all the same."""
    return write_bytes(path, text.encode("utf-8"))


def write_bytes(path: PathLike, data: bytes) -> Path:
    """Write ``data`` to ``path`` as :func:`write_text` does."""
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        if p.exists() and not p.is_file():
            with open(p, "wb") as f:
                f.write(data)
                f.flush()
            return p
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".tmp", dir=p.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                f.write(data)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, p)
        except BaseException:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
            raise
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


def prepare_output(path: PathLike) -> Path:
    """Check that ``path`` can be written (creating its parent directories) before a long job."""
    p = Path(path)
    if p.is_dir():
        raise DocumentError(f"{p}: is a directory; name a file to write")
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise DocumentError(f"{p}: cannot create its directory ({e.strerror or e})") from None
    return p
