"""Every Python and shell example of README.md and docs/*.md runs, as a reader would run it.

The examples are collected from the Markdown: every fenced block whose info string is
``python`` or ``bash`` (also ``sh``, ``shell``). A page's blocks run in order in one fresh
folder (a block may use what an earlier one wrote), Python blocks as scripts
(``python example.py``), shell blocks with ``bash -e -o pipefail``, ``hexamodel`` and
``python`` being this checkout's. HTML comments before a block (invisible on the page) say
how it runs; the markers are documented in docs/development.md:

- ``<!-- example: not run: REASON -->``: the block is not run (an install, a window, an output
  listing); the reason is required.
  The reason ``the same commands as the first block of PAGE, which runs them`` is checked:
  each of the block's lines is one of that block's.
- ``<!-- example: smaller: OLD => NEW -->`` (one or more): the block runs with ``OLD``
  replaced by ``NEW``, a smaller run of the same code; each ``OLD`` must be in the block.
- ``<!-- example files: NAME ... -->`` (anywhere on the page): before its first block, the
  page's folder gets these files of :data:`FILES` (the reader's own files in the examples:
  a platform, a trajectory, a flight, bounds).

A page whose blocks (as run) name ``$SCHEDULER`` gets it in their environment: the address
of a running Dask scheduler, a local cluster of one worker started for the page and closed
after it, so that its searches run on one cluster (``--workers 2 => --scheduler
"$SCHEDULER"``) instead of starting a local one each. One command still starts one, as
written: docs/gui.md's design run.

The folder also holds links to the checkout's ``examples/`` and ``tests/`` and its
``build_fmu.py``, as a checkout does, and an empty ``docs/``.
"""

from __future__ import annotations

import contextlib
import os
import re
import shlex
import subprocess
import sys
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LANGUAGES = {"python": "python", "bash": "bash", "sh": "bash", "shell": "bash"}
#: What a page's folder links to from the checkout.
LINKED = ("examples", "tests", "build_fmu.py")
TIMEOUT = 900  # s, one block

# A fenced block, also indented (in a list item): its code is dedented by the fence's indent.
FENCE = re.compile(r"^(?P<indent>[ \t]*)(?P<fence>```|~~~)(?P<info>[^\n`]*)\n(?P<code>.*?)"
                   r"^(?P=indent)(?P=fence)[ \t]*$", re.MULTILINE | re.DOTALL)
COMMENT = re.compile(r"<!--(.*?)-->", re.DOTALL)
MARKER = re.compile(r"\s*example(?P<files> files)?\s*:?\s*(?P<rest>.*)", re.DOTALL)


@dataclass
class Example:
    """One runnable block of a page."""

    page: Path
    line: int
    language: str
    code: str
    run: bool = True
    reason: str = ""
    replacements: list[tuple[str, str]] = field(default_factory=list)

    def runnable_code(self) -> str:
        code = self.code
        for old, new in self.replacements:
            if old not in code:
                raise AssertionError(f"{self.where}: the 'smaller' marker's {old!r} is not in "
                                     f"the block (the example changed: fix the marker)")
            code = code.replace(old, new)
        return code

    @property
    def where(self) -> str:
        page = self.page.relative_to(ROOT) if self.page.is_relative_to(ROOT) else self.page
        return f"{page}:{self.line}"


def _markers(text: str) -> list[tuple[str, str]]:
    """The example markers in ``text`` (the gap before a block), as (kind, argument)."""
    found = []
    for comment in COMMENT.findall(text):
        match = MARKER.fullmatch(comment)
        if match is None or not comment.strip().startswith("example"):
            continue
        if match.group("files"):
            found.append(("files", match.group("rest").strip()))
            continue
        rest = match.group("rest").strip()
        kind, _, argument = rest.partition(":")
        kind = kind.strip()
        if kind not in ("not run", "smaller"):
            raise AssertionError(f"unknown example marker <!--{comment}-->: give 'not run: "
                                 f"REASON', 'smaller: OLD => NEW' or 'files NAME ...'")
        found.append((kind, argument.strip()))
    return found


