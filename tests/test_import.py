"""The core must not drag in the GUI or FMU stacks."""

import subprocess
import sys

import pytest


def test_import_hexamodel_loads_neither_qt_nor_pythonfmu():
    code = (
        "import sys, hexamodel, hexamodel.cli\n"
        "hexamodel.Platform.default().inverse_dynamics([0,0,1.6,0,0,0],[0]*6,[0]*6)\n"
        "bad = [m for m in sys.modules if m.split('.')[0] in "
        "('PySide6', 'pythonfmu', 'pyqtgraph', 'fmpy', 'matplotlib', 'OpenGL')]\n"
        "assert not bad, bad\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_no_module_of_the_core_imports_itself_back_through_others():
    # Every import, function-level ones too (only TYPE_CHECKING ones left out): a cycle would
    # make the house's layers a fiction even where the import order happens to work.
    import grimp

    graph = grimp.build_graph("hexamodel", exclude_type_checking_imports=True)
    cycles = [(module, other) for module in graph.modules
              for other in graph.find_modules_directly_imported_by(module)
              if graph.chain_exists(importer=other, imported=module)]
    assert not cycles, cycles


def test_the_shared_top_level_is_small():
    from pathlib import Path

    import hexamodel

    top = sorted(p.name for p in Path(hexamodel.__file__).parent.glob("*.py")
                 if p.name != "__init__.py")
    assert len(top) <= 5, top


#: The packages whose names resolve as their modules define them: the top level's imported
#: on first use, the sub-packages' imported with them.
PACKAGES = ("hexamodel", "hexamodel.analysis", "hexamodel.cueing", "hexamodel.dynamics",
            "hexamodel.fmi", "hexamodel.io", "hexamodel.kinematics", "hexamodel.model",
            "hexamodel.plotting", "hexamodel.step", "hexamodel.trajectories")


def test_import_hexamodel_imports_no_module_until_a_name_is_used():
    """``import hexamodel`` (and a command line's start) import what is used, not the whole
    core: the top level alone loads neither numpy nor any module of the core; a command line
    naming its command imports no other command's module; a name imports its module."""
    code = (
        "import sys, hexamodel\n"
        "loaded = sorted(m for m in sys.modules if m.startswith(('hexamodel.', 'numpy')))\n"
        "assert loaded == [], loaded\n"
        "assert 'Platform' in dir(hexamodel) and 'Platform' not in vars(hexamodel)\n"
        "hexamodel.Platform\n"
        "assert 'hexamodel.model.platform' in sys.modules\n"
        "assert 'hexamodel.cueing' not in sys.modules and 'hexamodel.analysis' not in sys.modules\n"
        "import hexamodel.cli, contextlib, io\n"
        "with contextlib.redirect_stdout(io.StringIO()):\n"
        "    assert hexamodel.cli.main(['manoeuvres']) == 0\n"
        "others = sorted(m for m in sys.modules if m.startswith('hexamodel.cli.')\n"
        "                and m.rpartition('.')[2] not in ('common', 'manoeuvres'))\n"
        "assert others == [], others\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


def test_every_public_name_resolves_to_the_object_its_module_defines():
    import importlib

    for name in PACKAGES:
        package = importlib.import_module(name)
        assert len(set(package.__all__)) == len(package.__all__), name
        assert set(package.__all__) <= set(dir(package)), name
        for public in package.__all__:
            value = getattr(package, public)
            module = getattr(value, "__module__", None)
            if isinstance(module, str) and module.startswith("hexamodel."):
                assert getattr(importlib.import_module(module), public) is value, (name, public)
    import hexamodel

    assert hexamodel.analysis is importlib.import_module("hexamodel.analysis")
    for package in (hexamodel, hexamodel.analysis):
        with pytest.raises(AttributeError, match=f"{package.__name__!r} has no attribute 'no_"):
            package.no_such_name  # noqa: B018 - the access is the test


def test_a_command_line_parser_of_one_command_is_the_whole_parser_s():
    """``hexamodel COMMAND ...`` builds the parser of COMMAND alone (hexamodel.cli): each
    command's help, and so its options and defaults, is the one of the whole parser."""
    import contextlib
    import io

    from hexamodel.cli import COMMANDS, build_parser

    def help_of(parser, command):
        out = io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.suppress(SystemExit):
            parser.parse_args([command, "--help"])
        return out.getvalue()

    whole = build_parser()
    for command in COMMANDS:
        text = help_of(build_parser(command), command)
        assert text.startswith(f"usage: hexamodel {command}"), text
        assert text == help_of(whole, command), command
