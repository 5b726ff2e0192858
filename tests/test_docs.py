"""The README stays short, and no relative link of the README or the docs pages is dangling."""

import argparse
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]

FENCED = re.compile(r"^(```|~~~).*?^\1", re.MULTILINE | re.DOTALL)
INLINE_CODE = re.compile(r"`[^`\n]*`")
# [text](target) and ![alt](target), with an optional title
LINK = re.compile(r"\]\(\s*<?([^)\s>]+)>?(?:\s+[\"'][^\"']*[\"'])?\s*\)")
REFERENCE = re.compile(r"^\s*\[[^\]]+\]:\s*(\S+)", re.MULTILINE)  # [label]: target


def relative_links(text: str) -> list[str]:
    """Link targets that are files of the repository (no URL, no in-page anchor)."""
    text = INLINE_CODE.sub("", FENCED.sub("", text))
    targets = LINK.findall(text) + REFERENCE.findall(text)
    return [t for t in targets
            if not re.match(r"^[a-z][a-z0-9+.-]*:", t, re.IGNORECASE) and not t.startswith("#")]


def test_readme_has_at_most_200_lines():
    lines = (ROOT / "README.md").read_text(encoding="utf-8").splitlines()
    assert len(lines) <= 200, f"README.md has {len(lines)} lines; move text into docs/"


def test_the_readme_states_the_tests_as_a_round_hundred_it_does_not_overstate():
    """"over N tests", N a multiple of a hundred, and at least N collected: a number that
    does not rot as tests are added (it said "about 1670", true for one session)."""
    import os
    import subprocess
    import sys

    text = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    (stated,) = re.findall(r"over (\d[\d ]*\d) tests", text)
    count = int(stated.replace(" ", ""))
    assert count % 100 == 0 and stated == f"{count // 1000} {count % 1000:03d}", stated
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        [str(ROOT / "src"), str(ROOT / "gui"), *filter(None, [os.environ.get("PYTHONPATH")])])}
    run = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-rs",
                          "-n", "0", "-p", "no:cacheprovider"], cwd=ROOT, env=env,
                         capture_output=True, text=True, timeout=300)
    last = run.stdout.strip().splitlines()[-1]
    if "SKIPPED" in run.stdout or "error" in last:  # a module skipped (an extra missing)
        pytest.skip(f"the suite did not collect whole here: {last}")
    (collected,) = re.findall(r"^(\d+) tests? collected", last)
    assert int(collected) >= count, (last, stated)


def test_the_pages_exist():
    names = {page.name for page in PAGES}
    for name in ("index.md", "conventions.md", "api.md", "fmu.md", "development.md"):
        assert name in names


@pytest.mark.parametrize("page", PAGES, ids=lambda page: str(page.relative_to(ROOT)))
def test_every_relative_link_points_to_an_existing_file(page):
    text = page.read_text(encoding="utf-8")
    missing = []
    for target in relative_links(text):
        path = target.split("#", 1)[0].split("?", 1)[0]
        if path and not (page.parent / path).resolve().exists():
            missing.append(target)
    assert not missing, f"{page.relative_to(ROOT)}: links to missing files: {missing}"


def test_the_link_finder_finds_links():
    text = "see [a](docs/a.md#x), ![b\nc](b.png) and [c](https://e.org) `[d](d.md)`\n[e]: e.md\n"
    assert relative_links(text) == ["docs/a.md#x", "b.png", "e.md"]


def _command_names() -> list[str]:
    from hexamodel.cli import COMMAND_MODULES

    return [name.replace("_", "-") for name in COMMAND_MODULES]


@pytest.mark.parametrize("page", ["README.md", "docs/index.md"])
def test_the_front_pages_list_every_command_and_every_page(page):
    """README.md and docs/index.md name every sub-command (in the order of --help) and link
    every page of the site."""
    text = (ROOT / page).read_text(encoding="utf-8")
    listing = re.search(r"`hexamodel (demo \|[^`]*)`", text, re.DOTALL).group(1)
    assert [name.strip() for name in listing.split("|")] == _command_names()
    linked = {Path(target.split("#")[0]).name for target in relative_links(text)}
    pages = {path.name for path in (ROOT / "docs").glob("*.md")} - {"index.md"}
    assert pages <= linked, f"{page} does not link {sorted(pages - linked)}"


def test_the_site_navigation_has_every_page():
    text = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    nav = set(re.findall(r"^\s+- [^:]+: (\S+\.md)\s*$", text, re.MULTILINE))
    assert nav == {path.name for path in (ROOT / "docs").glob("*.md")}


DOTTED = re.compile(r"`(hexamodel(?:_gui)?(?:\.[A-Za-z_][A-Za-z0-9_]*)+)(?:\(|`)")


def resolves(dotted: str) -> bool:
    """Whether ``hexamodel.a.b.name`` is a module or an attribute of one."""
    import importlib

    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            target = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        for name in parts[cut:]:
            if not hasattr(target, name):
                return False
            target = getattr(target, name)
        return True
    return False


@pytest.mark.parametrize("page", PAGES, ids=lambda page: str(page.relative_to(ROOT)))
def test_every_dotted_name_in_the_text_exists(page):
    """A dotted name of the package in a page's text (a function, class, constant or module) is one
    of the package's: a rename fails here, not for a reader."""
    missing = sorted({name for name in DOTTED.findall(page.read_text(encoding="utf-8"))
                      if not resolves(name)})
    assert not missing, f"{page.relative_to(ROOT)} names what does not exist: {missing}"


