"""Standalone HexaPlatform FMUs: the model in C, no Python at run time.

From the one variable table (:data:`hexamodel.fmi.variables.VARIABLES`) this module writes the
FMI 2.0 and FMI 3.0 model descriptions, FMI 3.0's ``buildDescription.xml`` and the C header
``hexa_variables.h`` (value reference -> name, type, group, slot, start; generated at build
time, never stored), so that the C side holds no hand-written copy of the table;
:func:`build_fmus` compiles the FMI entry points (``fmu_src/``: ``fmi2.c``/``fmi3.c`` over
``hexa_fmu.c``, :mod:`hexamodel.fmi.sources`) with the C step library (``step/csrc``,
``hexa_model.h``) for linux64 and, where ``x86_64-w64-mingw32-gcc`` is found, win64, and
zips ``HexaPlatformC.fmu`` (FMI 2.0) and ``HexaPlatformC3.fmu`` (FMI 3.0), sources included,
so that an importer can also rebuild the binary for its own platform (FMPy's
``build_platform_binary``, for one).

Value references follow the table order (those of the pythonfmu ``HexaPlatform.fmu``); FMI
3.0's independent variable ``time`` comes after the table. The FMI headers are FMPy's
(``fmpy/c-code``), read at build time.

``hexamodel build-fmu`` builds these beside the pythonfmu FMU; ``python -m
hexamodel.fmi.standalone DIST_DIR [--platform linux64]`` builds only these.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import uuid
import zipfile
from pathlib import Path
from xml.etree.ElementTree import Element, SubElement, indent, tostring

from hexamodel.fmi import variables as TABLE
from hexamodel.fmi.sources import FMU_SOURCE_DIR
from hexamodel.model.parameter_table import PARAMETERS
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS
from hexamodel.step import contract
from hexamodel.step.native import SOURCE_DIR as STEP_SOURCE_DIR

#: The FMI layer's C sources (``fmu_src/``; in a wheel, inside the package).
FMI_SOURCE_DIR = FMU_SOURCE_DIR
FMI2_IDENTIFIER = "HexaPlatformC"
FMI3_IDENTIFIER = "HexaPlatformC3"
MODEL_NAME = "HexaPlatform"
DESCRIPTION = ("Stewart-Gough motion platform of a helicopter flight simulator: leg lengths, "
               "speeds and actuator forces for commanded poses (hexamodel, standalone C)")
GENERATION_TOOL = "hexamodel standalone FMU generator"
STEP_SIZE = 1e-3
STOP_TIME = 10.0
HEADER = "hexa_variables.h"
#: The FMI layer's own sources (FMI_SOURCE_DIR); each FMU adds its entry points.
COMMON_SOURCES = ("hexa_fmu.h", "hexa_fmu.c")
ENTRY_POINTS = {"2.0": "fmi2.c", "3.0": "fmi3.c"}
#: Log categories, in the order of their bits in hexa_fmu.c.
LOG_CATEGORIES = (
    ("logStatusWarning", "Log messages with status warning."),
    ("logStatusError", "Log messages with status error (sent whenever the importer gave a "
                       "logger, whatever the debug-logging setting)."),
    ("logInfo", "Log informative messages of the life cycle (initialisation, reset, state)."),
    ("logAll", "Log all messages."),
)
#: Storage groups of the table (hexamodel.fmi.variables.Variable.group), as the C enum.
GROUPS = ("parameter", "flag", "mode", "washout", "input", "aircraft", "output", "status",
          "cueing", "cueing_status")
#: The (group, type) pairs hexa_fmu.c stores; "status" is limits.ok then limits.violations.
_STORAGE = {(group, "Real") for group in ("parameter", "washout", "input", "aircraft",
                                          "output", "cueing")}
_STORAGE |= {("mode", "Integer"), ("status", "Integer"), ("flag", "Boolean"),
             ("status", "Boolean"), ("cueing_status", "Boolean")}
_FMI3_TYPES = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean"}
#: Where each platform's binary goes (FMI 2.0 name, FMI 3.0 name), its compiler and flags.
PLATFORMS = {
    "linux64": ("linux64", "x86_64-linux", ".so", "gcc",
                ["-fPIC", "-Wl,--no-undefined"], ["-lm"]),
    # The same DLL from every build: no link time in the PE header, and the default image
    # base rather than one hashed from the output's (temporary) path.
    "win64": ("win64", "x86_64-windows", ".dll", "x86_64-w64-mingw32-gcc",
              ["-static-libgcc", "-Wl,--no-undefined", "-Wl,--no-insert-timestamp",
               "-Wl,--disable-auto-image-base"], []),
}
#: Bit-reproducible floating point: no fast-math, no fused multiply-adds (as the core's numpy).
CFLAGS = ["-std=c99", "-O2", "-shared", "-fvisibility=hidden", "-fno-fast-math",
          "-ffp-contract=off", "-Wall", "-Wextra"]


#: The storage size of each group, as the step contract and the parameter tables have it
#: (hexa_fmu.c checks the same against hexa_model.h when it compiles).
GROUP_SIZES = {"parameter": len(PARAMETERS), "washout": len(WASHOUT_PARAMETERS),
               "input": len(contract.INPUTS), "aircraft": len(contract.AIRCRAFT_INPUTS),
               "output": len(contract.OUTPUTS), "status": len(contract.STATUS),
               "cueing": len(contract.CUEING_OUTPUTS), "cueing_status": 1, "flag": 1,
               "mode": 1}


def instantiation_token(table, fmi_version: str) -> str:
    """A GUID that changes whenever the variable table or the FMI version does."""
    text = repr((fmi_version, table.VARIABLES))
    return "{" + str(uuid.uuid5(uuid.NAMESPACE_URL, "hexamodel:" + text)) + "}"


def _log_categories() -> Element:
    categories = Element("LogCategories")
    for name, text in LOG_CATEGORIES:
        SubElement(categories, "Category", name=name, description=text)
    return categories


def _root(table, fmi_version: str) -> Element:
    token = "guid" if fmi_version == "2.0" else "instantiationToken"
    return Element("fmiModelDescription", {
        "fmiVersion": fmi_version, "modelName": MODEL_NAME,
        token: instantiation_token(table, fmi_version), "description": DESCRIPTION,
        "author": "hexamodel", "generationTool": GENERATION_TOOL,
        "variableNamingConvention": "structured"})


def _xml(root: Element) -> bytes:
    indent(root)
    return b'<?xml version="1.0" encoding="UTF-8"?>\n' + tostring(root, encoding="utf-8") + b"\n"


def model_description_2(table, sources: list[str]) -> bytes:
    """FMI 2.0 ``modelDescription.xml``; ``sources`` are the C files of ``SourceFiles``."""
    root = _root(table, "2.0")
    cosim = SubElement(root, "CoSimulation", {
        "modelIdentifier": FMI2_IDENTIFIER, "needsExecutionTool": "false",
        "canHandleVariableCommunicationStepSize": "true", "canInterpolateInputs": "false",
        "maxOutputDerivativeOrder": "0", "canRunAsynchronuously": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false",
        "canNotUseMemoryManagementFunctions": "false", "canGetAndSetFMUstate": "true",
        "canSerializeFMUstate": "true", "providesDirectionalDerivative": "false"})
    files = SubElement(cosim, "SourceFiles")
    for name in sources:
        SubElement(files, "File", name=name)
    root.append(table.unit_definitions())
    root.append(_log_categories())
    SubElement(root, "DefaultExperiment", startTime="0.0", stopTime=TABLE.number(STOP_TIME),
               stepSize=TABLE.number(STEP_SIZE))
    variables = SubElement(root, "ModelVariables")
    outputs = []
    for vr, v in enumerate(table.VARIABLES):
        scalar = SubElement(variables, "ScalarVariable", {
            "name": v.name, "valueReference": str(vr), "description": v.description,
            "causality": v.causality, "variability": v.variability})
        SubElement(scalar, v.type, table.attributes(v))
        if v.causality == "output":
            outputs.append(vr + 1)  # FMI 2.0 refers to variables by their 1-based index
    structure = SubElement(root, "ModelStructure")
    for section in ("Outputs", "InitialUnknowns"):
        element = SubElement(structure, section)
        for index in outputs:
            SubElement(element, "Unknown", index=str(index))
    return _xml(root)


def model_description_3(table) -> bytes:
    """FMI 3.0 ``modelDescription.xml``."""
    root = _root(table, "3.0")
    SubElement(root, "CoSimulation", {
        "modelIdentifier": FMI3_IDENTIFIER, "needsExecutionTool": "false",
        "canBeInstantiatedOnlyOncePerProcess": "false", "canGetAndSetFMUState": "true",
        "canSerializeFMUState": "true", "providesDirectionalDerivatives": "false",
        "providesAdjointDerivatives": "false", "canHandleVariableCommunicationStepSize": "true",
        "hasEventMode": "false", "providesIntermediateUpdate": "false"})
    root.append(table.unit_definitions(extra=("s",)))
    root.append(_log_categories())
    SubElement(root, "DefaultExperiment", startTime="0.0", stopTime=TABLE.number(STOP_TIME),
               stepSize=TABLE.number(STEP_SIZE))
    variables = SubElement(root, "ModelVariables")
    SubElement(variables, "Float64", {
        "name": "time", "valueReference": str(len(table.VARIABLES)),
        "description": "simulation time", "causality": "independent",
        "variability": "continuous", "unit": "s"})
    outputs = []
    for vr, v in enumerate(table.VARIABLES):
        attributes = {"name": v.name, "valueReference": str(vr), "description": v.description,
                      "causality": v.causality, "variability": v.variability}
        SubElement(variables, _FMI3_TYPES[v.type], {**attributes, **table.attributes(v)})
        if v.causality == "output":
            outputs.append(vr)
    structure = SubElement(root, "ModelStructure")
    for section in ("Output", "InitialUnknown"):
        for vr in outputs:
            SubElement(structure, section, valueReference=str(vr))
    return _xml(root)


def build_description_3(sources: list[str]) -> bytes:
    """FMI 3.0 ``sources/buildDescription.xml``: the C files of one build configuration."""
    root = Element("fmiBuildDescription", fmiVersion="3.0")
    configuration = SubElement(root, "BuildConfiguration", modelIdentifier=FMI3_IDENTIFIER)
    files = SubElement(configuration, "SourceFileSet", language="C99")
    for name in sources:
        SubElement(files, "SourceFile", name=name)
    return _xml(root)


def _snake(name: str) -> str:
    return re.sub(r"(?<!^)([A-Z])", r"_\1", name).lower()


def variables_header(table) -> str:
    """``hexa_variables.h``: the table for the C side, indexed by value reference."""
    counts = {group: sum(v.group == group for v in table.VARIABLES) for group in GROUPS}
    if counts != GROUP_SIZES:
        raise ValueError(f"the variable table's groups {counts} do not match the step "
                         f"contract's sizes {GROUP_SIZES}")
    for v in table.VARIABLES:  # hexa_fmu.c stores each (group, type) pair in one place
        if (v.group, v.type) not in _STORAGE or (v.group == "status" and v.type
                                                  != ("Boolean", "Integer")[v.slot]):
            raise ValueError(f"{v.name}: the C layer has no storage for a {v.type} in "
                             f"group {v.group!r}, slot {v.slot}")
    rows = []
    for vr, v in enumerate(table.VARIABLES):
        start = 0.0 if v.start is None else float(v.start)
        rows.append(f"    {{{json.dumps(v.name)}, HEXA_{v.type.upper()}, "
                    f"HEXA_GROUP_{v.group.upper()}, {v.slot}, {TABLE.number(start)}}}, /* {vr} */")
    lines = [
        "/* Generated by hexamodel.fmi.standalone from hexamodel.fmi.variables.VARIABLES: do not",
        "   edit (written at build time, not stored).",
        "   The variable table for the C side, indexed by value reference (hexa_fmu.c reads the",
        "   table; the entry points use the macros). */",
        "#ifndef HEXA_VARIABLES_H",
        "#define HEXA_VARIABLES_H",
        "",
        f'#define HEXA_FMI2_GUID "{instantiation_token(table, "2.0")}"',
        f'#define HEXA_FMI3_TOKEN "{instantiation_token(table, "3.0")}"',
        f"#define HEXA_VARIABLES {len(table.VARIABLES)}",
        "/* FMI 3.0's independent variable, after the table. */",
        f"#define HEXA_TIME_VR {len(table.VARIABLES)}",
        "/* doStep's rule: t = t_prev + h_prev to this relative rounding",
        "   (hexamodel.step.contract.COMMUNICATION_TOLERANCE). */",
        f"#define HEXA_TIME_TOLERANCE {TABLE.number(contract.COMMUNICATION_TOLERANCE)}",
        "",
        "/* Variables per group: checked against hexa_model.h's sizes in hexa_fmu.c. */",
        *(f"#define HEXA_COUNT_{group.upper()} {counts[group]}" for group in GROUPS),
        "",
        "enum hexa_type { HEXA_REAL, HEXA_INTEGER, HEXA_BOOLEAN };",
        "enum hexa_group {",
        *(f"    HEXA_GROUP_{group.upper()}," for group in GROUPS),
        "};",
        "",
        "typedef struct {",
        "    const char *name;",
        "    unsigned char type, group, slot;",
        "    double start; /* 0 for the outputs, which have none */",
        "} hexa_variable;",
        "",
        "static const hexa_variable hexa_variables[HEXA_VARIABLES] = {",
        *rows,
        "};",
        "",
        "/* The model descriptions' LogCategories, in the order of their bits. */",
        "enum hexa_log_category {",
        *(f"    HEXA_{_snake(name).upper()}," for name, _ in LOG_CATEGORIES),
        "    HEXA_LOG_CATEGORIES",
        "};",
        "static const char *const hexa_log_categories[HEXA_LOG_CATEGORIES] = {",
        *(f'    "{name}",' for name, _ in LOG_CATEGORIES),
        "};",
        "",
        "#endif",
        "",
    ]
    return "\n".join(lines)


def fmi_include_dir() -> Path:
    """FMPy's copy of the FMI 2.0 and 3.0 headers (``fmpy/c-code``)."""
    import fmpy
    return Path(fmpy.__file__).resolve().parent / "c-code"


