"""Reading and writing mrrt's files as plain Python values.

Scenarios are JSON or YAML (``.yaml``/``.yml``; anything else is read as JSON), results are
JSON. This module knows file formats and nothing about planning: it turns a path into a dict
(or a dict into a file) and reports every failure as a :class:`DocumentError` whose message
starts with the path. :mod:`mrrt.api` builds scenarios and results on top of it and raises
them as :class:`mrrt.ScenarioError`.
"""

from __future__ import annotations

import json
import os
import re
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


def read_document(path: PathLike) -> Any:
    """Parse the JSON or YAML file at ``path`` into Python values."""
    p = Path(path)
    try:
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
            return yaml.safe_load(text)
        except yaml.YAMLError as e:
            raise DocumentError(f"{p}: not valid YAML ({_yaml_problem(e)})") from None
        except RecursionError:
            raise DocumentError(f"{p}: not valid YAML (nested too deeply)") from None
    try:
        return json.loads(text)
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
    """Write ``text`` to ``path`` (replacing it), creating missing parent directories."""
    p = Path(path)
    try:
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
    except OSError as e:
        raise DocumentError(f"{p}: cannot write ({e.strerror or e})") from None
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
