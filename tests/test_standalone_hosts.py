"""The standalone C FMUs in other hosts: a C host (under valgrind, and cross-compiled with mingw
under wine), libcosim beside JSBSim's flight-model FMU, FMPy's SSP runner, many short FMPy
processes, FMPy's source build."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

pytest.importorskip("fmpy")
pytest.importorskip("pythonfmu")
from fmu_support import ROOT, require_compiler, skip_or_fail  # noqa: E402
from standalone_support import (  # noqa: E402
    HOST_REALS,
    CFmu,
    Reference,
    assert_close,
    host_args,
    pose_signal,
    run,
    standalone,
)

SCRIPTS = ROOT / "tests" / "fmu_scripts"


def _binary(fmu: Path, member: str, dest: Path) -> Path:
    with zipfile.ZipFile(fmu) as archive:
        target = dest / Path(member).name
        target.write_bytes(archive.read(member))
    return target


@pytest.fixture(scope="module")
def fmu2(standalone_fmus):
    return standalone_fmus["2.0"]


@pytest.fixture(scope="module")
def host(tmp_path_factory):
    out = tmp_path_factory.mktemp("host") / "host"
    subprocess.run([*require_compiler(), "-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror",
                    f"-I{standalone.fmi_include_dir()}", str(SCRIPTS / "standalone_host.c"),
                    "-o", str(out), "-lm", "-ldl"], check=True)
    return out


@pytest.fixture(scope="module")
def linux_binary(fmu2, tmp_path_factory):
    return _binary(fmu2, "binaries/linux64/HexaPlatformC.so", tmp_path_factory.mktemp("so"))


def _host_args(binary, mode):
    return host_args(binary, mode)


def _clean_env():
    """No PYTHONPATH, no LD_PRELOAD: nothing of Python reaches the C host."""
    return {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_PRELOAD")}


def _result(stdout: str) -> tuple[str, np.ndarray]:
    lines = dict(line.split(" ", 1) for line in stdout.splitlines() if " " in line)
    words = lines["outputs"].split()
    n_reals = HOST_REALS.count(",") + 1
    reals = np.frombuffer(bytes.fromhex("".join(w[i:i + 2] for w in words[:n_reals]
                                                for i in range(14, -2, -2))), dtype="<f8")
    return lines["checksum"], np.concatenate([reals, [float(w) for w in words[n_reals:]]])


@pytest.mark.parametrize("mode", [0, 1])
def test_c_host_under_valgrind(host, linux_binary, mode):
    if shutil.which("valgrind") is None:
        skip_or_fail("valgrind is not installed")
    completed = subprocess.run(
        ["valgrind", "--error-exitcode=99", "--leak-check=full",
         "--errors-for-leak-kinds=definite,indirect", str(host), *_host_args(linux_binary, mode)],
        capture_output=True, text=True, env=_clean_env(), timeout=300)
    assert completed.returncode == 0, completed.stdout[-2000:] + completed.stderr[-4000:]
    assert "ERROR SUMMARY: 0 errors" in completed.stderr
    assert "status 0" in completed.stdout
    assert "failed: " in completed.stdout  # the NaN step was refused and logged, naming it
    name = "pose.x" if mode == 0 else "aircraft.f_x"
    assert name in completed.stdout


def _wine():
    for name in ("wine64", "wine"):
        if shutil.which(name):
            return shutil.which(name)
    return "/usr/lib/wine/wine64" if Path("/usr/lib/wine/wine64").is_file() else None


@pytest.mark.parametrize("mode", [0, 1])
def test_win64_binary_under_wine(fmu2, host, linux_binary, tmp_path_factory, mode):
    wine, mingw = _wine(), shutil.which("x86_64-w64-mingw32-gcc")
    if wine is None or mingw is None:
        skip_or_fail(f"the win64 test needs wine and mingw-w64 (found wine {wine}, "
                     f"mingw {mingw})")
    dest = tmp_path_factory.mktemp("win64")
    dll = _binary(fmu2, "binaries/win64/HexaPlatformC.dll", dest)
    exe = dest / "host.exe"
    subprocess.run([mingw, "-std=c99", "-O1", "-Wall", "-Wextra", "-Werror", "-static-libgcc",
                    f"-I{standalone.fmi_include_dir()}", str(SCRIPTS / "standalone_host.c"),
                    "-o", str(exe)],
                   check=True)
    env = _clean_env() | {"WINEDEBUG": "-all"}
    completed = subprocess.run([wine, str(exe), *_host_args(dll, mode)],
                               capture_output=True, text=True, env=env, timeout=600)
    assert completed.returncode == 0, completed.stdout[-2000:] + completed.stderr[-2000:]
    native = subprocess.run([str(host), *_host_args(linux_binary, mode)], capture_output=True,
                            text=True, env=_clean_env(), check=True)
    checksum_win, outputs_win = _result(completed.stdout)
    checksum_linux, outputs_linux = _result(native.stdout)
    # The C libraries' sin/cos/atan2 may round differently: equal to 1e-12, bits reported.
    np.testing.assert_allclose(outputs_win, outputs_linux, rtol=1e-12, atol=1e-12)
    print(f"win64 vs linux64, mode {mode}: checksums {checksum_win} {checksum_linux} "
          f"({'bit-identical' if checksum_win == checksum_linux else 'not bit-identical'})")


def test_libcosim_with_jsbsim(fmu2, built_fmu, tmp_path_factory):
    """libcosim runs JSBSim's AH-1S FMU (examples/jsbsim_fmu) with the standalone C platform
    and the pythonfmu one side by side, both fed the flight model's motion; they agree to
    1e-9."""
    pytest.importorskip("libcosimpy")
    pytest.importorskip("jsbsim")
    import importlib.util

    dest = tmp_path_factory.mktemp("cosim")
    spec = importlib.util.spec_from_file_location(
        "jsbsim_fmu_build", ROOT / "examples" / "jsbsim_fmu" / "build.py")
    builder = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(builder)
    flight = builder.build(dest)
    stop, step = 2.0, 0.01
    from fmu_support import run_script

    completed = run_script(SCRIPTS / "standalone_libcosim.py", str(fmu2), str(built_fmu),
                           str(flight), str(dest / "runs.npz"), str(stop), str(step))
    assert completed.returncode == 0, completed.stderr[-3000:]
    runs = np.load(dest / "runs.npz")
    assert runs["c"].shape == (int(stop / step), len(runs["names"]))
    for j, name in enumerate(runs["names"]):
        scale = np.max(np.abs(runs["python"][:, j]))
        np.testing.assert_allclose(runs["c"][:, j], runs["python"][:, j], rtol=1e-9,
                                   atol=1e-9 * scale + 1e-300, err_msg=str(name))
    assert np.ptp(runs["c"][:, list(runs["names"]).index("cue.f_z")]) > 0.0


SSD = """<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription version="1.0" name="heave"
    xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon"
    xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription">
  <ssd:System name="root">
    <ssd:Connectors>
      <ssd:Connector name="heave" kind="input"><ssc:Real/></ssd:Connector>
      <ssd:Connector name="force" kind="output"><ssc:Real/></ssd:Connector>
    </ssd:Connectors>
    <ssd:Elements>
      <ssd:Component name="platform" source="resources/HexaPlatformC.fmu"
          type="application/x-fmu-sharedlibrary">
        <ssd:Connectors>
          <ssd:Connector name="pose.z" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="leg.force[1]" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startConnector="heave" endElement="platform" endConnector="pose.z"/>
      <ssd:Connection startElement="platform" startConnector="leg.force[1]"
          endConnector="force"/>
    </ssd:Connections>
  </ssd:System>
