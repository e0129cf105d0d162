"""Run the commands and code shown in README.md and docs/*.md, and regenerate what they print.

    python3 scripts/docs.py check     # run every block; fail where a doc disagrees with the code
    python3 scripts/docs.py update    # rewrite every generated output and picture from the code

What a fenced block is decides what happens to it:

- ```sh: every line is a command (a trailing `# comment` is prose); each must exit 0.
- ```console: `$ COMMAND` lines, each followed by what it prints. `update` writes the output,
  `check` compares it.
- ```python: the block runs as a script and must exit 0.
- anything else (```text, ```json, ```yaml, a bare fence) is data: never run. A data block that
  looks like a command (a line starting with `$ ` or `mrrt `) must say why with a directive.

Directives are HTML comments on the lines just above a fence (invisible when the doc renders):

- `<!-- doc: synopsis -->`: a usage block (placeholders in capitals); each line is parsed by
  the real argument parser, so every command and option it names exists.
- `<!-- doc: volatile WORD ... -->`: in a console block, lines starting with one of the words
  (timings, latencies) are compared with their digits masked.
- `<!-- doc: exit N -->`: the block's commands end with status N (1: no path, 2: bad input).
- `<!-- doc: smaller "TEXT" => "TEXT" -->` (may repeat): a long command, run with TEXT
  replaced (fewer repetitions, say); the doc shows the full form.
- `<!-- doc: long "TEXT" -->` (may repeat): a command containing TEXT is too long for any test
  (the benchmark report): its arguments are parsed by the real parser, nothing runs.
- `<!-- doc: scenario -->`: a JSON or YAML block that must load as a scenario file.
- `<!-- doc: skip REASON -->`: not run (the set-up commands, which CI itself runs).
- `<!-- doc: picture [volatile WORD ...] -->` above an image line `![...](PATH)`: the caption
  under the image starts with the `mrrt ...` command that draws PATH. `update` runs it, copies
  the picture into the repository and records its hash, command and output in
  docs/img/pictures.json; `check` runs it again and fails when the picture is not the
  recorded one, when the output changed, or when the caption quotes a number that neither the
  output nor the command contains.

Every command runs in a scratch folder holding a copy of examples/, with `mrrt` meaning this
interpreter's `python -m mrrt`, so a check never writes into the repository.
"""

from __future__ import annotations

import argparse
import dataclasses
import hashlib
import json
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PICTURES = ROOT / "docs" / "img" / "pictures.json"
RUNNABLE = {"sh", "console", "python"}
COMMAND_TIMEOUT_S = 300


def doc_files() -> list[Path]:
    """README.md and every docs/*.md, in a fixed order."""
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


@dataclasses.dataclass
class Block:
    """One fenced block of a markdown file and the directives written above it."""

    path: Path
    line: int  # 1-based line of the opening fence
    info: str
    body: list[str]
    directives: dict[str, list[str]]

    @property
    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


_DIRECTIVE = re.compile(r"^<!--\s*doc:\s*(\S+)\s*(.*?)\s*-->\s*$")
_FENCE = re.compile(r"^```(\S*)\s*$")


def blocks(path: Path) -> list[Block]:
    """The fenced blocks of `path` (fences at the start of a line; no nesting)."""
    lines = path.read_text().split("\n")
    out: list[Block] = []
    i = 0
    while i < len(lines):
        m = _FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        end = i + 1
        while end < len(lines) and lines[end].rstrip() != "```":
            end += 1
        if end == len(lines):
            raise SystemExit(f"{path.relative_to(ROOT)}:{i + 1}: a fence that is never closed")
        directives: dict[str, str] = {}
        k = i - 1
        while k >= 0 and _DIRECTIVE.match(lines[k]):
            d = _DIRECTIVE.match(lines[k])
            assert d
            directives.setdefault(d.group(1), []).insert(0, d.group(2))
            k -= 1
        out.append(Block(path, i + 1, m.group(1), lines[i + 1 : end], directives))
        i = end + 1
    return out


def all_blocks() -> list[Block]:
    return [b for p in doc_files() for b in blocks(p)]


# -- commands ------------------------------------------------------------------------------


def sh_commands(block: Block) -> list[str]:
    """The commands of an sh block: one per non-empty line, a trailing `# comment` dropped."""
    out = []
    for line in block.body:
        text = re.split(r"(?:^|\s)#\s", line, maxsplit=1)[0].strip()
        if text:
            out.append(text)
    return out


def console_commands(block: Block) -> list[tuple[str, list[str]]]:
    """The `$ COMMAND` lines of a console block, each with the output lines under it."""
    out: list[tuple[str, list[str]]] = []
    for line in block.body:
        if line.startswith("$ "):
            out.append((line[2:].strip(), []))
        elif out:
            out[-1][1].append(line)
        else:
            raise SystemExit(f"{block.where}: a console block starts with output, not `$ `")
    return out


