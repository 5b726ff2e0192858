"""``hexamodel demo`` and the FMU builder's staleness rule."""

from __future__ import annotations

import csv
import os
import shutil
import subprocess
import sys
import zipfile

import pytest
from cli_support import main_in_process
from fmu_support import checkout_env

pytest.importorskip("pythonfmu")
pytest.importorskip("fmpy")
pytest.importorskip("matplotlib")


def test_demo_cosimulates_a_given_fmu_and_writes_results(built_fmu, tmp_path):
    fmu = shutil.copy2(built_fmu, tmp_path / "HexaPlatform.fmu")
    output = tmp_path / "out"
    command = [sys.executable, "-m", "hexamodel", "demo", "--output", str(output),
               "--fmu", str(fmu)]
    first = subprocess.run(command, env=checkout_env(), capture_output=True, text=True,
                           timeout=300, cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    assert f"using {fmu}" in first.stdout
    assert "feasible: every leg inside" in first.stdout
    assert "the FMU counted 0 steps outside them" in first.stdout
    assert "the FMU says: stepping " in first.stdout  # compiled or Python, it says which
    for leg in range(1, 7):
        assert f"\n  {leg} " in first.stdout
    with (output / "demo_results.csv").open() as handle:
        rows = list(csv.reader(handle))
    header = rows[0]
    assert header[0] == "t" and "leg.force[6]" in header and "limits.violations" in header
    assert len(rows) - 1 >= 20_001  # at least 20 s at 1 ms
    assert float(rows[-1][0]) >= 20.0
    png = (output / "demo_plot.png").read_bytes()
    assert png.startswith(b"\x89PNG") and len(png) > 20_000


def test_demo_bad_config_is_a_one_line_error(tmp_path, monkeypatch, capfd):
    config = tmp_path / "bad.toml"
    config.write_text("[payload]\nmass = -5.0\n")
    completed = main_in_process(["demo", "--config", config, "--output", tmp_path], None,
                                monkeypatch, capfd)
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and "payload.mass" in completed.stderr


def test_a_given_fmu_older_than_the_sources_is_used_as_it_is(built_fmu, tmp_path):
    from hexamodel.fmi.build import ensure_fmu, sources

    mine = shutil.copy2(built_fmu, tmp_path / "mine.fmu")
    oldest = min(path.stat().st_mtime for path in sources())
    os.utime(mine, (oldest - 10, oldest - 10))
    content = mine.read_bytes()
    assert ensure_fmu(mine) == (mine, False)
    assert mine.stat().st_mtime == oldest - 10 and mine.read_bytes() == content


def test_the_default_fmu_is_built_when_missing_and_then_reused(tmp_path, monkeypatch):
    from hexamodel.fmi.build import bundled_kernel, ensure_fmu

    # A compiler that fails: the FMU is built without the compiled step (a C compile, not
    # what is tested here, and the build's own fallback)
    monkeypatch.setenv("CC", str(tmp_path / "no-such-cc"))
    default = tmp_path / "out" / "HexaPlatform.fmu"
    path, built = ensure_fmu(default=default)
    assert built and path == default and path.is_file() and bundled_kernel(path) is None
    assert ensure_fmu(default=default) == (path, False)


@pytest.mark.parametrize("content", [None, b"not a zip\n"])
def test_demo_with_a_missing_or_broken_fmu_is_a_one_line_error(tmp_path, content, monkeypatch,
                                                               capfd):
    fmu = tmp_path / "junk.fmu"
    if content is not None:
        fmu.write_bytes(content)
    completed = main_in_process(["demo", "--fmu", fmu, "--output", tmp_path / "out"], None,
                                monkeypatch, capfd)
    assert completed.returncode == 2
    assert completed.stderr.count("\n") == 1 and "Traceback" not in completed.stderr
    assert str(fmu) in completed.stderr
    assert (content is not None) == fmu.exists()  # nothing built in its place


def test_fmu_is_stale_when_older_than_any_source(built_fmu, tmp_path):
    from hexamodel.fmi.build import PACKAGE, SLAVE, is_stale, sources
    from hexamodel.fmi.sources import FMU_SOURCE_DIR

    assert SLAVE in sources() and FMU_SOURCE_DIR / "hexa_fmu.c" in sources()
    assert all({PACKAGE, FMU_SOURCE_DIR} & set(path.parents) for path in sources())
    assert not is_stale(built_fmu)
    built_fmu = shutil.copy2(built_fmu, tmp_path / "copy.fmu")
    oldest = min(path.stat().st_mtime for path in sources())
    os.utime(built_fmu, (oldest - 10, oldest - 10))
    assert is_stale(built_fmu)
    assert is_stale(built_fmu.with_name("missing.fmu"))


def test_demo_reports_a_refused_step_in_one_line(tmp_path, monkeypatch, capsys):
    # The FMU refusing a step (here: the host's exception, faked) is the CLI's one-line error.
    import hexamodel.fmi.build
    import hexamodel.fmi.host
    from hexamodel.cli import main
    from hexamodel.errors import FmuStepError

    def refuse(fmu, trajectory, start_values=None, exact_derivatives=False):
        message = "doStep at t = 0.25 s failed: internal error:\nTraceback ...\nValueError: boom"
        raise FmuStepError(0.25, 3, [(3, "logStatusError", message)], [message])

    fmu = tmp_path / "HexaPlatform.fmu"
    zipfile.ZipFile(fmu, "w").close()  # an archive (the command checks --fmu is one)
    monkeypatch.setattr(hexamodel.fmi.host, "co_simulate", refuse)
    monkeypatch.setattr(hexamodel.fmi.build, "ensure_fmu", lambda given, default: (given, False))
    assert main(["demo", "--fmu", str(fmu), "--output", str(tmp_path / "out")]) == 2
    error = capsys.readouterr().err
    assert error.count("\n") == 1 and "Traceback" not in error
    assert "t = 0.25 s" in error and "ValueError: boom" in error