</ssd:SystemStructureDescription>
"""


def test_fmpy_ssp_runner(fmu2, tmp_path):
    """FMPy's SSP runner (fmpy.ssp) runs the standalone FMU in a system: a heave input through
    a connection, the leg force out; it settles at the core's static force."""
    from fmpy.ssp.simulation import simulate_ssp

    from hexamodel import Platform

    ssp = tmp_path / "heave.ssp"
    with zipfile.ZipFile(ssp, "w") as archive:
        archive.writestr("SystemStructure.ssd", SSD)
        archive.write(fmu2, "resources/HexaPlatformC.fmu")
    heave = 0.05
    result = simulate_ssp(str(ssp), stop_time=0.1, step_size=1e-3,
                          input={"heave": lambda t: heave})
    platform = Platform.default()
    expected = platform.static_leg_forces(platform.absolute_pose([0, 0, heave, 0, 0, 0]))[0]
    assert result["time"][-1] == pytest.approx(0.099)
    assert result["platform.leg.force[1]"][-1] == pytest.approx(expected, rel=1e-9)


_PROCESSES = """
import os
import sys

import fmpy


def child(path):
    result = fmpy.simulate_fmu(path, stop_time=0.05, output_interval=1e-3,
                               start_values={"pose.z": 0.05}, output=["leg.force[1]"])
    assert result["time"][-1] > 0.049


def parent(path, count):
    failed = []
    for k in range(count):
        pid = os.fork()
        if pid == 0:
            return child(path)   # then this script ends, as any would: finalisation, exit
        status = os.waitstatus_to_exitcode(os.waitpid(pid, 0)[1])
        if status != 0:
            failed.append(f"process {k}: exit {status}")
    print(f"{count - len(failed)} of {count} exited 0")
    if failed:
        sys.exit("; ".join(failed))


parent(sys.argv[1], int(sys.argv[2]))
"""