def _smaller(block: Block, command: str) -> str:
    for spec in block.directives.get("smaller", []):
        m = re.fullmatch(r'"(.*)"\s*=>\s*"(.*)"', spec)
        if not m:
            raise SystemExit(f'{block.where}: doc: smaller wants "TEXT" => "TEXT", got {spec!r}')
        command = command.replace(m.group(1), m.group(2))
    return command


def _long(block: Block, command: str) -> bool:
    for spec in block.directives.get("long", []):
        m = re.fullmatch(r'"(.*)"', spec)
        if not m:
            raise SystemExit(f'{block.where}: doc: long wants "TEXT", got {spec!r}')
        if m.group(1) in command:
            return True
    return False


class Sandbox:
    """A scratch folder with examples/ copied in, and a `mrrt` on PATH meaning this Python."""

    def __init__(self) -> None:
        self._tmp = tempfile.TemporaryDirectory(prefix="mrrt-docs-")
        self.dir = Path(self._tmp.name)
        shutil.copytree(ROOT / "examples", self.dir / "examples")
        (self.dir / "docs" / "img").mkdir(parents=True)
        bin_dir = self.dir / ".bin"
        bin_dir.mkdir()
        shim = bin_dir / "mrrt"
        shim.write_text(f'#!/bin/sh\nexec {shlex.quote(sys.executable)} -m mrrt "$@"\n')
        shim.chmod(0o755)
        self.env = dict(os.environ)
        self.env["PATH"] = f"{bin_dir}{os.pathsep}{self.env.get('PATH', '')}"
        self.env["MPLBACKEND"] = "Agg"
        self.env.pop("DISPLAY", None)
        self.env.pop("WAYLAND_DISPLAY", None)
        self.env["COLUMNS"] = "100"

    def run(self, command: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            ["bash", "-c", command],
            cwd=self.dir,
            env=self.env,
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
            timeout=COMMAND_TIMEOUT_S,
        )

    def run_python(self, code: str) -> subprocess.CompletedProcess:
        script = self.dir / "_block.py"
        script.write_text(code)
        return subprocess.run(
            [sys.executable, str(script)],
            cwd=self.dir,
            env=self.env,
            capture_output=True,
            text=True,
            stdin=subprocess.DEVNULL,
            timeout=COMMAND_TIMEOUT_S,
        )

    def close(self) -> None:
        self._tmp.cleanup()


def _expected_exit(block: Block) -> int:
    return int(block.directives.get("exit", ["0"])[-1])


def _failure(block: Block, command: str, p: subprocess.CompletedProcess) -> str:
    tail = (p.stderr or p.stdout).strip().splitlines()[-3:]
    return (
        f"{block.where}: `{command}` exited {p.returncode} (expected {_expected_exit(block)}): "
        + " | ".join(tail)
    )


def parse_only(command: str) -> str | None:
    """Parse an `mrrt ...` command with the real parser; the error text, or None."""
    from mrrt.cli import _parser

    words = shlex.split(command)
    if not words or words[0] != "mrrt":
        return f"`{command}` is not an mrrt command"
    try:
        _parser().parse_args(words[1:])
    except SystemExit as e:
        if e.code not in (0, None):
            return f"`{command}` is refused by the parser"
    return None


_PLACEHOLDER = re.compile(r"\b[A-Z][A-Z0-9_.]*\b")


def synopsis_problems(block: Block) -> list[str]:
    """Every command and option named in a usage block exists in the real parser."""
    from mrrt.cli import _parser

    parser = _parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    problems = []
    current = None
    for line in block.body:
        words = line.split()
        if not words:
            continue
        if words[0] == "mrrt":
            name = words[1] if len(words) > 1 else ""
            if name.startswith("--"):
                current = parser
                options = re.findall(r"(?<![\w-])(--?[a-zA-Z][\w-]*)", line)
            else:
                current = sub.choices.get(name)
                if current is None:
                    problems.append(f"{block.where}: `mrrt {name}` is not a command")
                    continue
                options = re.findall(r"(?<![\w-])(--?[a-zA-Z][\w-]*)", line)
        else:
            options = re.findall(r"(?<![\w-])(--?[a-zA-Z][\w-]*)", line)
        if current is None:
            continue
        known = {s for a in current._actions for s in a.option_strings}
        for o in options:
            if o not in known:
                problems.append(f"{block.where}: `{o}` is not an option of `{current.prog}`")
    return problems


# -- one block -----------------------------------------------------------------------------

_DIGITS = re.compile(r"\d+(?:\.\d+)?(?:e[-+]?\d+)?")


def _volatile(block: Block) -> set[str]:
    return {w for spec in block.directives.get("volatile", []) for w in spec.split()}


