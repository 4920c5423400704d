"""Command-line flags generated from settings dataclasses, ``--config FILE`` and ``--set``.

:func:`leaf_settings` walks a settings dataclass (its fields that are settings dataclasses of
their own, recursively) to its leaf settings, each named by its dotted key
(``fql.learning_rate``); :func:`add_settings_flags` adds one flag per leaf, spelled
``--fql.learning-rate`` (a top-level one ``--time-limit-s``), typed by the field's
annotation, with the field's attribute docstring (the string literal after it in the class
body), its unit and its default (per preset where the presets differ) as its help.
:func:`add_config_arguments` adds ``--config FILE`` (a YAML or JSON mapping of settings,
nested as a run's ``config.json``) and ``--set KEY=VALUE`` (the value as YAML), and
:func:`overrides_from_args` merges what they give: the config file < ``--set`` < explicit
flags. The flags do not check values: a command reads the merged mapping through
:func:`evofql.training.settings_loader.settings_from_dict`, which names the key of a bad one
in a :class:`~evofql.training.settings_loader.SettingsError`.
"""

from __future__ import annotations

import argparse
import ast
import dataclasses
import functools
import inspect
import itertools
import json
import re
import textwrap
import types
import typing
from collections.abc import Callable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

from evofql.training.settings_loader import SettingsError

UNIT_SUFFIXES = (("_rad_s", "rad/s"), ("_m_s", "m/s"), ("_deg", "degrees"), ("_px", "px"),
                 ("_m", "m"), ("_s", "s"))
"""Units by a field name's suffix (``time_limit_s``: seconds), longest first."""
_UNIT_IN_DOC = re.compile(r"\((m|s|px|rad/s|m/s|degrees)\)")
"""A unit written in a docstring, ``(m)``, where the name has no suffix (``d_max_cap``)."""
_METAVARS = {"m": "METRES", "s": "SECONDS", "degrees": "DEGREES", "rad/s": "RAD_S",
             "m/s": "M_S", "px": "PX"}


@dataclasses.dataclass(frozen=True)
class Setting:
    """One leaf setting: its dotted ``key``, the dataclass that holds it and its annotation."""

    key: str
    owner: type
    annotation: Any

    @property
    def name(self) -> str:
        return self.key.rpartition(".")[2]

    @property
    def section(self) -> str:
        """The dotted key of the settings dataclass it is in ("" at the top level)."""
        return self.key.rpartition(".")[0]

    @property
    def flag(self) -> str:
        """``--fql.learning-rate``: the key, ``-`` for ``_``."""
        return "--" + self.key.replace("_", "-")

    @property
    def options(self) -> tuple[Any, ...]:
        """The annotation's alternatives (``float | None``: float and NoneType)."""
        if typing.get_origin(self.annotation) in (typing.Union, types.UnionType):
            return typing.get_args(self.annotation)
        return (self.annotation,)

    @property
    def optional(self) -> bool:
        return type(None) in self.options

    @property
    def choices(self) -> tuple[str, ...]:
        """The values of a ``Literal`` annotation; () for another."""
        return tuple(value for option in self.options
                     if typing.get_origin(option) is typing.Literal
                     for value in typing.get_args(option))

    @property
    def is_bool(self) -> bool:
        return self.options == (bool,)

    @property
    def doc(self) -> str | None:
        """The field's attribute docstring, one line."""
        return field_docstrings(self.owner).get(self.name)

    @property
    def unit(self) -> str | None:
        """The unit of its values, from the name's suffix or the docstring; None: none."""
        for suffix, unit in UNIT_SUFFIXES:
            if self.name.endswith(suffix):
                return unit
        found = _UNIT_IN_DOC.search(self.doc or "")
        return found.group(1) if found else None


