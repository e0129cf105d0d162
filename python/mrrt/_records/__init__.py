"""The records mrrt writes, checked when one is read back: a ``mrrt-result/1`` result
(:func:`check_result`, docs/result-format.md), a ``mrrt-sim/1`` log (:func:`check_log`,
docs/simulate.md) and a ``mrrt-wsn/1`` report (:func:`check_report`, docs/wsn.md).

Every field a format documents is checked for its type, shape, finiteness and range
(:mod:`.fields`), and so is what a reader relies on across fields: pieces that join end to
end, run between the ends the record names and are as long as it says (:mod:`.pieces`); a
tree whose parents lead to a root; one entry per mobile node; parameters of their declared
kinds and ranges, an embedded scenario the core accepts (:mod:`.common`). The first bad field
raises :class:`ScenarioError` whose message starts with its path. Keys a format does not
define are accepted as long as they hold plain JSON. A record the core has just made is not
checked: only what comes back from a file or a dict.
"""

from .log import OUTCOMES, SIM_FORMAT, check_log
from .report import WSN_FORMAT, check_report
from .result import RESULT_FORMAT, check_result

__all__ = [
    "OUTCOMES",
    "RESULT_FORMAT",
    "SIM_FORMAT",
    "WSN_FORMAT",
    "check_log",
    "check_report",
    "check_result",
]