def collect(page: Path) -> tuple[list[Example], list[str]]:
    """A page's runnable blocks, in order, and the example files it asks for."""
    text = page.read_text(encoding="utf-8")
    examples, files, end = [], [], 0
    for fence in FENCE.finditer(text):
        gap = text[end:fence.start()]
        end = fence.end()
        files += [word for kind, argument in _markers(gap) if kind == "files"
                  for word in argument.split()]
        language = LANGUAGES.get(fence.group("info").strip().split(" ")[0].lower())
        # the markers of this block: the comments right before it, nothing else between
        tail = re.search(r"(?:\s*<!--(?:(?!-->).)*-->)*\s*\Z", gap, re.DOTALL).group(0)
        own = [m for m in _markers(tail) if m[0] != "files"]
        line = text[:fence.start()].count("\n") + 1
        if language is None:
            if own:
                raise AssertionError(f"{page.name}:{line}: an example marker before a block "
                                     f"that is not python or bash")
            continue
        indent = len(fence.group("indent"))
        code = "".join(line_[indent:] if line_[:indent].isspace() else line_
                       for line_ in fence.group("code").splitlines(keepends=True))
        example = Example(page, line, language, code)
        for kind, argument in own:
            if kind == "not run":
                if not argument:
                    raise AssertionError(f"{example.where}: 'not run' needs a reason")
                example.run, example.reason = False, argument
            else:
                for part in argument.splitlines() or [""]:
                    old, arrow, new = part.partition("=>")
                    if not arrow or not old.strip():
                        raise AssertionError(f"{example.where}: 'smaller' takes OLD => NEW, "
                                             f"got {part!r}")
                    example.replacements.append((old.strip(), new.strip()))
        examples.append(example)
    for kind, argument in _markers(text[end:]):
        if kind == "files":
            files += argument.split()
    return examples, files


# -- the reader's own files the examples name ------------------------------------------------


def _platform(path: Path) -> None:
    from hexamodel import Platform

    Platform.default().to_file(path)


def _trajectory(path: Path) -> None:
    from hexamodel import Platform, manoeuvre
    from hexamodel.io.trajectory_files import write_trajectory

    write_trajectory(manoeuvre("pedal_turn", Platform.default(), sample_rate=100.0), path)


def _flight(seed: int):
    def write(path: Path) -> None:
        from hexamodel import AircraftMotion
        from hexamodel.io.aircraft_files import write_aircraft_motion

        t = np.arange(0.0, 20.0, 0.01)
        phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, 6)
        force = np.column_stack([1.5 * np.sin(0.4 * t + phase[0]),
                                 0.8 * np.sin(0.7 * t + phase[1]),
                                 -9.80665 + 0.6 * np.sin(1.1 * t + phase[2])])
        rate = np.column_stack([0.08 * np.sin(0.5 * t + phase[3]),
                                0.05 * np.sin(0.3 * t + phase[4]),
                                0.06 * np.sin(0.2 * t + phase[5])])
        write_aircraft_motion(path, AircraftMotion(t, force, rate))
    return write


def _washout_bounds(path: Path) -> None:
    path.write_text('["washout.gain_x"]\nmin = 0.2\nmax = 1.0\n\n["washout.break_yaw"]\n'
                    'min = 0.1\nmax = 2.0\n', encoding="utf-8")


def _design_bounds(path: Path) -> None:
    path.write_text('["base.radius"]\nmin = 0.9\nmax = 1.2\n\n["actuator.max_length"]\n'
                    'min = 2.1\nmax = 2.4\n', encoding="utf-8")