def leaf_settings(cls: type, prefix: str = "") -> Iterator[Setting]:
    """The leaf settings of the settings dataclass ``cls``, in field order, depth first; each
    owned by the class that declares it (``cls`` or a base class of it)."""
    hints = typing.get_type_hints(cls)
    for field in dataclasses.fields(cls):
        hint = hints[field.name]
        if isinstance(hint, type) and dataclasses.is_dataclass(hint):
            yield from leaf_settings(hint, f"{prefix}{field.name}.")
        else:
            owner = next(c for c in cls.__mro__ if field.name in vars(c).get("__annotations__", {}))
            yield Setting(f"{prefix}{field.name}", owner, hint)


@functools.cache
def field_docstrings(cls: type) -> dict[str, str]:
    """The attribute docstrings of ``cls``'s fields (the string literal right after a field
    in the class body), by field name, each on one line; {} where its source is not at hand."""
    try:
        tree = ast.parse(textwrap.dedent(inspect.getsource(cls)))
    except (OSError, TypeError, SyntaxError):
        return {}
    body = next((node.body for node in tree.body if isinstance(node, ast.ClassDef)), [])
    docs = {}
    for node, after in itertools.pairwise(body):
        if (isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name)
                and isinstance(after, ast.Expr) and isinstance(after.value, ast.Constant)
                and isinstance(after.value.value, str)):
            docs[node.target.id] = one_line(after.value.value)
    return docs


def one_line(text: str) -> str:
    """A docstring as one line of plain text (reST roles and literals unwrapped)."""
    text = re.sub(r":\w+:`~[\w.]*?(\w+)`", r"\1", text)
    text = re.sub(r":\w+:`([^`]+)`", r"\1", text)
    text = re.sub(r"``([^`]+)``", r"\1", text)
    return " ".join(text.split())


def class_title(cls: type) -> str:
    """The first sentence of ``cls``'s docstring."""
    doc = one_line(inspect.getdoc(cls) or cls.__name__)
    return re.split(r"(?<=[.;])\s", doc, maxsplit=1)[0].rstrip(".;")


def shown(value: Any) -> str:
    """A value as ``--set`` and the flags write it: none, true, 0.2, ego."""
    if value is None:
        return "none"
    if isinstance(value, bool):
        return str(value).lower()
    return str(value)


def parse_flag_value(text: str, setting: Setting) -> Any:
    """A flag's text as ``setting``'s type: ``none`` (any case) for None where it may be
    None, an int or a float where it is one; else the text itself, for the loader to check
    (so that a bad value is reported as every other one, naming the key)."""
    if setting.optional and text.strip().lower() in ("none", "null"):
        return None
    for option in setting.options:
        if option is int:
            try:
                return int(text)
            except ValueError:
                pass
        elif option is float:
            try:
                return float(text)
            except ValueError:
                pass
    return text


def _yaml_loader():
    """PyYAML's safe loader, reading ``1e5`` as a number as JSON and YAML 1.2 do."""
    import yaml

    class Loader(yaml.SafeLoader):
        pass

    Loader.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)[eE][-+]?[0-9]+$"), list("-+0123456789."))
    return Loader


def parse_set_value(text: str) -> Any:
    """``--set``'s value: a YAML scalar (``0.3``, ``1e5``, ``true``, ``null`` or ``none``,
    ``ego``; a flow mapping ``{a: 1}`` for a whole section)."""
    import yaml
    if text.strip().lower() == "none":
        return None
    try:
        return yaml.load(text, Loader=_yaml_loader())
    except yaml.YAMLError:
        return text  # the loader names the key of a value it cannot take


