"""The window's first size, dock arrangement and toolbar look: fit a 1366x768 laptop.

The canvas is what the user works on, so it gets most of the width: every dock lives in one
right-hand column (the predicate panel on top, the other panels tabbed below it), and the window
starts no larger than the screen's available area. Icons are bundled SVGs (resources/) where
Qt's standard set has nothing that fits.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Protocol

from PyQt5 import sip
from PyQt5.QtCore import QEvent, QObject, QRect, QSize, Qt
from PyQt5.QtGui import QIcon, QResizeEvent, QStatusTipEvent
from PyQt5.QtWidgets import (
    QAbstractItemView,
    QAction,
    QApplication,
    QDockWidget,
    QFrame,
    QMainWindow,
    QScrollArea,
    QSizePolicy,
    QStatusBar,
    QStyle,
    QTabBar,
    QToolBar,
    QWidget,
)

MAX_SIZE = QSize(1400, 900)
FRAME_ALLOWANCE = QSize(16, 48)  # title bar and borders the window manager adds
DOCK_SHARE, DOCK_MIN, DOCK_MAX = 0.27, 260, 380
PREDICATES_SHARE = 0.42  # of the window's height; the tabs below (Files: 8 rows) the rest

_PKG = Path(__file__).resolve().parent.parent


def resources_dir() -> Path:
    for cand in (_PKG / "resources", _PKG.parent / "resources"):
        if cand.is_dir():
            return cand
    return _PKG / "resources"


def icon(name: str, fallback: QStyle.StandardPixmap | None = None) -> QIcon:
    """A bundled ``resources/icon_<name>.svg``, else Qt's standard icon ``fallback``."""
    path = resources_dir() / f"icon_{name}.svg"
    if path.is_file():
        return QIcon(str(path))
    if fallback is not None:
        return standard_icon(fallback)
    return QIcon()


def standard_icon(pixmap: QStyle.StandardPixmap) -> QIcon:
    style = QApplication.style()
    return style.standardIcon(pixmap) if style is not None else QIcon()


LIST_MIN_ROWS = 3  # a list in a scrolled panel keeps this many rows before the panel scrolls


def scrolled(widget: QWidget) -> QScrollArea:
    """A tall panel in a scroll area, so its tab does not squeeze the predicate panel. Its lists
    give up their preferred height (down to LIST_MIN_ROWS rows) before the panel scrolls: a
    scroll area lays a panel with wrapped text out at its preferred height, so the lists kept
    theirs and pushed the buttons below them (Save camera.json, Restore) out of sight."""
    for view in widget.findChildren(QAbstractItemView):  # the panel's own, built by now
        policy = view.sizePolicy()
        policy.setVerticalPolicy(QSizePolicy.Policy.Ignored)
        view.setSizePolicy(policy)
        rows = LIST_MIN_ROWS * view.fontMetrics().height() + 2 * view.frameWidth() + 6
        view.setMinimumHeight(max(view.minimumHeight(), rows))
    area = QScrollArea()
    area.setWidget(widget)
    area.setWidgetResizable(True)
    area.setFrameShape(QFrame.NoFrame)
    return area


def default_window_size(available: QRect) -> QSize:
    """The first window size on a screen with ``available`` area: at most 1400x900, never
    larger than the screen less the window manager's frame."""
    return QSize(max(640, min(MAX_SIZE.width(), available.width() - FRAME_ALLOWANCE.width())),
                 max(480, min(MAX_SIZE.height(), available.height() - FRAME_ALLOWANCE.height())))


def dock_width(window_width: int) -> int:
    return int(round(min(DOCK_MAX, max(DOCK_MIN, window_width * DOCK_SHARE))))


def arrange_docks(w: QMainWindow, predicates: QDockWidget, tabbed: Sequence[QDockWidget],
                  hidden: Sequence[QDockWidget] = ()) -> None:
    """Predicates on top of the right column, the other docks tabbed below it (first raised);
    ``hidden`` ones join the tabs but start closed (View menu) so the tab titles stay whole."""
    for dock in [predicates, *tabbed, *hidden]:
        w.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock)
    w.splitDockWidget(predicates, tabbed[0], Qt.Orientation.Vertical)
    for dock in [*tabbed[1:], *hidden]:
        w.tabifyDockWidget(tabbed[0], dock)
    for dock in hidden:
        dock.hide()
    tabbed[0].raise_()


def apply_default_geometry(w: QMainWindow, available: QRect | None = None) -> None:
    """The first size on the screen (``available``: its area, default the window's screen's),
    the dock column's width, and the Predicates dock over the tabs below it."""
    if available is None:
        screen = w.screen() if hasattr(w, "screen") else None
        screen = screen or QApplication.primaryScreen()
        available = screen.availableGeometry() if screen is not None else QRect(0, 0, 1366, 768)
    size = default_window_size(available)
    w.resize(size)
    predicates = w.findChild(QDockWidget, "predicates_dock")
    below = w.findChild(QDockWidget, "files_dock")
    if predicates is None or below is None:
        return
    w.resizeDocks([predicates], [dock_width(size.width())], Qt.Orientation.Horizontal)
    w.resizeDocks([predicates, below], [int(round(size.height() * PREDICATES_SHARE)),
                                        int(round(size.height() * (0.9 - PREDICATES_SHARE)))],
                  Qt.Orientation.Vertical)


