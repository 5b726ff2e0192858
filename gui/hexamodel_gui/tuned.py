"""The tuned classical washout the Motion cues tab scores beside the platform's and the MPC.

A tuned set is a :class:`~hexamodel.WashoutParameters` and the platform it was tuned for,
read from a platform TOML (its ``[washout]`` table): by default the file shipped with the GUI
(``data/tuned_washout.toml``, what ``hexamodel tune`` finds for the default platform on the
AH-1S flight test's variants 1 and 2; its header says how it was made), or a
``hexamodel tune --out DIR`` folder (its ``tuned.toml``, described by its
``comparison.json``), or any platform TOML. The pilot's station and the safety layer's stroke
margin are properties of the simulator, which tuning never changes
(:data:`hexamodel.analysis.tuning.TUNABLE`): the set is cued with the current washout's.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path

from hexamodel import Platform, WashoutParameters
from hexamodel.analysis.tuning import TUNABLE

#: The set shipped with the GUI.
SHIPPED = Path(__file__).resolve().parent / "data" / "tuned_washout.toml"
#: The file of a ``hexamodel tune --out DIR`` folder that holds the tuned set, and its report.
TUNED_FILE, REPORT_FILE = "tuned.toml", "comparison.json"


@dataclass(frozen=True)
class TunedWashout:
    """A tuned washout and where it comes from.

    Attributes
    ----------
    washout : WashoutParameters
        As tuned.
    platform : Platform
        The platform it was tuned for (the file's).
    label : str
        Its short name in the tab (the file's or folder's name; the description has the
        path).
    description : str
        How it was made (the tooltip).
    """

    washout: WashoutParameters
    platform: Platform
    label: str
    description: str

    def on(self, current: WashoutParameters) -> WashoutParameters:
        """The tuned set with ``current``'s pilot station and stroke margin (the
        simulator's, not tuned)."""
        tuned = {name.split(".", 1)[1] for name in TUNABLE}
        fixed = {item.name: getattr(current, item.name)
                 for item in dataclasses.fields(current) if item.name not in tuned}
        return dataclasses.replace(self.washout, **fixed)

    def differences(self, platform: Platform) -> list[str]:
        """The dotted names of the parameters where ``platform`` differs from the one this
        set was tuned for (empty: the same platform)."""
        mine, theirs = self.platform.parameters(), platform.parameters()
        return [name for name in dict.fromkeys([*mine, *theirs])
                if mine.get(name) != theirs.get(name)]


def _header(path: Path) -> str:
    """The comment block at the top of a TOML file, without the ``#``."""
    lines = []
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line.startswith("#"):
            break
        lines.append(line[1:].removeprefix(" "))
    return "\n".join(lines).strip()


def _read_set(path: Path) -> tuple[WashoutParameters, Platform]:
    return WashoutParameters.from_file(path), Platform.from_file(path)


def shipped() -> TunedWashout:
    """The set shipped with the GUI."""
    washout, platform = _read_set(SHIPPED)
    header = _header(SHIPPED)
    return TunedWashout(washout, platform, "shipped set (AH-1S variants 1 and 2, default "
                        "platform)", header)


def _describe_run(report: dict, folder: Path) -> str:
    training = ", ".join(report["default"]["flights"])
    text = (f"hexamodel tune --out {folder}: {report['trials']} trials "
            f"({report['feasible_trials']} feasible), seed {report['seed']}, batches of "
            f"{report['batch']}; trained on {training}: objective "
            f"{report['default']['total']:.4f} -> {report['tuned']['total']:.4f}")
    held = report.get("held_out")
    if held:
        text += (f"; held out ({', '.join(held['default']['flights'])}): "
                 f"{held['default']['total']:.4f} -> {held['tuned']['total']:.4f}")
    return text + "."


def read_tuned(path: str | Path) -> TunedWashout:
    """A tuned set from a ``hexamodel tune --out`` folder (or its ``tuned.toml``) or a
    platform TOML (its ``[washout]`` table, tuned for its platform).

    Raises
    ------
    ValueError
        For a folder without ``tuned.toml``, a tuning of the MPC (its ``[washout]`` is not a
        tuned classical washout), or a file the core refuses (naming the file and the key).
    OSError
        If the file cannot be read.
    """
    path = Path(path)
    if path.is_dir():
        folder, file = path, path / TUNED_FILE
        if not file.is_file():
            raise ValueError(f"{path}: no {TUNED_FILE} (not a 'hexamodel tune --out' folder)")
    else:
        folder, file = path.parent, path
        if not file.is_file():
            raise ValueError(f"no such file or folder: {path}")
    report_path = folder / REPORT_FILE
    report = None
    if file.name == TUNED_FILE and report_path.is_file():
        try:
            report = json.loads(report_path.read_text(encoding="utf-8"))
        except json.JSONDecodeError as error:
            raise ValueError(f"{report_path}: not JSON ({error})") from None
    if report is not None and report.get("algorithm", "classical") != "classical":
        raise ValueError(f"{folder} is a tuning of the {report['algorithm']} cueing, not of the "
                         "classical washout: open a classical tuning's folder")
    washout, platform = _read_set(file)
    if report is not None:
        try:
            description = _describe_run(report, folder)
        except (KeyError, TypeError):
            raise ValueError(f"{report_path}: not a 'hexamodel tune' report") from None
        return TunedWashout(washout, platform, f"{folder.name} (hexamodel tune)", description)
    header = _header(file)
    return TunedWashout(washout, platform, file.name,
                        f"the [washout] table of {file}" + (f"\n\n{header}" if header else ""))
