"""The one checked loader of settings read from a file: a settings dataclass from a mapping
(a run's ``config.json``, a checkpoint's settings, a ``--config`` file, ``--set`` and the
flags of ``evofql train``), every value checked against the dataclass's annotations first,
and the key of a bad one named in a :class:`SettingsError`.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import types
import typing
from collections.abc import Mapping
from typing import Any

MAX_MAGNITUDE = 1e6
"""The largest size of a number setting read from a file, where no range says otherwise."""


class SettingsError(ValueError):
    """Bad input in settings (a file's, ``--config``'s, ``--set``'s or a flag's): one line
    that names the dotted ``key`` it concerns (None: the settings as a whole). A
    ``ValueError``, so that the command line reports it in one line."""

    def __init__(self, message: str, key: str | None = None):
        super().__init__(message)
        self.key = key


def settings_from_dict(cls: type, data: Any, prefix: str = "",
                       sections: dict[str, type] | None = None,
                       ranges: Mapping[str, tuple[float, float]] | None = None) -> Any:
    """``cls(**data)`` for a settings dataclass, every value checked against ``cls``'s
    annotations (and ``ranges``) first; :class:`SettingsError` naming the key
    (``prefix`` + name) otherwise, an unknown one with the nearest valid key. ``sections``
    maps fields that are settings of their own to their classes (a field annotated with a
    dataclass is one anyway); ``ranges`` gives inclusive bounds by dotted key (``prefix`` +
    name), where :data:`MAX_MAGNITUDE` is too loose."""
    ranges = ranges or {}
    where = prefix.rstrip(".") or "settings"
    if not isinstance(data, dict):
        raise SettingsError(f"{where}: expected a mapping, got {type(data).__name__}",
                            prefix.rstrip(".") or None)
    hints = typing.get_type_hints(cls)
    names = [f.name for f in dataclasses.fields(cls)]
    sections = {**{name: hints[name] for name in names if _is_settings_class(hints[name])},
                **(sections or {})}
    unknown = sorted(k if isinstance(k, str) and k.isprintable() else repr(k)
                     for k in data if k not in names)
    if unknown:
        nearest = difflib.get_close_matches(unknown[0], names, n=1)
        hint = f" (did you mean {prefix}{nearest[0]}?)" if nearest else ""
        raise SettingsError(f"{prefix}{unknown[0][:60]}: unknown setting{hint}",
                            f"{prefix}{unknown[0]}")
    values = {}
    for name, value in data.items():
        key = f"{prefix}{name}"
        if name in sections:
            values[name] = settings_from_dict(sections[name], value, f"{key}.", ranges=ranges)
        else:
            values[name] = _checked_value(key, value, hints[name], ranges)
    try:
        return cls(**values)
    except ValueError as error:
        raise SettingsError(f"{where}: {error}", prefix.rstrip(".") or None) from None


def _is_settings_class(annotation: Any) -> bool:
    return isinstance(annotation, type) and dataclasses.is_dataclass(annotation)


def _checked_value(key: str, value: Any, annotation: Any,
                   ranges: Mapping[str, tuple[float, float]]) -> Any:
    """``value`` if it fits ``annotation`` (and the key's range), ints as floats where
    floats are expected; else :class:`SettingsError` naming ``key``."""
    options = typing.get_args(annotation) if _is_union(annotation) else (annotation,)
    if value is None:
        if type(None) in options:
            return None
        raise SettingsError(f"{key}: expected {_describe(options)}, got null", key)
    for option in options:
        if typing.get_origin(option) is typing.Literal:
            if isinstance(value, str) and value in typing.get_args(option):
                return value
        elif option is bool:
            if isinstance(value, bool):
                return value
        elif option is str:
            if isinstance(value, str):
                return value
        elif option is int:
            if isinstance(value, int) and not isinstance(value, bool):
                return _in_range(key, value, ranges)
        elif option is float and isinstance(value, int | float) and not isinstance(value, bool):
            if not (abs(value) <= 1e300 and math.isfinite(value)):  # a huge int: no float
                shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
                raise SettingsError(f"{key}: must be a finite number, got {shown}", key)
            return _in_range(key, float(value), ranges)
    shown = repr(value) if len(repr(value)) <= 40 else repr(value)[:37] + "..."
    raise SettingsError(f"{key}: expected {_describe(options)}, got {shown}", key)


def _in_range(key: str, value: int | float,
              ranges: Mapping[str, tuple[float, float]]) -> int | float:
    low, high = ranges.get(key, (-MAX_MAGNITUDE, MAX_MAGNITUDE))
    if not low <= value <= high:
        shown = f"{value:.6g}" if isinstance(value, float) else (
            str(value) if len(str(value)) <= 20 else f"a number of {len(str(value))} digits")
        raise SettingsError(f"{key}: must be from {low:g} to {high:g}, got {shown}", key)
    return value


def _is_union(annotation: Any) -> bool:
    return typing.get_origin(annotation) in (typing.Union, types.UnionType)


def _describe(options: tuple[Any, ...]) -> str:
    names = []
    for option in options:
        if typing.get_origin(option) is typing.Literal:
            names.append("one of " + ", ".join(map(str, typing.get_args(option))))
        elif option is type(None):
            names.append("null")
        else:
            names.append({bool: "true or false", int: "an integer", float: "a number",
                          str: "a string"}.get(option, str(option)))
    return " or ".join(names)