#: The files ``<!-- example files: ... -->`` can ask for, and how each is made.
FILES = {
    "platform.toml": _platform,          # the default platform, as Platform.to_file writes it
    "mine.csv": _trajectory,             # a trajectory file: the pedal turn at 100 Hz
    "flight.csv": _flight(1),            # aircraft-motion files: 20 s of gentle motion
    "flight1.csv": _flight(2),
    "flight2.csv": _flight(3),
    "bounds.toml": _washout_bounds,      # free washout parameters (docs/tuning.md)
    "variables.toml": _design_bounds,    # design variables (docs/design.md)
}


# -- running ---------------------------------------------------------------------------------


def example_env(folder: Path) -> dict[str, str]:
    """The environment of the examples: this checkout's ``hexamodel`` and ``python`` first
    on PATH (wrappers of this interpreter), its packages on PYTHONPATH, no display needed."""
    bin_dir = folder / ".bin"
    bin_dir.mkdir(exist_ok=True)
    for name, command in (("hexamodel", f"{shlex.quote(sys.executable)} -m hexamodel"),
                          ("python", shlex.quote(sys.executable)),
                          ("python3", shlex.quote(sys.executable))):
        wrapper = bin_dir / name
        wrapper.write_text(f'#!/bin/sh\nexec {command} "$@"\n')
        wrapper.chmod(0o755)
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(bin_dir), str(Path(sys.executable).parent),
                                   env.get("PATH", "")])
    env["PYTHONPATH"] = os.pathsep.join([str(ROOT / "src"), str(ROOT / "gui"),
                                         *filter(None, [env.get("PYTHONPATH")])])
    env["QT_QPA_PLATFORM"] = "offscreen"
    env["MPLBACKEND"] = "Agg"
    return env


def prepare(folder: Path, files: list[str]) -> None:
    for name in LINKED:
        (folder / name).symlink_to(ROOT / name)
    (folder / "docs").mkdir()
    for name in files:
        if name not in FILES:
            raise AssertionError(f"example files: no recipe for {name!r} (known: "
                                 f"{', '.join(FILES)})")
        FILES[name](folder / name)


def run_example(example: Example, folder: Path, env: dict[str, str], number: int
                ) -> subprocess.CompletedProcess:
    code = example.runnable_code()
    if example.language == "python":
        script = folder / f"example_{number}.py"
        script.write_text(code, encoding="utf-8")
        command = [sys.executable, script.name]
    else:
        command = ["bash", "-e", "-o", "pipefail", "-c", code]
    return subprocess.run(command, cwd=folder, env=env, capture_output=True, text=True,
                          timeout=TIMEOUT, stdin=subprocess.DEVNULL)


def _page_id(page: Path) -> str:
    return str(page.relative_to(ROOT))


RUN = [page for page in PAGES if any(example.run for example in collect(page)[0])]


#: The environment variable of the shared cluster's scheduler address (see above).
SCHEDULER = "SCHEDULER"


@pytest.mark.parametrize("page", RUN, ids=_page_id)
def test_the_examples_of_the_page_run(page, tmp_path):
    examples, files = collect(page)
    prepare(tmp_path, files)
    run_page(examples, tmp_path, example_env(tmp_path))


def run_page(examples: list[Example], folder: Path, env: dict[str, str]) -> None:
    """Run a page's runnable blocks in order in ``folder``; the first that fails fails. The
    blocks that name ``$SCHEDULER`` share a local cluster of one worker, started before the
    first of them and closed after the last (an idle cluster costs CPU)."""
    users = [number for number, example in enumerate(examples)
             if example.run and SCHEDULER in example.runnable_code()]
    with contextlib.ExitStack() as cluster:
        for number, example in enumerate(examples):
            if not example.run:
                continue
            if users and number == users[0]:
                from hexamodel.analysis.cluster import open_client

                client = cluster.enter_context(open_client(workers=1))
                env = dict(env, **{SCHEDULER: client.scheduler.address})
            done = run_example(example, folder, env, number)
            assert done.returncode == 0, (
                f"{example.where}: the example failed (exit {done.returncode})\n"
                f"--- code ---\n{example.runnable_code()}\n--- stdout ---\n"
                f"{done.stdout[-3000:]}\n--- stderr ---\n{done.stderr[-3000:]}")
            if users and number == users[-1]:
                cluster.close()


