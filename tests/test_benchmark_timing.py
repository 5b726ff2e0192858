"""The benchmarks' reading of stolen CPU time (benchmarks/timing.py): the share of a span a
hypervisor took, from two readings of the machine's counters."""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import timing  # noqa: E402


def test_the_stolen_share_is_the_stolen_ticks_over_all_ticks():
    assert timing.stolen_share((10, 1000), (15, 1100)) == 0.05
    assert timing.stolen_share((10, 1000), (10, 1100)) == 0.0
    for before, after in (((10, 1000), (10, 1000)), (None, (1, 2)), ((1, 2), None)):
        assert math.isnan(timing.stolen_share(before, after))  # unknown, not 0


def test_the_counters_of_this_machine_are_read_and_advance():
    if not Path("/proc/stat").exists():
        assert timing.cpu_ticks() is None
        return
    before = timing.cpu_ticks()
    deadline = time.perf_counter() + 0.1
    while time.perf_counter() < deadline:  # spend CPU time, so the counters move
        pass
    after = timing.cpu_ticks()
    assert 0 <= before[0] <= before[1] and after[1] > before[1] and after[0] >= before[0]
    assert 0.0 <= timing.stolen_share(before, after) <= 1.0
