"""Preferences in QSettings (INI format, user scope): tests point QSettings.setPath elsewhere."""

from __future__ import annotations

from PyQt5.QtCore import QByteArray, QSettings

ORGANIZATION, APPLICATION = "LabelImg-Rel", "labelimg-rel"


class Preferences:
    def __init__(self) -> None:
        self.qs = QSettings(QSettings.IniFormat, QSettings.UserScope, ORGANIZATION, APPLICATION)

    def _bool(self, key: str, default: bool) -> bool:
        value = self.qs.value(key, default)
        return value if isinstance(value, bool) else str(value).lower() in ("true", "1", "yes")

    @property
    def autosave(self) -> bool:
        return self._bool("autosave", True)

    @autosave.setter
    def autosave(self, value: bool) -> None:
        self.qs.setValue("autosave", bool(value))

    def flag(self, key: str, default: bool) -> bool:
        return self._bool(key, default)

    def set_flag(self, key: str, value: bool) -> None:
        self.qs.setValue(key, bool(value))

    def text(self, key: str) -> str:
        return str(self.qs.value(key, "") or "")

    def set_text(self, key: str, value: str) -> None:
        self.qs.setValue(key, value)

    def geometry(self) -> QByteArray | None:
        value = self.qs.value("window/geometry")
        return value if isinstance(value, QByteArray) else None

    def save_window(self, geometry: QByteArray, state: QByteArray) -> None:
        self.qs.setValue("window/geometry", geometry)
        self.qs.setValue("window/state", state)

    def window_state(self) -> QByteArray | None:
        value = self.qs.value("window/state")
        return value if isinstance(value, QByteArray) else None

    def sync(self) -> None:
        self.qs.sync()