#: A line of a synopsis: ``hexamodel [...``, ``hexamodel NAME [...`` or ``hexamodel NAME --...``
#: (another form of the command); the lines after it, to the next, are its own.
SYNOPSIS_LINE = re.compile(r"^hexamodel(?: ([a-z][a-z-]*))?(?= [\[(-])")


def synopses(page: Path) -> dict[str, str]:
    """Per command (``""`` for ``hexamodel`` itself), its synopsis in the fenced blocks of
    ``page`` that hold one (a line ``hexamodel [NAME] [...``), on one line."""
    found: dict[str, list[str]] = {}
    for block in FENCED.finditer(page.read_text(encoding="utf-8")):
        lines = block.group(0).splitlines()[1:-1]
        if not any(re.match(r"^hexamodel(?: [a-z][a-z-]*)? \[", line) for line in lines):
            continue
        current = None
        for line in lines:
            match = SYNOPSIS_LINE.match(line)
            if match:
                current = match.group(1) or ""
                found.setdefault(current, [])
            if current is not None:
                found[current].append(line)
    return {command: " ".join(" ".join(lines).split()) for command, lines in found.items()}


def _parsers() -> dict[str, argparse.ArgumentParser]:
    """``hexamodel``'s parser (as ``""``) and each command's, by name."""
    from hexamodel.cli import build_parser

    parser = build_parser()
    (sub,) = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    return {"": parser, **sub.choices}


#: The pages that show commands' whole synopses: docs/cli.md every command's (it left out
#: demo --fmu, workspace --points, gui --tab and more), some pages their command's.
SYNOPSES = {"cli.md": tuple(_parsers()), "omct.md": ("omct",), "gui.md": ("gui",)}


def test_cli_md_has_a_synopsis_of_every_command():
    assert sorted(synopses(ROOT / "docs" / "cli.md")) == sorted(_parsers())


@pytest.mark.parametrize(("page", "command"), [(page, command)
                                               for page, commands in SYNOPSES.items()
                                               for command in commands])
def test_a_commands_synopsis_names_every_option_and_choice(page, command):
    # omct's left out --mpc and gui's --mpc and --prediction extrapolate, which both take
    actions = [a for a in _parsers()[command]._actions
               if a.option_strings and a.option_strings != ["-h", "--help"]]
    synopsis = synopses(ROOT / "docs" / page).get(command)
    assert synopsis, f"no synopsis of hexamodel {command} in {page}"
    shown = set(re.findall(r"--[a-z][a-z-]*", synopsis))
    assert shown == {o for a in actions for o in a.option_strings if o.startswith("--")}, (
        synopsis)
    for action in actions:
        if action.choices:
            option = action.option_strings[-1]
            (listed,) = re.findall(rf"{option} ([a-z0-9|]+)", synopsis)
            assert listed.split("|") == list(action.choices), option


@pytest.mark.parametrize(("page", "command"), [(page, command)
                                               for page, commands in SYNOPSES.items()
                                               for command in commands])
def test_an_option_shown_with_a_value_and_dots_takes_several_values_at_once(page, command):
    # docs/cli.md showed tune's --weight FLIGHT=W ... and --axis-weight AXIS=W ..., and
    # build-fmu's --platform linux64|win64 ..., which took one value each:
    # --axis-weight p=3 q=2 gave "unrecognized arguments: q=2"
    synopsis = synopses(ROOT / "docs" / page)[command]
    dotted = set(re.findall(r"(--[a-z][a-z-]*) (?!\.\.\.)\S+ \.\.\.", synopsis))
    several = {action.option_strings[-1] for action in _parsers()[command]._actions
               if action.nargs in ("+", "*")}
    assert dotted == several, synopsis



@pytest.mark.parametrize(("page", "command"), [(page, command)
                                               for page, commands in SYNOPSES.items()
                                               for command in commands])
def test_a_synopsis_gives_each_option_the_value_help_names(page, command):
    # gui's --help read --aircraft FILE.csv|jsbsim:SCRIPT where the pages (and the help's
    # own text) take jsbsim:SCRIPT[:VARIANT]; the pages read gui --config FILE.toml
    synopsis = synopses(ROOT / "docs" / page)[command]
    for action in _parsers()[command]._actions:
        if action.option_strings and action.metavar is not None:
            option, value = action.option_strings[-1], action.metavar
            shown = f"{option} [{value}]" if action.nargs == "?" else f"{option} {value}"
            # the whole value: followed by a space, a bracket or the end
            assert re.search(re.escape(shown) + r"(?=[\s\])]|$)", synopsis), (shown, synopsis)

def test_tunes_weights_and_build_fmus_platforms_take_several_values_and_repeat():
    from hexamodel.cli import build_parser

    parser = build_parser()
    args = parser.parse_args(["tune", "--axis-weight", "p=3", "q=2", "--weight", "a=2",
                              "--axis-weight", "r=1", "--weight", "b=1", "c=3",
                              "--out", "run"])
    assert args.axis_weight == ["p=3", "q=2", "r=1"]
    assert args.weight == ["a=2", "b=1", "c=3"]
    args = parser.parse_args(["build-fmu", "--platform", "linux64", "win64"])
    assert args.platform == ["linux64", "win64"]
    assert parser.parse_args(["build-fmu", "--platform", "win64", "--platform",
                              "linux64"]).platform == ["win64", "linux64"]