#: Processes of test_many_processes: enough for an exit-time fault of a few per cent to show
#: (1 - 0.95**40 = 87 %).
PROCESSES = 40


def test_many_processes(fmu2):
    """Consecutive Python processes simulating the FMU all exit 0: each forked from one that
    imported FMPy (the interpreter's start is not under test, so it is paid once), each loads
    the FMU, simulates it and ends as a script does (the interpreter's finalisation, the
    library's unloading at exit, exit status 0, no signal)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    done = subprocess.run([sys.executable, "-c", _PROCESSES, str(fmu2), str(PROCESSES)],
                          env=env, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout[-1000:] + done.stderr[-3000:]
    assert f"{PROCESSES} of {PROCESSES} exited 0" in done.stdout


@pytest.mark.parametrize("version, configuration", [("2.0", "Release"), ("3.0", "Debug")])
def test_fmpy_builds_from_sources(standalone_fmus, version, configuration, tmp_path):
    """The FMU without its binaries, built by fmpy.build.build_platform_binary, runs and gives
    the same numbers as the Python core. Each version's own source list (FMI 2.0's
    modelDescription.xml, FMI 3.0's buildDescription.xml) is read by FMPy's CMake project;
    FMI 2.0 in FMPy's default Release build, FMI 3.0 in its Debug build (the same sources
    at -O0 with assertions on: 12.5 -> 2.8 CPU-s of compiling)."""
    from fmpy.build import build_platform_binary
    unzipdir = tmp_path / "unzipped"
    with zipfile.ZipFile(standalone_fmus[version]) as archive:
        archive.extractall(unzipdir)
    shutil.rmtree(unzipdir / "binaries")
    (tmp_path / "build").mkdir()
    build_platform_binary(unzipdir, build_dir=tmp_path / "build", configuration=configuration)
    rebuilt = tmp_path / "rebuilt.fmu"
    with zipfile.ZipFile(rebuilt, "w") as archive:
        for path in sorted(unzipdir.rglob("*")):
            if path.is_file():
                archive.write(path, path.relative_to(unzipdir).as_posix())
    signal = lambda k: pose_signal(k, False)  # noqa: E731
    expected = run(Reference(), {}, signal, 200)
    c = CFmu(rebuilt)
    try:
        actual = run(c, {}, signal, 200)
    finally:
        c.free()
    assert_close(actual, expected)
