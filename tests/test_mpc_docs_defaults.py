"""docs/mpc.md states the MPC's defaults where it describes the problem and the fallback:
each scalar field it names with a value there (```horizon = 12```, ```fallback_blend`
(0.2 s)``) has that value in MpcParameters, so the page cannot drift from the code."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import numpy as np

from hexamodel.cueing.mpc_parameters import MpcParameters

PAGE = Path(__file__).resolve().parents[1] / "docs" / "mpc.md"
#: The sections that describe today's formulation (the later ones report searches and
#: earlier rounds, whose values are not the defaults).
SECTIONS = ("## The problem solved at each sample", "## Judged by the perception score")
UNITS = {None: 1.0, "s": 1.0, "ms": 1e-3}
MENTION = re.compile(r"`(\w+)(?: = ([0-9.]+))?`(?: \((?:default )?([0-9.]+)(?: (ms|s)\b)?)?")


def stated_defaults() -> list[tuple[str, float]]:
    """(field, value in SI) of each scalar field the formulation's sections name a value of."""
    text = PAGE.read_text(encoding="utf-8")
    start, end = (text.index(heading) for heading in SECTIONS)
    scalars = {f.name for f in dataclasses.fields(MpcParameters)
               if np.ndim(getattr(MpcParameters(), f.name)) == 0}
    stated = []
    for match in MENTION.finditer(text[start:end]):
        name, assigned, quoted, unit = match.groups()
        value = assigned or quoted
        if name in scalars and value is not None:
            stated.append((name, float(value) * UNITS[unit]))
    return stated



def test_the_page_names_the_defaults_it_describes():
    stated = stated_defaults()
    names = {name for name, _ in stated}
    # the mentions this test exists for are found (a changed wording must not silence it)
    assert {"horizon", "step", "sqp_iterations", "trust_region", "checked_middles", "budget",
            "fallback_hold", "fallback_blend"} <= names, names
    defaults = MpcParameters()
    wrong = [(name, value, getattr(defaults, name)) for name, value in stated
             if not np.isclose(value, getattr(defaults, name))]
    assert not wrong, f"docs/mpc.md states other defaults than MpcParameters: {wrong}"