def _masked(lines: list[str], volatile: set[str]) -> list[str]:
    out = []
    for line in lines:
        words = line.split()
        if words and words[0] in volatile:
            line = _DIGITS.sub("#", line)
        out.append(line.rstrip())
    return out


def _output_lines(p: subprocess.CompletedProcess) -> list[str]:
    text = p.stdout.rstrip("\n")
    return text.split("\n") if text else []


def run_block(block: Block, sandbox: Sandbox, update: bool) -> tuple[list[str], list[str]]:
    """Run one block: (its problems, its new body for `update`)."""
    problems: list[str] = []
    body = list(block.body)
    if "skip" in block.directives:
        return problems, body
    if block.info == "sh":
        for command in sh_commands(block):
            if _long(block, command):
                err = parse_only(command)
                if err:
                    problems.append(f"{block.where}: {err}")
                continue
            p = sandbox.run(_smaller(block, command))
            if p.returncode != _expected_exit(block):
                problems.append(_failure(block, command, p))
    elif block.info == "console":
        volatile = _volatile(block)
        body = []
        for command, shown in console_commands(block):
            p = sandbox.run(_smaller(block, command))
            if p.returncode != _expected_exit(block):
                problems.append(_failure(block, command, p))
            got = _output_lines(p)
            if not update and _masked(got, volatile) != _masked(shown, volatile):
                problems.append(_diff(block, command, shown, got))
            body.append(f"$ {command}")
            body.extend(got if update else shown)
    elif block.info == "python":
        p = sandbox.run_python("\n".join(block.body) + "\n")
        if p.returncode != 0:
            problems.append(_failure(block, "python block", p))
    else:
        problems.extend(_data_problems(block, sandbox))
    return problems, body


def _diff(block: Block, command: str, shown: list[str], got: list[str]) -> str:
    import difflib

    d = "\n".join(difflib.unified_diff(shown, got, "doc", "now", lineterm="", n=0))
    return (
        f"{block.where}: `{command}` prints something else than the doc shows "
        f"(run `python3 scripts/docs.py update`):\n{d}"
    )


def _data_problems(block: Block, sandbox: Sandbox) -> list[str]:
    if "synopsis" in block.directives:
        return synopsis_problems(block)
    if "scenario" in block.directives:
        suffix = ".yaml" if block.info == "yaml" else ".json"
        f = sandbox.dir / f"_scenario{suffix}"
        f.write_text("\n".join(block.body) + "\n")
        p = sandbox.run(f"mrrt plan -q {f.name}")
        if p.returncode not in (0, 1):
            return [_failure(block, f"mrrt plan {f.name}", p)]
        return []
    if "fragment" in block.directives:
        return []
    looks_like = [ln for ln in block.body if ln.startswith(("$ ", "mrrt "))]
    if looks_like:
        return [
            f"{block.where}: a ```{block.info or ''} block with a command in it "
            f"({looks_like[0]!r}): make it ```sh or ```console, or say `doc: synopsis`"
        ]
    return []


# -- pictures ------------------------------------------------------------------------------


@dataclasses.dataclass
class Picture:
    """A picture in a doc: `<!-- doc: picture -->`, the `![...](PATH)` line, its caption."""

    path: Path
    line: int
    target: str  # the picture's path from the repository's top
    caption: str
    command: str  # the first `code` of the caption: the command that draws the picture
    volatile: set[str]

    @property
    def where(self) -> str:
        return f"{self.path.relative_to(ROOT)}:{self.line}"


_IMAGE = re.compile(r"^!\[[^\]]*\]\(([^)\s]+)\)\s*$")


def pictures(path: Path) -> list[Picture]:
    lines = path.read_text().split("\n")
    out = []
    for i, line in enumerate(lines):
        d = _DIRECTIVE.match(line)
        if not d or d.group(1) != "picture":
            continue
        m = _IMAGE.match(lines[i + 1]) if i + 1 < len(lines) else None
        if not m:
            raise SystemExit(f"{path.relative_to(ROOT)}:{i + 1}: doc: picture above no image")
        target = (path.parent / m.group(1)).resolve().relative_to(ROOT).as_posix()
        caption: list[str] = []
        for s in lines[i + 2 :]:
            s = s.strip()
            if not caption and not s:
                continue
            if not caption and not s.startswith("*"):
                break
            caption.append(s)
            if s.endswith("*") and len(" ".join(caption)) > 1:
                break
        text = " ".join(caption)
        code = re.search(r"`([^`]+)`", text)
        if not code or not code.group(1).startswith("mrrt "):
            raise SystemExit(
                f"{path.relative_to(ROOT)}:{i + 1}: the caption of {target} must start with the "
                "`mrrt ...` command that draws it"
            )
        volatile = set(d.group(2).replace("volatile", "").split())
        out.append(Picture(path, i + 1, target, text, code.group(1), volatile))
    return out


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _recorded() -> dict[str, dict]:
    if PICTURES.exists():
        return json.loads(PICTURES.read_text())
    return {}