def read_settings_file(path: Path) -> dict[str, Any]:
    """The mapping of settings in the YAML or JSON file ``path`` (``.json``: JSON), less a
    run's ``"provenance"`` (so that a run's ``config.json`` can be given);
    :class:`SettingsError` in one line otherwise."""
    import yaml

    from evofql.training.run_dir import PROVENANCE_KEY
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as error:
        reason = getattr(error, "strerror", None) or str(error)
        raise SettingsError(f"--config {path}: {reason}") from None
    if Path(path).suffix.lower() == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as error:
            raise SettingsError(f"{path}: not JSON: {error.msg} (line {error.lineno})") from None
    else:
        try:
            data = yaml.load(text, Loader=_yaml_loader())
        except yaml.YAMLError as error:
            mark = getattr(error, "problem_mark", None)
            where = f" (line {mark.line + 1})" if mark is not None else ""
            problem = getattr(error, "problem", None) or type(error).__name__
            raise SettingsError(f"{path}: not YAML: {problem}{where}") from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise SettingsError(f"{path}: expected a mapping of settings, got {type(data).__name__}")
    data.pop(PROVENANCE_KEY, None)
    return data


def nested(flat: Mapping[str, Any]) -> dict[str, Any]:
    """``{"fql.learning_rate": 0.3}`` → ``{"fql": {"learning_rate": 0.3}}``."""
    tree: dict[str, Any] = {}
    for key, value in flat.items():
        *sections, name = key.split(".")
        node = tree
        for section in sections:
            if not isinstance(node.get(section), dict):
                node[section] = {}
            node = node[section]
        node[name] = value
    return tree


