"""Where the FMUs' own sources are: ``fmu_src/`` (the pythonfmu slave ``HexaPlatform.py`` and
the standalone FMUs' FMI layer ``fmi2.c``, ``fmi3.c``, ``hexa_fmu.c``, ``hexa_fmu.h``).

In a source checkout (and an editable install) they are ``fmu_src/`` at the repository root;
a wheel ships them inside the package as ``hexamodel/fmu_src/`` (``setup.py`` maps the folder
into the package). The physics they call is the package's own (``hexamodel/step/csrc`` and
the Python core).
"""

from __future__ import annotations

from pathlib import Path

#: The installed ``hexamodel`` package (a checkout's ``src/hexamodel``).
PACKAGE = Path(__file__).resolve().parents[1]
#: A file every copy of the sources has.
_MARKER = "hexa_fmu.c"


def fmu_source_dir() -> Path:
    """The folder of the FMUs' own sources: ``hexamodel/fmu_src`` in an installed wheel,
    else ``fmu_src`` beside the checkout's ``src`` (that of an installed wheel if neither
    exists, so that a build names where it looked)."""
    installed = PACKAGE / "fmu_src"
    checkout = PACKAGE.parents[1] / "fmu_src"
    for folder in (installed, checkout):
        if (folder / _MARKER).is_file():
            return folder
    return installed


#: See :func:`fmu_source_dir`.
FMU_SOURCE_DIR = fmu_source_dir()
#: The pythonfmu FMU's slave.
SLAVE = FMU_SOURCE_DIR / "HexaPlatform.py"
