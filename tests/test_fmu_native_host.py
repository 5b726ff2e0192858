"""HexaPlatform.fmu from a non-Python host (a small C program), set up as docs/fmu.md says
(The pythonfmu FMU from a non-Python host on Linux)."""

from __future__ import annotations

import os
import subprocess
import sys
import sysconfig
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmu_support import ROOT, require_compiler, skip_or_fail

from hexamodel import Platform

pytest.importorskip("fmpy")


def native_host_env() -> dict[str, str]:
    """LD_PRELOAD the interpreter's libpython, PYTHONPATH at numpy's site-packages."""
    library = Path(sysconfig.get_config_var("LIBDIR") or "") / (
        sysconfig.get_config_var("LDLIBRARY") or "")
    if not sysconfig.get_config_var("Py_ENABLE_SHARED") or not library.is_file():
        pytest.skip("this Python has no shared libpython to preload")
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["LD_PRELOAD"] = str(library)
    env["PYTHONPATH"] = str(Path(np.__file__).resolve().parents[1])
    return env


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux host")
def test_c_host_runs_the_fmu(built_fmu, tmp_path):
    compiler = require_compiler()[0]
    env = native_host_env()
    host = tmp_path / "c_host"
    subprocess.run([compiler, "-O1", "-o", str(host),
                    str(ROOT / "tests" / "fmu_scripts" / "c_host.c"), "-ldl"], check=True)
    unpacked = tmp_path / "fmu"
    zipfile.ZipFile(built_fmu).extractall(unpacked)
    from fmpy import read_model_description

    description = read_model_description(str(built_fmu))
    refs = {v.name: v.valueReference for v in description.modelVariables}
    assert [refs[f"leg.force[{i}]"] for i in range(1, 7)] == list(
        range(refs["leg.force[1]"], refs["leg.force[1]"] + 6))
    heave = 0.05
    completed = subprocess.run(
        [str(host), str(unpacked / "binaries" / "linux64" / "HexaPlatform.so"),
         (unpacked / "resources").as_uri(), description.guid, "50", str(refs["pose.z"]),
         str(refs["leg.force[1]"]), str(heave)],
        env=env, capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stdout + completed.stderr
    line = next(line for line in completed.stdout.splitlines() if line.startswith("status"))
    forces = np.array([float(x) for x in line.split()[3:]])
    platform = Platform.default()
    expected = platform.static_leg_forces(platform.absolute_pose([0, 0, heave, 0, 0, 0]))
    np.testing.assert_allclose(forces, expected, rtol=1e-9)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux host")
def test_pythonfmu_reads_freed_memory_at_exit(built_fmu, tmp_path):
    """pythonfmu 0.7's known exit-time bug, recorded: a host that ends with exit() (not
    _exit) after freeing the instance runs the FMU binary's finalizer, which reads memory
    the exit handlers freed (allocated in pythonfmu::createInstance). Expected to fail under
    valgrind; when a pythonfmu release fixes it this test fails: then drop the os._exit /
    _exit workaround from docs/fmu.md and the test scripts."""
    import shutil as shell

    compiler = require_compiler()[0]
    if shell.which("valgrind") is None:
        skip_or_fail("valgrind is not installed")
    env = native_host_env()
    host = tmp_path / "c_host"
    subprocess.run([compiler, "-O1", "-g", "-o", str(host),
                    str(ROOT / "tests" / "fmu_scripts" / "c_host.c"), "-ldl"], check=True)
    unpacked = tmp_path / "fmu"
    zipfile.ZipFile(built_fmu).extractall(unpacked)
    from fmpy import read_model_description

    description = read_model_description(str(built_fmu))
    refs = {v.name: v.valueReference for v in description.modelVariables}
    # The slave's modules compiled to bytecode first, outside valgrind, where the embedded
    # interpreter finds them (the bug is in pythonfmu's exit, not in compiling Python)
    subprocess.run([sys.executable, "-m", "compileall", "-q", str(unpacked / "resources")],
                   check=True)
    completed = subprocess.run(
        ["valgrind", "--error-exitcode=99", "--num-callers=12",
         "--undef-value-errors=no", str(host),  # only addressing errors matter here: -17% CPU
         str(unpacked / "binaries" / "linux64" / "HexaPlatform.so"),
         (unpacked / "resources").as_uri(), description.guid, "5", str(refs["pose.z"]),
         str(refs["leg.force[1]"]), "0.05", "exit"],
        env=env, capture_output=True, text=True, timeout=600)
    assert "status 0 forces" in completed.stdout  # the run itself is complete
    records = completed.stderr.split("\n==")
    after_exit = [r for r in completed.stderr.split("Invalid read")[1:]
                  if "finalizePythonInterpreter" in r.split("Address")[0]]
    assert after_exit, ("pythonfmu's finalizer no longer reads freed memory at exit: a fixed "
                        "release? Update docs/fmu.md\n" + completed.stderr[-3000:])
    assert "pythonfmu::createInstance" in after_exit[0] and "exit" in after_exit[0]
    assert records and completed.returncode == 99