class DockColumn(QObject):
    """The right-hand column's tab groups keep every title whole at 1366x768.

    Dock tabs do not elide ("Fi…", "Obje…" told the user nothing) and scroll only as a last
    resort. A dock opened on demand (History, Calibration, Predictions, Versions) joins the
    first tab group with room for its title; where none has room it opens as a section of its
    own at the foot of the column, which the next one opened may share. Before this, five
    such tabs below scrolled "Files" and "Objects" out of sight. The docks are given, not
    searched for: a window-wide ``findChildren`` wraps every Qt object of the window, which
    PyQt intermittently failed on at start."""

    def __init__(self, host: QMainWindow, docks: Sequence[QDockWidget],
                 on_demand: Sequence[QDockWidget]) -> None:
        super().__init__(host)
        self.host, self.docks, self.on_demand = host, list(docks), list(on_demand)
        self._open = {dock for dock in self.on_demand if not dock.isHidden()}
        self._probe = QTabBar()  # measures titles as the dock tab bars draw them
        for dock in self.docks:
            dock.visibilityChanged.connect(self._visibility_changed)
        self.whole_titles()

    def whole_titles(self) -> None:
        """Qt makes the dock tab bars as docks move: set them up again (direct children only)."""
        direct = Qt.FindChildOption.FindDirectChildrenOnly
        for bar in self.host.findChildren(QTabBar, options=direct):
            bar.setElideMode(Qt.TextElideMode.ElideNone)
            bar.setUsesScrollButtons(True)

    def _visibility_changed(self, _on: bool) -> None:
        if sip.isdeleted(self.host):
            return  # a dock hidden as the window is torn down
        opened = [d for d in self.on_demand if not d.isHidden() and d not in self._open]
        self._open = {d for d in self.on_demand if not d.isHidden()}
        for dock in opened:
            self.place(dock)
        self.whole_titles()

    def tab_width(self, dock: QDockWidget) -> int:
        while self._probe.count():
            self._probe.removeTab(0)
        self._probe.addTab(dock.windowTitle())
        return self._probe.tabSizeHint(0).width()

    def groups(self) -> list[list[QDockWidget]]:
        """The open docks of the column, one list per tab group (or lone dock), top first."""
        shown = [d for d in self.docks if not d.isHidden() and not d.isFloating()
                 and self.host.dockWidgetArea(d) == Qt.DockWidgetArea.RightDockWidgetArea]
        out: list[list[QDockWidget]] = []
        seen: set[QDockWidget] = set()
        for dock in shown:
            if dock in seen:
                continue
            group = [dock] + [d for d in self.host.tabifiedDockWidgets(dock) if d in shown]
            seen.update(group)
            out.append(group)
        return sorted(out, key=lambda g: min(d.y() for d in g))

    def fits(self, group: Sequence[QDockWidget]) -> bool:
        return len(group) < 2 or sum(self.tab_width(d) for d in group) <= self.room()

    def room(self) -> int:
        """The column's width: the top dock's (a tab not in front keeps a stale width)."""
        top = self.docks[0]
        return top.width() if not top.isHidden() else dock_width(self.host.width())

    def place(self, dock: QDockWidget) -> None:
        """``dock`` just opened: leave it where its title shows whole, else move it."""
        if dock.isFloating():
            return
        groups = self.groups()
        own = next((g for g in groups if dock in g), [dock])
        if self.fits(own):
            return
        for group in groups:
            if dock not in group and self.fits([*group, dock]):
                self.host.tabifyDockWidget(group[0], dock)
                break
        else:
            self.host.addDockWidget(Qt.DockWidgetArea.RightDockWidgetArea, dock,
                                 Qt.Orientation.Vertical)
        dock.show()
        dock.raise_()


QWIDGETSIZE_MAX = (1 << 24) - 1


