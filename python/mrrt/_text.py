"""Words for the command's summaries: counts with the right plural, and lists kept short.

>>> count(1, "mobile node"), count(4, "mobile node"), count(2, "replan"), count(0, "stop")
('1 mobile node', '4 mobile nodes', '2 replans', '0 stops')
>>> runs([24.0] * 998 + [30.0, 36.0], "{:.2f}")
'24.00 (x998), 30.00, 36.00'
>>> short([4, 13, 16, 39, 40, 41, 42, 45], limit=5)
'4, 13, 16, 39, ... (8 in all), 45'
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

#: Plurals that do not add an "s".
_IRREGULAR = {"vertex": "vertices", "child": "children", "is": "are", "was": "were"}


def plural(n: int, word: str) -> str:
    """``word`` as it reads after the number ``n`` (the last word of a phrase takes the
    plural: "mobile node" -> "mobile nodes")."""
    if n == 1:
        return word
    head, _, last = word.rpartition(" ")
    if last in _IRREGULAR:
        last = _IRREGULAR[last]
    elif last.endswith(("s", "x", "ch", "sh")):
        last += "es"
    elif last.endswith("y") and last[-2:-1] not in ("a", "e", "o", "u", ""):
        last = last[:-1] + "ies"
    else:
        last += "s"
    return f"{head} {last}" if head else last


def count(n: int, word: str) -> str:
    """``"<n> <word>"`` with the plural right: ``count(1, "replan")`` is ``"1 replan"``."""
    return f"{n} {plural(n, word)}"


def runs(values: Sequence[Any], fmt: str = "{}", limit: int = 8) -> str:
    """``values`` with each run of equal neighbours written once, ``"24.00 (x998)"``; at most
    ``limit`` runs are shown (see :func:`short`)."""
    groups: list[tuple[str, int]] = []
    for v in values:
        text = fmt.format(v)
        if groups and groups[-1][0] == text:
            groups[-1] = (text, groups[-1][1] + 1)
        else:
            groups.append((text, 1))
    return short([t if k == 1 else f"{t} (x{k})" for t, k in groups], limit=limit)


def short(items: Sequence[Any], limit: int = 12) -> str:
    """``items`` joined by commas; a longer list shows its first ``limit - 1`` items, how many
    there are in all, and its last item."""
    texts = [str(i) for i in items]
    if len(texts) <= limit:
        return ", ".join(texts)
    return ", ".join([*texts[: max(1, limit - 1)], f"... ({len(texts)} in all)", texts[-1]])