# -- the collector itself --------------------------------------------------------------------


def test_the_collector_reads_blocks_and_markers(tmp_path):
    page = tmp_path / "page.md"
    page.write_text(
        "# A page\n<!-- example files: platform.toml -->\n\n```python\nprint(1)\n```\n\n"
        "<!-- example: not run: opens a window -->\n```bash\nhexamodel gui\n```\n\n"
        "<!-- example: smaller: --trials 120 => --trials 4 -->\n"
        "<!-- example: smaller: --duration 60 => --duration 5 -->\n"
        "```bash\nhexamodel tune --trials 120 --duration 60\n```\n\n"
        "```toml\n[base]\n```\n\n```text\nhexamodel [--x]\n```\n\n"
        "- a list item:\n\n    ```bash\n    hexamodel info\n    ```\n",
        encoding="utf-8")
    examples, files = collect(page)
    assert files == ["platform.toml"]
    assert [(e.language, e.run, e.line) for e in examples] == [
        ("python", True, 4), ("bash", False, 9), ("bash", True, 15), ("bash", True, 29)]
    assert examples[3].code == "hexamodel info\n"
    assert examples[1].reason == "opens a window"
    assert examples[2].runnable_code() == "hexamodel tune --trials 4 --duration 5\n"


def test_a_marker_that_no_longer_fits_fails(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- example: smaller: --trials 120 => --trials 4 -->\n"
                    "```bash\nhexamodel tune --trials 40\n```\n", encoding="utf-8")
    (example,), _ = collect(page)
    with pytest.raises(AssertionError, match="is not in the block"):
        example.runnable_code()
    for bad in ("<!-- example: not run -->", "<!-- example: skip: later -->",
                "<!-- example: smaller: --trials 4 -->"):
        page.write_text(f"{bad}\n```bash\nhexamodel\n```\n", encoding="utf-8")
        with pytest.raises(AssertionError):
            collect(page)


def test_a_marker_applies_only_to_the_block_right_after_it(tmp_path):
    page = tmp_path / "page.md"
    page.write_text("<!-- example: not run: a listing -->\n\nSome text.\n\n"
                    "<!-- a comment -->\n```bash\nhexamodel\n```\n", encoding="utf-8")
    (example,), _ = collect(page)
    assert example.run


def test_every_page_has_examples_or_none_to_run():
    """Each page's python and bash blocks are collected (a fence the pattern missed would
    silently escape the test): as many as the page has opening fences of those languages."""
    for page in PAGES:
        text = page.read_text(encoding="utf-8")
        opening = len(re.findall(r"^[ \t]*```(?:python|bash|sh|shell)\b", text, re.MULTILINE))
        assert len(collect(page)[0]) == opening, page


#: The reason of a block not run because another page runs the same commands.
SAME_AS = re.compile(r"the same commands as the first block of (?P<page>\S+), which runs them")


def test_a_block_not_run_as_another_page_s_runs_the_same_commands():
    """A block left out as the same commands as another page's is that: each of its lines is
    one of the other block's as run (an edit of either page that makes them differ fails)."""
    found = 0
    for page in PAGES:
        for example in collect(page)[0]:
            match = SAME_AS.fullmatch(example.reason)
            if match is None:
                continue
            first = collect(ROOT / match.group("page"))[0][0]
            assert first.run, first.where
            lines = {line.strip() for line in first.runnable_code().splitlines()}
            for line in filter(str.strip, example.code.splitlines()):
                assert line.strip() in lines, (example.where, line)
            found += 1
    assert found >= 1