# The figures a caption quotes: decimals, and whole numbers with a unit.
_NUMBER = re.compile(
    r"(?<![\w.])(\d+\.\d+|\d+(?=\s?(?:%|m\b|s\b|ms\b|nodes?\b|replans?\b|stops?\b)))"
)


def picture_problems(pic: Picture, output: list[str], recorded: dict[str, dict]) -> list[str]:
    """The picture is the recorded one, its command's output unchanged, its caption true."""
    rec = recorded.get(pic.target)
    path = ROOT / pic.target
    if rec is None or not path.exists():
        return [f"{pic.where}: {pic.target} was not generated (python3 scripts/docs.py update)"]
    problems = []
    if rec.get("command") != pic.command:
        problems.append(f"{pic.where}: {pic.target} was drawn by another command")
    if _sha256(path) != rec["sha256"]:
        problems.append(
            f"{pic.where}: {pic.target} is not the picture the tool drew "
            "(python3 scripts/docs.py update)"
        )
    if _masked(output, pic.volatile) != _masked(rec["output"], pic.volatile):
        problems.append(
            f"{pic.where}: `{pic.command}` prints something else than when {pic.target} was "
            "drawn (python3 scripts/docs.py update)"
        )
    said = " ".join(output) + " " + pic.command
    for number in _NUMBER.findall(pic.caption):
        if not re.search(rf"(?<![\d.]){re.escape(number)}(?![\d])", said):
            problems.append(
                f"{pic.where}: the caption of {pic.target} says {number}, "
                "which its command does not print"
            )
    return problems


def _draw(pic: Picture, sandbox: Sandbox) -> tuple[list[str], list[str]]:
    p = sandbox.run(pic.command)
    if p.returncode != 0:
        return [f"{pic.where}: `{pic.command}` exited {p.returncode}: {p.stderr.strip()}"], []
    return [], _output_lines(p)


# -- the two commands ----------------------------------------------------------------------


def check() -> list[str]:
    """Every problem of every doc; empty when the docs and the code agree."""
    problems: list[str] = []
    recorded = _recorded()
    sandbox = Sandbox()
    try:
        for block in all_blocks():
            if block.info not in RUNNABLE and block.directives.keys() & {
                "volatile",
                "smaller",
                "long",
            }:
                problems.append(f"{block.where}: a directive for a block that does not run")
            found, _ = run_block(block, sandbox, update=False)
            problems.extend(found)
        for pic in (p for path in doc_files() for p in pictures(path)):
            found, output = _draw(pic, sandbox)
            problems.extend(found or picture_problems(pic, output, recorded))
    finally:
        sandbox.close()
    return problems


def update() -> list[str]:
    """Rewrite every console block's output and every picture; the problems met on the way."""
    problems: list[str] = []
    for path in doc_files():
        lines = path.read_text().split("\n")
        sandbox = Sandbox()
        try:
            for block in reversed(blocks(path)):
                found, body = run_block(block, sandbox, update=True)
                problems.extend(found)
                if block.info == "console":
                    lines[block.line : block.line + len(block.body)] = body
        finally:
            sandbox.close()
        path.write_text("\n".join(lines))
    recorded: dict[str, dict] = {}
    sandbox = Sandbox()
    try:
        for pic in (p for path in doc_files() for p in pictures(path)):
            if pic.target in recorded:
                if recorded[pic.target]["command"] != pic.command:
                    problems.append(f"{pic.where}: {pic.target} is drawn by two commands")
                continue
            found, output = _draw(pic, sandbox)
            drawn = sandbox.dir / pic.target
            if not found and not drawn.exists():
                found = [f"{pic.where}: `{pic.command}` did not draw {pic.target}"]
            problems.extend(found)
            if found:
                continue
            shutil.copyfile(drawn, ROOT / pic.target)
            recorded[pic.target] = {
                "command": pic.command,
                "sha256": _sha256(ROOT / pic.target),
                "output": output,
            }
    finally:
        sandbox.close()
    PICTURES.write_text(json.dumps(dict(sorted(recorded.items())), indent=1) + "\n")
    return problems


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="scripts/docs.py", description=__doc__.split("\n")[0])
    ap.add_argument("what", choices=["check", "update"])
    args = ap.parse_args(argv)
    problems = check() if args.what == "check" else update()
    for p in problems:
        print(p, file=sys.stderr)
    if args.what == "update" and not problems:
        print("docs regenerated; run `python3 scripts/docs.py check` to confirm")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
