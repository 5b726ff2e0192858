"""Running the ``hexamodel`` command in a subprocess, optionally with packages hidden, or
through the command line's main in the test's process (:func:`main_in_process`).

A hidden package fails to import for real in that process and in every process it starts
(Dask's workers, multiprocessing's spawned children): a ``sitecustomize`` module put first on
``PYTHONPATH`` installs a meta-path finder that raises ``ModuleNotFoundError`` for it, as an
interpreter without the package would.

:func:`hexamodel_forked` runs many such commands from one interpreter: it imports
``hexamodel.cli`` and every command's module once (what ``python -m hexamodel --help``
imports, a superset of what a command line naming its command imports), then forks a child
per command, which hides the command's packages as the ``sitecustomize`` does and runs
``main``. A child first checks that no hidden package was imported before it was hidden (by
``hexamodel.cli``'s own imports), so a command cannot pass on a package a fresh interpreter
would not have had.
"""

from __future__ import annotations

import json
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


#: The forking runner of :func:`hexamodel_forked`: reads the commands (JSON) on stdin, writes
#: each one's exit status on stdout, its output into the files it was given.
FORKED_RUNNER = '''
import json
import os
import runpy
import sys
import traceback

import hexamodel.cli

hexamodel.cli.build_parser()  # every command's module, as --help imports them

for case in json.loads(sys.stdin.read()):
    pid = os.fork()
    if pid == 0:
        status = 1
        try:
            for fd, name in ((1, "stdout"), (2, "stderr")):
                os.dup2(os.open(case[name], os.O_WRONLY | os.O_CREAT | os.O_TRUNC), fd)
            os.environ.clear()
            os.environ.update(case["env"])
            os.chdir(case["cwd"])
            hidden = frozenset(case["hidden"])
            early = sorted(name for name in sys.modules if name.partition(".")[0] in hidden)
            if early:
                raise AssertionError(f"imported before it was hidden: {early}")
            site = case["env"]["PYTHONPATH"].split(os.pathsep)[0]  # the hiding finder
            runpy.run_path(os.path.join(site, "sitecustomize.py"))
            sys.argv = ["hexamodel", *case["args"]]
            try:
                status = hexamodel.cli.main(case["args"])
            except SystemExit as exit_:
                code = 0 if exit_.code is None else exit_.code
                status = code if isinstance(code, int) else 1
        except BaseException:
            traceback.print_exc()
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os._exit(status)
    _, code = os.waitpid(pid, 0)
    print(os.waitstatus_to_exitcode(code), flush=True)
'''


def hexamodel_forked(cases: list[tuple[tuple[str, ...], Path, tuple[str, ...]]],
                     timeout: float = 300) -> list[subprocess.CompletedProcess]:
    """``python -m hexamodel ARGS`` in ``cwd`` with ``hidden`` packages failing to import, for
    each ``(args, cwd, hidden)`` of ``cases`` (each with at least one hidden package), as
    :func:`hexamodel` runs them, but forked from one interpreter (see above): the same
    results without an interpreter's start and import of the core per command."""
    requests = []
    for number, (args, cwd, hidden) in enumerate(cases):
        folder = Path(cwd)
        output = folder.parent / f"{folder.name}-forked-{number}"
        output.mkdir()
        requests.append({"args": list(map(str, args)), "cwd": str(folder),
                         "hidden": list(hidden), "env": hiding_env(folder, tuple(hidden)),
                         "stdout": str(output / "stdout"), "stderr": str(output / "stderr")})
    done = subprocess.run([sys.executable, "-c", FORKED_RUNNER], input=json.dumps(requests),
                          env=hiding_env(Path.cwd()), capture_output=True, text=True,
                          timeout=timeout)
    assert done.returncode == 0, done.stderr
    statuses = [int(line) for line in done.stdout.split()]
    assert len(statuses) == len(cases), done.stdout
    return [subprocess.CompletedProcess(request["args"], status,
                                        Path(request["stdout"]).read_text(),
                                        Path(request["stderr"]).read_text())
            for request, status in zip(requests, statuses, strict=True)]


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
