"""Running the ``hexamodel`` command in a subprocess, optionally with packages hidden, or
through the command line's main in the test's process (:func:`main_in_process`).

A hidden package fails to import for real in that process and in every process it starts
(Dask's workers, multiprocessing's spawned children): a ``sitecustomize`` module put first on
``PYTHONPATH`` installs a meta-path finder that raises ``ModuleNotFoundError`` for it, as an
interpreter without the package would.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"
GUI = ROOT / "gui"

#: The environment variable the ``sitecustomize`` below reads: packages to hide, by comma.
HIDE_VARIABLE = "HEXAMODEL_TEST_HIDDEN_PACKAGES"

SITECUSTOMIZE = f'''
import os
import sys

_HIDDEN = frozenset(filter(None, os.environ.get({HIDE_VARIABLE!r}, "").split(",")))


class _Hidden:
    """Makes the hidden packages (and their sub-modules) fail to import."""

    def find_spec(self, name, path=None, target=None):
        if name.partition(".")[0] in _HIDDEN:
            raise ModuleNotFoundError(f"No module named {{name!r}}", name=name)
        return None


sys.meta_path.insert(0, _Hidden())
'''


def hiding_env(folder: Path, hidden: tuple[str, ...] = ()) -> dict[str, str]:
    """The environment of a subprocess: this checkout first on ``PYTHONPATH`` and, with
    ``hidden``, the ``sitecustomize`` that hides those packages (written into ``folder``)."""
    env = dict(os.environ)
    paths = [str(SRC), str(GUI), *filter(None, [env.get("PYTHONPATH")])]
    if hidden:
        site = folder / "hide-site"
        site.mkdir(exist_ok=True)
        (site / "sitecustomize.py").write_text(SITECUSTOMIZE, encoding="utf-8")
        paths.insert(0, str(site))
        env[HIDE_VARIABLE] = ",".join(hidden)
    env["PYTHONPATH"] = os.pathsep.join(paths)
    env.setdefault("QT_QPA_PLATFORM", "offscreen")
    return env


def hexamodel(*args, cwd: Path | None = None, hidden: tuple[str, ...] = (),
              timeout: float = 300) -> subprocess.CompletedProcess:
    """``python -m hexamodel ARGS`` from this checkout (in ``cwd``), ``hidden`` packages
    failing to import."""
    folder = Path(cwd) if cwd is not None else Path.cwd()
    return subprocess.run([sys.executable, "-m", "hexamodel", *map(str, args)],
                          env=hiding_env(folder, tuple(hidden)), cwd=cwd,
                          capture_output=True, text=True, timeout=timeout)


def error_line(run: subprocess.CompletedProcess) -> str:
    """The one line a refused command printed on stderr (asserting exit status 2, one line,
    no traceback)."""
    assert run.returncode == 2, (run.returncode, run.stdout, run.stderr)
    assert "Traceback" not in run.stderr, run.stderr
    lines = [line for line in run.stderr.splitlines() if line.strip()]
    assert len(lines) == 1, run.stderr
    return lines[0]


def main_in_process(args, cwd, monkeypatch, capfd) -> subprocess.CompletedProcess:
    """``hexamodel ARGS`` as :func:`hexamodel.cli.main` in this process, in ``cwd``: what
    it wrote to the file descriptors 1 and 2 (a logging handler's too) and its exit status,
    without the second of an interpreter's start and the extras' imports that a subprocess
    costs each refusal."""
    from hexamodel.cli import main

    if cwd is not None:
        monkeypatch.chdir(cwd)
    capfd.readouterr()
    try:
        status = main([str(arg) for arg in args])
    except SystemExit as exit_:  # argparse's own refusals
        status = exit_.code
    out, err = capfd.readouterr()
    return subprocess.CompletedProcess(args, status, out, err)
