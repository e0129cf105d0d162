"""The records mrrt writes, validated when one is read back: a ``mrrt-result/1`` result
(:func:`validate_result`, docs/result-format.md), a ``mrrt-sim/1`` log (:func:`validate_log`,
docs/simulate.md) and a ``mrrt-wsn/1`` report (:func:`validate_report`, docs/wsn.md). (The
independent re-checks of a log's or a report's contents are :mod:`mrrt.simcheck` and
:func:`mrrt.wsn.check_report`.)

Every field a format documents is checked for its type, shape, finiteness and range
(:mod:`.fields`), and so is what a reader relies on across fields: pieces that join end to
end, run between the ends the record names and are as long as it says (:mod:`.pieces`); a
tree whose parents lead to a root; one entry per mobile node; parameters of their declared
kinds and ranges, an embedded scenario the core accepts (:mod:`.common`). The first bad field
raises :class:`ScenarioError` whose message starts with its path. Keys a format does not
define are accepted as long as they hold plain JSON. A result :func:`mrrt.plan` returns is
held by the core and not validated; a log or a report is built from its record, the core's
too, and is.
"""

from .log import ARRAYS, OUTCOMES, SAMPLE_KEYS, SIM_FORMAT, validate_log, validate_log_arrays
from .report import WSN_FORMAT, validate_report
from .result import RESULT_FORMAT, validate_result

__all__ = [
    "ARRAYS",
    "OUTCOMES",
    "RESULT_FORMAT",
    "SAMPLE_KEYS",
    "SIM_FORMAT",
    "WSN_FORMAT",
    "validate_log",
    "validate_log_arrays",
    "validate_report",
    "validate_result",
]
