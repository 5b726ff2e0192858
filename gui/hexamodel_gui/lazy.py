"""What a panel shows, brought up to date only when it can be seen.

An edit changes what every tab shows, but the user sees one tab at a time. A panel whose
contents come from the session gets a :class:`WhenShown`: the window calls :meth:`changed`
after each change; the panel is refreshed at once if it is visible, else marked stale and
refreshed (once, however many changes came meanwhile) when it is next shown, before it is
painted. So what the user sees is always current, and a hidden tab costs nothing per edit.
Code that reads a panel's contents (an export, a test) calls :meth:`current` first.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QEvent, QObject
from PySide6.QtWidgets import QWidget


class WhenShown(QObject):
    """Runs ``refresh`` when ``widget``'s contents changed and it is (or becomes) visible."""

    def __init__(self, widget: QWidget, refresh: Callable[[], None]) -> None:
        super().__init__(widget)
        self._widget = widget
        self._refresh = refresh
        #: True while the widget shows an older state than the session's.
        self.stale = False
        widget.installEventFilter(self)

    def changed(self) -> None:
        """The contents changed: refresh now if the widget is visible, else when shown."""
        self.stale = True
        if self._widget.isVisible():
            self.current()

    def current(self) -> None:
        """Refresh now if stale (before reading what the widget shows)."""
        if self.stale:
            self.stale = False  # first: a refresh that reads the widget must not recurse
            self._refresh()

    def eventFilter(self, watched, event) -> bool:  # noqa: N802 - Qt's name
        # A show event comes before the first paint (and synchronously from show()/a tab
        # switch): the widget is refreshed before the user sees it.
        if watched is self._widget and event.type() == QEvent.Type.Show:
            self.current()
        return False