class FittingStatusBar(QStatusBar):
    """A status message is shown whole: while one is up, ``elastic`` (the session label, which
    elides its paths to the width it gets) is narrowed to leave the message its room, and gets
    it back when the message goes. Without this a 1366 px bar drew the message under the
    permanent labels ("Saved …/1650…xmImages: …"). Only a message wider than the bar less the
    labels that do not give way (zoom, hidden plates) is shortened, in the middle (where its
    path is), on screen only: the full text is in the tooltip, and ``currentMessage`` is the
    message as it was given (code that compares it with what it showed keeps working)."""

    def __init__(self, parent: QWidget | None = None) -> None:
        super().__init__(parent)
        self.elastic: QWidget | None = None
        self._full = ""  # the message as said; what is drawn may be shortened
        self._shown = ""  # ... and as drawn
        self._permanent: list[QWidget] = []  # kept as added: a child search per message cost ms
        self.messageChanged.connect(lambda _text: self.fit())
        if parent is not None:  # the window: where menus and toolbars send their status tips
            parent.installEventFilter(self)

    def eventFilter(self, obj: QObject | None, event: QEvent | None) -> bool:  # noqa: N802
        """Browsing a menu or the toolbar keeps the message: Qt sends an empty status tip for
        each item hovered, and the window cleared the message with it ("Saved …; not kept:
        …" was gone once the user opened File to look)."""
        if isinstance(event, QStatusTipEvent) and not event.tip():
            return True
        return super().eventFilter(obj, event)

    def showMessage(self, text: str | None, timeout: int = 0) -> None:  # noqa: N802
        text = text or ""
        room = self._room_for_message()
        shown = text
        if self.fontMetrics().horizontalAdvance(text) > room:
            shown = self.fontMetrics().elidedText(text, Qt.TextElideMode.ElideMiddle, room)
        self.setToolTip(text if shown != text else "")
        self._full, self._shown = text, shown
        super().showMessage(shown, timeout)

    def shown_message(self) -> str:
        """The message as it is drawn (shortened only when it cannot fit)."""
        return super().currentMessage()

    def currentMessage(self) -> str:  # noqa: N802
        """The message whole, also while the bar draws it shortened (a status tip Qt showed
        itself, not through showMessage, as it is)."""
        drawn = super().currentMessage()
        return self._full if drawn and drawn == self._shown else drawn

    def addPermanentWidget(self, widget: QWidget | None, stretch: int = 0) -> None:  # noqa: N802
        super().addPermanentWidget(widget, stretch)
        if widget is not None:
            self._permanent.append(widget)

    def insertPermanentWidget(self, index: int, widget: QWidget | None,  # noqa: N802
                              stretch: int = 0) -> int:
        if widget is not None:
            self._permanent.append(widget)
        return super().insertPermanentWidget(index, widget, stretch)

    def _room_for_message(self) -> int:
        """The bar's width less the permanent labels that do not give way."""
        others = sum(w.sizeHint().width() + 8 for w in self._permanent
                     if not sip.isdeleted(w) and w.isVisible() and w is not self.elastic)
        return max(40, self.width() - others - 36)  # margins and the size grip

    def resizeEvent(self, event: QResizeEvent | None) -> None:  # noqa: N802
        super().resizeEvent(event)
        self.fit()

    def event(self, event: QEvent | None) -> bool:
        """A permanent label shown, hidden or changed after the message: fit again."""
        done = super().event(event)
        if event is not None and event.type() == QEvent.Type.LayoutRequest:
            self.fit()
        return done

    def fit(self) -> None:
        if self.elastic is None:
            return
        message = super().currentMessage()
        if not message:
            self.elastic.setMaximumWidth(QWIDGETSIZE_MAX)
            self.setToolTip("")
            return
        need = self.fontMetrics().horizontalAdvance(message) + 24
        room = self._room_for_message() + 12 - need
        self.elastic.setMaximumWidth(max(1, min(room, QWIDGETSIZE_MAX)))


class ToolbarActions(Protocol):
    """The actions the toolbar shows (actions.py's Actions has them)."""

    open_dir: QAction
    prev_image: QAction
    next_image: QAction
    save: QAction
    draw: QAction
    relate: QAction
    suggest: QAction
    focus: QAction
    verify: QAction
    next_issue: QAction
    fit: QAction
    toolbar: QToolBar | None


def style_toolbar(acts: ToolbarActions) -> None:
    """Icons with short text beside them, like a desktop app's main toolbar."""
    sp = QStyle.StandardPixmap
    texts: list[tuple[QAction, str, str | None, QStyle.StandardPixmap | None]] = [
        (acts.open_dir, "Open", None, sp.SP_DirOpenIcon),
        (acts.prev_image, "Prev", None, sp.SP_ArrowBack),
        (acts.next_image, "Next", None, sp.SP_ArrowForward),
        (acts.save, "Save", None, sp.SP_DialogSaveButton),
        (acts.draw, "Box", "box", None),
        (acts.relate, "Relate", "relate", None),
        (acts.suggest, "Suggest", "suggest", None),
        (acts.focus, "Focus", "focus", None),
        (acts.verify, "Verify", None, sp.SP_DialogApplyButton),
        (acts.next_issue, "Issues", "issue", sp.SP_MessageBoxWarning),
        (acts.fit, "Fit", "fit", None),
    ]
    for act, text, name, fallback in texts:
        act.setIconText(text)
        act.setIcon(icon(name, fallback) if name else
                    standard_icon(fallback) if fallback is not None else QIcon())
        shortcut = act.shortcut().toString()
        if shortcut:
            act.setToolTip(f"{act.text().replace('&', '').rstrip('…')} ({shortcut})")
    # Text beside the icons: the toolbar has the width, and the 28 px it saves in height go to
    # the docks (the relation table's rows) on a 768 px screen.
    if acts.toolbar is not None:
        acts.toolbar.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextBesideIcon)
        acts.toolbar.setIconSize(QSize(22, 22))