def available_platforms() -> list[str]:
    """The platforms whose compiler this machine has."""
    return [name for name, spec in PLATFORMS.items() if shutil.which(spec[3])]


def compile_binary(sources: list[Path], output: Path, platform: str) -> str:
    """Compile ``sources`` into the shared library ``output``; returns the compiler's messages.

    Raises
    ------
    OSError
        If the compiler is missing or fails.
    """
    _, _, _, compiler, flags, libraries = PLATFORMS[platform]
    if shutil.which(compiler) is None:
        raise OSError(f"no {compiler} for {platform}")
    includes = sorted({str(path.parent) for path in sources} | {str(fmi_include_dir())})
    command = [compiler, *CFLAGS, *flags, *(f"-I{d}" for d in includes), "-o", str(output),
               *(str(path) for path in sources if path.suffix == ".c"), *libraries]
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode != 0:
        raise OSError(f"{compiler} failed:\n{result.stderr}")
    return result.stderr


def _zip(fmu: Path, files: dict[str, bytes]) -> None:
    """A reproducible archive: sorted names, fixed dates."""
    with zipfile.ZipFile(fmu, "w", zipfile.ZIP_DEFLATED) as archive:
        for name in sorted(files):
            info = zipfile.ZipInfo(name, date_time=(1980, 1, 1, 0, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            archive.writestr(info, files[name])


def step_sources() -> list[Path]:
    """The C step library's files (``hexamodel/step/csrc``: every ``*.c`` and ``*.h``)."""
    return sorted(STEP_SOURCE_DIR.glob("*.c")) + sorted(STEP_SOURCE_DIR.glob("*.h"))


def build_fmus(dist: str | os.PathLike, platforms: list[str] | None = None,
               versions: tuple[str, ...] = ("2.0", "3.0")) -> dict[str, Path]:
    """Build ``HexaPlatformC.fmu`` (FMI 2.0) and ``HexaPlatformC3.fmu`` (FMI 3.0) in ``dist``.

    Parameters
    ----------
    dist : path
        Output directory (created if needed).
    platforms : list of str, optional
        Among ``"linux64"``, ``"win64"``; default: those whose compiler is installed.
    versions : tuple of str
        The FMI versions to build.

    Returns
    -------
    dict
        FMI version ("2.0", "3.0") -> the FMU written. Compiler warnings go to stderr.

    Raises
    ------
    OSError
        If a compiler is missing or fails, or the sources are not there.
    """
    table = TABLE
    dist = Path(dist)
    dist.mkdir(parents=True, exist_ok=True)
    step_files = step_sources()
    if not (STEP_SOURCE_DIR / "hexa_model.h").is_file():
        raise OSError(f"{STEP_SOURCE_DIR}: no step library (hexa_model.h and its C files)")
    missing = [name for name in (*ENTRY_POINTS.values(), *COMMON_SOURCES)
               if not (FMI_SOURCE_DIR / name).is_file()]
    if missing:
        raise OSError(f"{FMI_SOURCE_DIR}: the FMI layer's sources are missing "
                      f"({', '.join(missing)})")
    platforms = available_platforms() if platforms is None else list(platforms)
    if not platforms:
        raise OSError("no C compiler for any platform (gcc for linux64, "
                      "x86_64-w64-mingw32-gcc for win64)")
    built = {}
    with tempfile.TemporaryDirectory(prefix="hexa_cfmu_") as temp:
        generated = Path(temp) / HEADER
        generated.write_text(variables_header(table))
        for version in versions:
            entry = ENTRY_POINTS[version]
            sources = [FMI_SOURCE_DIR / entry, *(FMI_SOURCE_DIR / name for name in COMMON_SOURCES),
                       generated, *step_files]
            names = [path.name for path in sources]
            if len(set(names)) != len(names):
                raise OSError(f"source file names clash: {names}")
            c_files = [name for name in names if name.endswith(".c")]
            files = {f"sources/{path.name}": path.read_bytes() for path in sources}
            if version == "2.0":
                identifier = FMI2_IDENTIFIER
                files["modelDescription.xml"] = model_description_2(table, c_files)
            else:
                identifier = FMI3_IDENTIFIER
                files["modelDescription.xml"] = model_description_3(table)
                files["sources/buildDescription.xml"] = build_description_3(c_files)
            for platform in platforms:
                folder2, folder3, suffix = PLATFORMS[platform][:3]
                binary = Path(temp) / platform / (identifier + suffix)
                binary.parent.mkdir(exist_ok=True)
                messages = compile_binary(sources, binary, platform)
                if messages:
                    print(messages, file=sys.stderr, end="")
                folder = folder2 if version == "2.0" else folder3
                files[f"binaries/{folder}/{binary.name}"] = binary.read_bytes()
            fmu = dist / f"{identifier}.fmu"
            _zip(fmu, files)
            built[version] = fmu
    return built


def platforms_of(fmu: str | os.PathLike) -> list[str]:
    """The binaries' folders in an FMU (``linux64``, ``win64``, ``x86_64-linux``, ...)."""
    with zipfile.ZipFile(fmu) as archive:
        return sorted({name.split("/")[1] for name in archive.namelist()
                       if name.startswith("binaries/") and name.count("/") >= 2
                       and not name.endswith("/")})


def ensure_fmu(default: str | os.PathLike) -> tuple[Path, bool]:
    """The standalone FMI 2.0 FMU at ``default``, built first (linux64 or whatever this
    machine compiles) if it is missing or older than the package's sources; returns
    ``(path, built_now)``.

    Raises
    ------
    OSError
        If it must be built and cannot be (no C compiler, no FMPy for the FMI headers).
    """
    from hexamodel.fmi.build import is_stale

    path = Path(default)
    if not is_stale(path):
        return path, False
    if path.name != f"{FMI2_IDENTIFIER}.fmu":
        raise OSError(f"the standalone FMI 2.0 FMU is {FMI2_IDENTIFIER}.fmu, not {path.name}")
    try:
        fmi_include_dir()
    except ImportError as error:
        raise OSError(f"FMPy is needed for the FMI headers: {error}") from error
    return build_fmus(path.parent, versions=("2.0",))["2.0"], True


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dist", type=Path, help="output directory")
    parser.add_argument("--platform", action="append", choices=sorted(PLATFORMS),
                        help="platform to build (repeatable; default: every one available)")
    args = parser.parse_args(argv)
    for version, fmu in build_fmus(args.dist, args.platform).items():
        print(f"FMI {version}: {fmu}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
