"""Benchmark anchors and runners: :mod:`.ompl_native` (OMPL in C++) and :mod:`.ompl_py` (OMPL
from Python)."""
