"""The parameter tree: every scalar parameter of :data:`hexamodel.PARAMETERS`, the drive's of
:data:`hexamodel.model.drive.DRIVE_PARAMETERS` (group ``drive``, shown only when the platform
has a ``[drive]`` table) and the washout's of
:data:`hexamodel.model.washout_parameters.WASHOUT_PARAMETERS` (group ``washout``), editable.

The tree is generated from the core's tables (dotted name, unit, description, bounds, display
unit), so parameters the core adds appear by themselves. Angles and angular rates are shown
and edited in their display units (degrees, degrees per second: the FMUs' ``displayUnit``),
while the platform keeps them in SI; each field stops at the bounds its validation enforces.
An edit goes to :meth:`Session.set_parameter` (or :meth:`Session.set_washout_parameter`) in
SI; when the core refuses it, the field goes back to the model's value and the core's message
is shown beside it.

The base and platform groups also show, read-only, where their joints lie on a circle (see
:data:`DERIVED`): its radius ``hypot(radius, pair_offset)`` and the joint's angle from the
pair's centre line, ``atan2(pair_offset, radius)``. They follow the parameters they derive from.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from pyqtgraph.parametertree import Parameter, ParameterTree
from PySide6.QtCore import QSize, QTimer
from PySide6.QtGui import QBrush, QColor
from PySide6.QtWidgets import QHeaderView, QLabel, QStyle, QVBoxLayout, QWidget

from hexamodel import PARAMETERS, Drive, Platform, WashoutParameters
from hexamodel.model.drive import DRIVE_PARAMETERS
from hexamodel.model.geometry import joint_circle
from hexamodel.model.parameter_table import DISPLAY_UNITS
from hexamodel.model.washout_parameters import WASHOUT_PARAMETERS

from .session import Session

#: How units (and display units) are written in the tree.
PRETTY_UNITS = {"kg.m2": "kg·m²", "m/s2": "m/s²", "N.s/m": "N·s/m", "N.m": "N·m",
                "N.m/A": "N·m/A", "ohm": "Ω", "1": "", "deg": "°", "deg/s": "°/s",
                "deg/s2": "°/s²"}
#: Column of the tree with the value fields and their reset buttons.
VALUE_COLUMN = 1
#: Column of the tree where a refusal's message goes.
MESSAGE_COLUMN = 2
_GROUP_TITLES = {"": "general", "washout": "washout (motion cueing)",
                 "drive": "drive (motor and ball screw)"}
#: Every parameter the tree shows: the platform's, its drive's, then the washout's.
TABLE = PARAMETERS + DRIVE_PARAMETERS + WASHOUT_PARAMETERS
_BY_NAME = {info.name: info for info in TABLE}


def display_factor(name: str) -> float:
    """Shown value per SI value of the parameter ``name`` (180/pi for an angle shown in
    degrees, 1 for the others)."""
    unit = _BY_NAME[name].display_unit
    return DISPLAY_UNITS[unit][1] if unit else 1.0


def _shown_unit(info) -> str:
    return info.display_unit or info.unit


def _limits(info) -> tuple[float | None, float | None] | None:
    """The field's ends: the table's bounds (an open one too: the core refuses it with its
    message), in the shown unit."""
    if info.minimum is None and info.maximum is None:
        return None
    factor = display_factor(info.name)
    return tuple(None if bound is None else bound * factor
                 for bound in (info.minimum, info.maximum))


@dataclass(frozen=True)
class Derived:
    """A read-only value of the tree computed from parameters (``compute(radius, offset)``)."""

    name: str
    title: str
    unit: str
    sources: tuple[str, str]
    compute: Callable[[float, float], float]
    description: str


def _joint_circle(part: str) -> list[Derived]:
    sources = (f"{part}.radius", f"{part}.pair_offset")
    return [
        Derived(f"{part}.joint_circle_radius", "joint circle radius (derived)", "m", sources,
                lambda radius, offset: joint_circle(radius, offset)[0],
                f"radius of the circle through the {part} joints: "
                f"hypot({sources[0]}, {sources[1]})"),
        Derived(f"{part}.joint_angle", "joint angle (derived)", "deg", sources,
                lambda radius, offset: math.degrees(joint_circle(radius, offset)[1]),
                f"angle of a {part} joint from its pair's centre line on that circle: "
                f"atan2({sources[1]}, {sources[0]})"),
    ]


#: Read-only values derived from the seed layout's parameters, shown in their groups.
DERIVED = _joint_circle("base") + _joint_circle("platform")


def _derived_value(derived: Derived, values: dict) -> float | None:
    if not all(name in values for name in derived.sources):
        return None
    return float(derived.compute(*(float(values[name]) for name in derived.sources)))


def _is_washout(name: str) -> bool:
    return name.startswith("washout.")


def _is_drive(name: str) -> bool:
    return name.startswith("drive.")


def _tip(info) -> str:
    tip = f"{info.name} [{info.unit}]: {info.description}"
    if info.display_unit:
        tip += f" (shown in {info.display_unit}, kept in {info.unit})"
    return tip


def _group_of(name: str) -> str:
    return name.split(".", 1)[0] if "." in name else ""


def tree_structure(values: dict, defaults: dict) -> list[dict]:
    """The pyqtgraph parameter structure of :data:`TABLE` with the values in ``values``
    (the field's reset button goes back to ``defaults``)."""
    groups: dict[str, list[dict]] = {}
    for info in TABLE:
        factor = display_factor(info.name)
        child = {
            "name": info.name,
            "title": info.name.split(".", 1)[-1],
            "type": "float",
            "value": float(values.get(info.name, 0.0)) * factor,
            "default": float(defaults.get(info.name, 0.0)) * factor,
            "suffix": PRETTY_UNITS.get(_shown_unit(info), _shown_unit(info)),
            "siPrefix": False,
            "decimals": 6,
            "dec": True,
            "step": 0.1,
            "minStep": 1e-3,
            "tip": _tip(info),
        }
        limits = _limits(info)
        if limits is not None:
            child["limits"] = limits
        groups.setdefault(_group_of(info.name), []).append(child)
    for derived in DERIVED:
        value = _derived_value(derived, values)
        groups[_group_of(derived.name)].append({
            "name": derived.name,
            "title": derived.title,
            "type": "float",
            "value": math.nan if value is None else value,
            "readonly": True,
            "suffix": "°" if derived.unit == "deg" else derived.unit,
            "siPrefix": False,
            "decimals": 6,
            "tip": f"{derived.name} [{derived.unit}], read-only: {derived.description}",
        })
    return [
        {"name": group or "general", "title": _GROUP_TITLES.get(group, group), "type": "group",
         "children": children}
        for group, children in groups.items()
    ]


def _values(session: Session) -> dict:
    return {**session.platform.parameters(), **session.washout.parameters()}


def _defaults() -> dict:
    """Defaults of the reset buttons; the drive's are those of ``examples/drive.toml``
    (:meth:`hexamodel.Drive.electric_1500kg`), the default platform having no drive."""
    return {**Drive.electric_1500kg().parameters(), **Platform.default().parameters(),
            **WashoutParameters().parameters()}


class ParameterPanel(QWidget):
    """A :class:`ParameterTree` over the session's platform and washout, with the refusal
    messages."""

    def __init__(self, session: Session, parent=None) -> None:
        super().__init__(parent)
        self._session = session
        self._syncing = False
        self._pending = 0
        self._messages: set[str] = set()  # names whose message column is not empty
        self._leaves: dict[str, Parameter] = {}
        structure = tree_structure(_values(session), _defaults())
        # The drive's fields are made when a platform first has a [drive] (or one is asked
        # for): some fifteen per cent of the tree's making, for a group hidden without one.
        drive = next(group for group in structure if group["name"] == "drive")
        self._drive_fields: list[dict] | None = drive["children"]
        drive["children"] = []
        self.root = Parameter.create(name="platform", type="group", children=structure)
        self.tree = ParameterTree(showHeader=True)
        self.tree.setColumnCount(3)
        self.tree.setHeaderLabels(["Parameter", "Value", ""])
        self.tree.setParameters(self.root, showTop=False)
        hidden_top = self.tree.invisibleRootItem().child(0)
        hidden_top.setSizeHint(MESSAGE_COLUMN, QSize(1, 1))  # as pyqtgraph does for 0 and 1
        self.refusal = QLabel("")
        self.refusal.setWordWrap(True)
        self.refusal.setStyleSheet("color: #c0201e;")
        self.refusal.hide()
        self._shown_values: dict | None = None  # what _show_platform last showed
        self._lay_out_columns()
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.tree)
        layout.addWidget(self.refusal)
        self.root.sigTreeStateChanged.connect(self._changed)
        session.platformChanged.connect(self._show_platform)
        # A bound method, not a lambda: a lambda capturing self and the session would keep both
        # alive through the session's own connection (PySide holds lambdas strongly).
        session.washoutChanged.connect(self._show_washout)
        self._show_platform(session.platform)

    def leaf(self, name: str) -> Parameter:
        """The tree's parameter of dotted name ``name`` (a :data:`TABLE` or :data:`DERIVED`
        name)."""
        leaf = self._leaves.get(name)
        if leaf is None and _is_drive(name):
            self._make_drive_fields()
        if leaf is None:  # (looked up by name some hundred times an edit)
            leaf = self._leaves[name] = self.root.child(_group_of(name) or "general", name)
        return leaf

    def _make_drive_fields(self) -> None:
        fields, self._drive_fields = self._drive_fields, None
        if fields is not None:
            syncing, self._syncing = self._syncing, True  # (not an edit)
            try:
                self.root.child("drive").addChildren(fields)
            finally:
                self._syncing = syncing

    def message(self, name: str) -> str:
        """The message shown beside ``name`` ("" when none)."""
        return self._item(name).text(MESSAGE_COLUMN)

    def _item(self, name: str):
        return next(iter(self.leaf(name).items.keys()))

    def _lay_out_columns(self) -> None:
        """Names and values (with their reset buttons) always fit in the tree's viewport.

        The value column fills the width the names leave; the message column, to the right of
        the reset buttons, is shown only while some field has a message. The tree is never
        narrower than names, values and the vertical scroll bar, so no reset button hides
        under the scroll bar or beyond the viewport.
        """
        tree = self.tree
        tree.header().setStretchLastSection(False)  # it only ever widens: stretch the values
        tree.header().setSectionResizeMode(MESSAGE_COLUMN,
                                           QHeaderView.ResizeMode.ResizeToContents)
        self._show_message_column(False)
        scroll_bar = tree.style().pixelMetric(QStyle.PixelMetric.PM_ScrollBarExtent, None, tree)
        values = max(self._item(info.name).sizeHint(VALUE_COLUMN).width() for info in TABLE
                     if not (_is_drive(info.name) and self._drive_fields is not None))
        tree.setMinimumWidth(tree.sizeHintForColumn(0) + values + scroll_bar
                             + 2 * tree.frameWidth())

    def _set_message(self, name: str, text: str) -> None:
        if text and self.leaf(name).opts.get("enabled", True):
            self.refusal.setText(f"Refused: {text}")
            self.refusal.show()
        item = self._item(name)
        if item.text(MESSAGE_COLUMN) != text:  # (every field is shown again after each edit)
            item.setText(MESSAGE_COLUMN, text)
            item.setToolTip(MESSAGE_COLUMN, text)
            item.setForeground(MESSAGE_COLUMN, QBrush(QColor(200, 30, 30)))
        had_messages = bool(self._messages)
        (self._messages.add if text else self._messages.discard)(name)
        if bool(self._messages) != had_messages:
            self._show_message_column(bool(self._messages))

    def _show_message_column(self, shown: bool) -> None:
        """Show the message column (after the values), or hide it and stretch the values."""
        mode = QHeaderView.ResizeMode
        self.tree.header().setSectionResizeMode(VALUE_COLUMN, mode.ResizeToContents if shown
                                                else mode.Stretch)
        self.tree.setColumnHidden(MESSAGE_COLUMN, not shown)

    def _changed(self, root, changes) -> None:
        if self._syncing:
            return
        for param, change, value in changes:
            if change != "value" or param.type() == "group" or param.readonly():
                continue
            name = param.name()
            apply = (self._session.set_washout_parameter if _is_washout(name)
                     else self._session.set_parameter)
            try:
                apply(name, float(value) / display_factor(name))  # the core's SI
            except ValueError as error:
                # revert once pyqtgraph has finished with this change, then say why
                QTimer.singleShot(0, lambda n=name, e=str(error): self._refused(n, e))
                self._pending += 1
            else:
                self._set_message(name, "")

    def _refused(self, name: str, message: str) -> None:
        self._pending -= 1
        self._show_platform(self._session.platform, every=True)  # the field holds the refused
        self._set_message(name, message)

    @property
    def busy(self) -> bool:
        """True while a refused value is still to be put back."""
        return self._pending > 0

    def show_group(self, group: str) -> None:
        """Scroll the tree so that ``group`` (e.g. ``"washout"``) is at the top."""
        item = next(iter(self.root.child(group).items.keys()))
        item.setExpanded(True)
        self.tree.scrollToItem(item, ParameterTree.ScrollHint.PositionAtTop)

    def _show_washout(self, washout) -> None:
        self._show_platform(self._session.platform)

    def _show_platform(self, platform: Platform, every: bool = False) -> None:
        """Show the values of ``platform`` and the session's washout (after an edit, a load, a
        reset or a refusal). Only the fields whose values changed since the last call are set
        again (an edit changes one), unless ``every``, a message is shown or the parameters
        are other ones (a drive added or removed)."""
        values = {**platform.parameters(), **self._session.washout.parameters()}
        before, self._shown_values = self._shown_values, values
        changed = None if (every or before is None or before.keys() != values.keys()
                           or self._messages or not self.refusal.isHidden()) else {
            name for name, value in values.items() if before[name] != value}
        self.refusal.hide()
        if platform.drive is not None:
            self._make_drive_fields()
        self._syncing = True
        try:
            self.root.child("drive").setOpts(visible=platform.drive is not None)
            for info in TABLE:
                if changed is not None and info.name not in changed:
                    continue
                if _is_drive(info.name) and self._drive_fields is not None:
                    continue  # not made yet: no platform has had a drive
                param = self.leaf(info.name)
                used = info.name in values
                shown = float(values[info.name]) * display_factor(info.name) if used else 0.0
                if _is_drive(info.name):  # no [drive] table: the group is hidden
                    param.setOpts(enabled=used)
                    if used:
                        param.setValue(shown)
                    self._set_message(info.name, "")
                    continue
                param.setOpts(enabled=used)
                if used:
                    param.setValue(shown)
                    self._set_message(info.name, "")
                else:
                    self._set_message(info.name, "not used: the joints are given explicitly")
            for derived in DERIVED:
                value = _derived_value(derived, values)
                param = self.leaf(derived.name)
                param.setOpts(enabled=value is not None)
                param.setValue(math.nan if value is None else value)
        finally:
            self._syncing = False