def merged(base: Mapping[str, Any], override: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``override``'s values, mappings merged key by key."""
    result = dict(base)
    for key, value in override.items():
        if isinstance(value, Mapping) and isinstance(result.get(key), Mapping):
            result[key] = merged(result[key], value)
        else:
            result[key] = value
    return result


def flattened(tree: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """``{"fql": {"learning_rate": 0.3}}`` → ``{"fql.learning_rate": 0.3}``."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        if isinstance(value, Mapping):
            flat.update(flattened(value, f"{prefix}{key}."))
        else:
            flat[f"{prefix}{key}"] = value
    return flat


def flat_keys(tree: Mapping[str, Any], prefix: str = "") -> Iterator[str]:
    """The dotted keys of a nested mapping's leaves."""
    for key, value in tree.items():
        if isinstance(value, Mapping) and value:
            yield from flat_keys(value, f"{prefix}{key}.")
        else:
            yield f"{prefix}{key}"


class SettingsHelpFormatter(argparse.HelpFormatter):
    """Builds a settings flag's help only when the help is shown (its docstring is read
    from the source and its defaults from the presets then, not at every start)."""

    def _get_help_string(self, action: argparse.Action) -> str:
        build = getattr(action, "settings_help", None)
        if build is None:
            return super()._get_help_string(action)
        return build().replace("%", "%%")


def add_settings_flags(
        parser: argparse.ArgumentParser, settings: Sequence[Setting], *,
        defaults: Callable[[], Mapping[str, Mapping[str, Any]]],
        aliases: Mapping[str, Sequence[str]] | None = None,
        choices: Mapping[str, Sequence[str]] | None = None,
        convert: Mapping[str, Callable[[Any], Any]] | None = None,
        notes: Mapping[str, str] | None = None,
        titles: Mapping[type, str] | None = None) -> None:
    """Add one flag per setting to ``parser``, in an argument group per settings dataclass.

    A flag's dest is the setting's dotted key and its default ``argparse.SUPPRESS``, so that
    the parsed arguments hold exactly the settings given (:func:`overrides_from_args`).
    ``defaults()`` gives, by label (a preset's name), each setting's default by dotted key,
    for the help; ``aliases`` more spellings of a flag (the command's older ones);
    ``choices`` the values of a ``str`` setting that its type does not list (shown, not
    checked: the settings' classes check them); ``convert`` a function applied to a flag's
    parsed value (``--d-max-cap 0``: None); ``notes`` a sentence added to a flag's help;
    ``titles`` a group's title by settings dataclass (default: the section and the class's
    docstring).
    """
    aliases, choices, convert = aliases or {}, choices or {}, convert or {}
    notes, titles = notes or {}, titles or {}
    if parser.formatter_class is argparse.HelpFormatter:
        parser.formatter_class = SettingsHelpFormatter
    table = functools.cache(defaults)
    groups: dict[tuple[str, type], Any] = {}
    for setting in settings:
        group = (setting.section, setting.owner)
        if group not in groups:
            title = titles.get(setting.owner) or (
                f"{setting.section}: " if setting.section else "") + class_title(setting.owner)
            groups[group] = parser.add_argument_group(title)
        names = [setting.flag, *(a for a in aliases.get(setting.key, ()) if a != setting.flag)]
        kwargs: dict[str, Any] = {"dest": setting.key, "default": argparse.SUPPRESS,
                                  "help": setting.key}
        if setting.is_bool:
            kwargs["action"] = argparse.BooleanOptionalAction
        else:
            kwargs["type"] = _flag_type(setting, convert.get(setting.key))
            kwargs["metavar"] = _metavar(setting, choices.get(setting.key, ()))
        action = groups[group].add_argument(*names, **kwargs)
        action.settings_help = functools.partial(
            _help, setting, table, notes.get(setting.key))  # type: ignore[attr-defined]


def _flag_type(setting: Setting, then: Callable[[Any], Any] | None) -> Callable[[str], Any]:
    def parse(text: str) -> Any:
        value = parse_flag_value(text, setting)
        return then(value) if then is not None else value
    parse.__name__ = setting.key
    return parse


def _metavar(setting: Setting, choices: Sequence[str]) -> str:
    if setting.choices or choices:
        metavar = "{" + ",".join(setting.choices or choices) + "}"
    elif setting.unit in _METAVARS:
        metavar = _METAVARS[setting.unit]
    else:
        kinds = [option for option in setting.options if option is not type(None)]
        metavar = {int: "N", float: "X", str: "TEXT"}.get(kinds[0], "VALUE") if kinds else "X"
    return f"{metavar}|none" if setting.optional else metavar


def _help(setting: Setting, table: Callable[[], Mapping[str, Mapping[str, Any]]],
          note: str | None) -> str:
    text = setting.doc or f"{setting.name.replace('_', ' ')} ({class_title(setting.owner)})"
    parts = [text if text.endswith((".", "?", "!")) else f"{text}."]
    if note:
        parts.append(note)
    if setting.unit:
        parts.append(f"Unit: {setting.unit}.")
    values = {label: shown(column[setting.key]) for label, column in table().items()
              if setting.key in column}
    if len(set(values.values())) == 1:
        parts.append(f"Default: {next(iter(values.values()))}.")
    elif values:
        parts.append("Default: " + ", ".join(f"{label} {value}"
                                             for label, value in values.items()) + ".")
    return " ".join(parts)


def add_config_arguments(parser: argparse.ArgumentParser) -> None:
    """Add ``--config FILE`` and ``--set KEY=VALUE`` (repeatable)."""
    group = parser.add_argument_group(
        "settings from a file and by key (precedence: the preset < --config < --set < the "
        "flags above)")
    group.add_argument("--config", type=Path, default=None, metavar="FILE",
                       help="a YAML or JSON mapping of settings, nested as a run's config.json "
                            "(which can be given): {fql: {learning_rate: 0.3}, seed: 4}")
    group.add_argument("--set", dest="set_values", action="append", default=[],
                       metavar="KEY=VALUE",
                       help="one setting by its dotted key, the value as YAML, e.g. "
                            "--set fql.learning_rate=0.3 --set r1.d_max_cap=none (repeatable)")


def overrides_from_args(args: argparse.Namespace, settings: Sequence[Setting],
                        external: Mapping[str, str] | None = None
                        ) -> tuple[dict[str, Any], dict[str, str]]:
    """The settings that ``args`` give, nested (``--config``'s file, then ``--set``'s, then
    the flags', each over the one before), and by dotted key where each came from (the
    config file's path, ``--set`` or ``flag``). ``external`` maps settings to the dests of
    flags that another module adds (``backend``: ``--backend``), given where not None."""
    layers: list[tuple[str, dict[str, Any]]] = []
    if getattr(args, "config", None) is not None:
        layers.append((str(args.config), read_settings_file(args.config)))
    given_sets = {}
    for item in getattr(args, "set_values", None) or ():
        key, equals, text = item.partition("=")
        if not equals or not key.strip():
            raise SettingsError(f"--set {item!r}: expected KEY=VALUE, e.g. "
                                "--set fql.learning_rate=0.3")
        given_sets[key.strip()] = parse_set_value(text)
    layers.append(("--set", nested(given_sets)))
    external = external or {}
    flags = {s.key: getattr(args, s.key) for s in settings
             if s.key not in external and hasattr(args, s.key)}
    for key, dest in external.items():
        if getattr(args, dest, None) is not None:
            flags[key] = getattr(args, dest)
    layers.append(("flag", nested(flags)))
    result: dict[str, Any] = {}
    sources: dict[str, str] = {}
    for label, layer in layers:
        result = merged(result, layer)
        sources.update(dict.fromkeys(flat_keys(layer), label))
    return result, sources


def source_of(key: str | None, sources: Mapping[str, str]) -> str | None:
    """Where the setting ``key`` (or every setting under it) came from, if from one place."""
    if key is None:
        return None
    found = {label for given, label in sources.items()
             if given == key or given.startswith(f"{key}.") or key.startswith(f"{given}.")}
    return found.pop() if len(found) == 1 else None


def add_plan_config_arguments(parser, what: str, type_name: str, example: str) -> None:
    """``--config FILE`` and ``--set KEY=VALUE`` for a command whose settings are the
    dataclass named ``type_name`` (``what`` names them in the help, ``example`` is a
    ``KEY=VALUE``); :func:`settings_given` applies them."""
    parser.add_argument("--config", type=Path, default=None, metavar="FILE",
                        help=f"the {what} from a YAML or JSON mapping of {type_name}'s "
                             "fields; the flags override it")
    parser.add_argument("--set", dest="set_values", action="append", default=[],
                        metavar="KEY=VALUE",
                        help=f"one of the {what}, the value as YAML, e.g. --set {example} "
                             "(repeatable; over --config, under the flags)")


def settings_given(cls: type, base: Any, args, what: str, *,
                   build: Callable[[dict[str, Any]], Any] | None = None,
                   fixed: Sequence[str] = ()) -> tuple[Any, set[str]]:
    """``base`` (a ``cls``) with what ``--config`` and ``--set`` give, and the keys they give
    (:class:`~evofql.training.settings_loader.SettingsError` in one line for an unknown key
    or a bad value). The new settings are made by ``build`` from every field's value, else
    ``cls.from_dict`` if it has one, else ``cls``; ``fixed`` fields are not settable so."""
    given: dict[str, Any] = {}
    if args.config is not None:
        given.update(read_settings_file(args.config))
    given.pop("provenance", None)  # a plan file given as the config
    for item in args.set_values:
        key, equals, text = item.partition("=")
        if not equals or not key.strip():
            raise SettingsError(f"--set {item!r}: expected KEY=VALUE")
        given[key.strip()] = parse_set_value(text)
    if not given:
        return base, set()
    fields = {f.name for f in dataclasses.fields(cls)} - set(fixed)
    unknown = sorted(set(given) - fields)
    if unknown:
        raise SettingsError(f"unknown {what.removesuffix('s')} {', '.join(unknown)} (valid: "
                            f"{', '.join(sorted(fields))})")
    build = build or getattr(cls, "from_dict", None) or (lambda data: cls(**data))
    values = {f.name: getattr(base, f.name) for f in dataclasses.fields(cls)}
    try:
        return build({**values, **given}), set(given)
    except (TypeError, ValueError) as error:
        raise SettingsError(f"{what}: {error}") from None
