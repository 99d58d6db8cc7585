"""The argument parser of ``qiskit-astar``, generated from the declared options
(:mod:`.options`), and the checks that follow parsing.

argparse only splits the command line: every value is then checked by its option's
declaration (:meth:`~qiskit_astar.params.Param.parse`), and every option given where it does
not apply (for the planners, backend, schedule, graph and source chosen) is refused with one
message naming its flag. A bad value ends the command with one line (exit 2), not a usage block.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NoReturn

from .._version import __version__
from ..backends.names import parse_backend
from ..exceptions import InvalidValue
from ..params import Context, Param, ParamError, refuse_inapplicable
from ..planner import Planner, admissible_planner, get_planner
from .options import PLANNER_GROUP, Command, Option, commands, planner_options, source_of
from .status import EXIT_ERROR

__all__ = ["Values", "build_parser", "check_arguments", "flag_names"]


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors: ``qiskit-astar plan: error: ... (see --help)``."""

    def error(self, message: str) -> NoReturn:
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        raise SystemExit(EXIT_ERROR)


def _help(param: Param, default: Any = None) -> str:
    text = param.help or param.name
    shown = param.default if default is None else default
    if param.kind in ("int", "real") and (param.low is not None or param.high is not None):
        text += f"; {param.rule().removeprefix('a number ').removeprefix('an integer ')}"
    if param.kind == "seq" and param.item is not None and param.item.choices:
        text += f": {', '.join(param.item.choices)}"
    if isinstance(shown, tuple):
        shown = ",".join(str(getattr(v, "value", v)) for v in shown)
    if shown not in (None, False, "") and "default" not in text:
        text += f" (default {getattr(shown, 'value', shown)})"
    where = param.applies.describe()
    if where:
        text += f" [{where}]"
    return text.replace("%", "%%")


def _add(
    parser: argparse.ArgumentParser,
    option: Option,
    groups: dict[str, Any],
    exclusive: dict[str, Any],
    text: str | None = None,
) -> None:
    """Add ``option`` to ``parser`` in its group, with its help (``text``, else from its
    declaration).
    """
    target: Any = parser
    if option.group:
        if option.group not in groups:  # made once: setdefault would make an empty one each time
            groups[option.group] = parser.add_argument_group(option.group)
        target = groups[option.group]
    if option.exclusive:
        if option.exclusive not in exclusive:
            exclusive[option.exclusive] = target.add_mutually_exclusive_group()
        target = exclusive[option.exclusive]
    p = option.param
    shown = text if text is not None else _help(p)
    metavar = option.metavar or (
        p.name.upper() if p.kind not in ("choice",) else "{" + ",".join(p.choices) + "}"
    )
    if option.positional:
        target.add_argument(option.dest, metavar=option.metavar or p.name.upper(), help=shown)
    elif option.const is not None:
        target.add_argument(
            *option.flags,
            dest=option.dest,
            action="store_const",
            const=option.const,
            default=None,
            help=f"{p.flag} {option.const}",
        )
    elif p.kind == "flag" and not option.planner:
        target.add_argument(
            *option.flags, dest=option.dest, action="store_const", const="true", default=None, help=shown
        )
    elif p.kind == "flag":
        target.add_argument(
            *option.flags,
            dest=option.dest,
            action=argparse.BooleanOptionalAction,
            default=None,
            help=shown,
        )
    else:
        target.add_argument(
            *option.flags,
            dest=option.dest,
            default=None,
            metavar=metavar,
            action="append" if option.repeat else "store",
            help=shown,
        )


def build_parser() -> argparse.ArgumentParser:
    """The ``qiskit-astar`` parser with its subcommands, generated from :func:`.options.commands`."""
    p = _Parser(prog="qiskit-astar", description="Quantum-heuristic A* path planning (QAOA-A*, CQRW-A*).")
    p.add_argument("--version", action="version", version=f"qiskit-astar {__version__}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    settings = planner_options()
    for command in commands().values():
        cp = sub.add_parser(command.name, help=command.help)
        groups: dict[str, Any] = {}
        exclusive: dict[str, Any] = {}
        for option in command.options:
            _add(cp, option, groups, exclusive)
        if command.planner_settings:
            for users in settings.values():
                defaults = ", ".join(
                    f"{o.planner} required"
                    if o.param.required
                    else f"{o.planner} {getattr(o.param.default, 'value', o.param.default)}"
                    for o in users
                )
                first = dataclasses.replace(users[0], group=PLANNER_GROUP)
                where = first.param.applies.describe()
                text = _help(dataclasses.replace(first.param, default=None))
                text = text.removesuffix(f" [{where}]") if where else text
                _add(cp, first, groups, exclusive, f"{text} (default: {defaults})")
    return p


def help_reference(width: int = 100) -> str:
    """Every command's ``--help``, as Markdown (the committed CLI reference), at ``width``
    columns whatever the terminal.
    """
    previous = os.environ.get("COLUMNS")
    os.environ["COLUMNS"] = str(width)  # argparse wraps at the terminal's width
    try:
        p = build_parser()
        (sub,) = (a for a in p._actions if isinstance(a, argparse._SubParsersAction))
        parts = [("qiskit-astar", p)] + [(f"qiskit-astar {n}", c) for n, c in sub.choices.items()]
        out = ["# CLI reference", "", "Each command's `--help`, generated from the declarations.", ""]
        for name, parser in parts:
            out += [f"## `{name}`", "", "```text", parser.format_help().rstrip(), "```", ""]
        return "\n".join(out)
    finally:
        if previous is None:
            del os.environ["COLUMNS"]
        else:
            os.environ["COLUMNS"] = previous


@dataclass
class Values:
    """The parsed command line: each option's value (checked, or its default), what was given,
    and the chosen planners with their configs.
    """

    command: str
    values: dict[str, Any]
    given: frozenset[str]
    planners: list[Planner] = field(default_factory=list)
    configs: dict[str, Any] = field(default_factory=dict)
    raw_settings: dict[str, Any] = field(default_factory=dict)
    """The planner settings given, as written (by their option's dest)."""

    def __getattr__(self, name: str) -> Any:
        try:
            return self.__dict__["values"][name]
        except KeyError:
            raise AttributeError(name) from None


def flag_names(command: str) -> dict[str, str]:
    """Parameter names -> the flag that sets them in ``command`` (library errors name
    parameters, the command line names flags).
    """
    out: dict[str, str] = {}
    for option in commands()[command].options:
        if option.const is None:
            out.setdefault(option.param.name, option.flag)
            out.setdefault(option.dest, option.flag)
    for flag, users in planner_options().items():
        for o in users:
            out.setdefault(o.param.name, flag)
    return out


def _planners(command: Command, values: Mapping[str, Any]) -> list[Planner]:
    if command.name == "reproduce":
        return [get_planner(n) for n in values["planners"]]
    if command.name == "scen":
        return [get_planner(values["planner"] or admissible_planner(values["graph"]))]
    if command.name == "plan":
        return [get_planner(n) for n in values["planner"]]
    if command.name == "circuits":
        return [get_planner(values["planner"])]
    return []


def _context(
    command: Command, values: Mapping[str, Any], given: set[str], planners: list[Planner]
) -> Context:
    name = values.get("backend") or command.backend_default
    if command.name == "circuits" and values.get("all_fakes"):
        name = "fake:FakeFez"
    backend = None if name is None else parse_backend(name, "--backend")
    schedule = values.get("schedule")
    schedules: frozenset[str] | None
    if schedule is not None:
        schedules, text = frozenset({schedule.value}), f"{schedule.value} (--schedule)"
    else:
        schedules = frozenset(p.default_schedule for p in planners) or None
        text = ", ".join(f"{p.default_schedule} ({p.name}'s default)" for p in planners)
    graph = values.get("graph")
    return Context(
        planners={p.name: p.properties for p in planners} if planners else None,
        backend=None if backend is None else backend.kind,
        backend_text=f"backend {name!r}",
        schedules=schedules,
        schedule_text=text,
        graph=getattr(graph, "value", graph)
        if graph is not None
        else ("knn" if command.name in ("plan", "reproduce", "circuits") else None),
        source=source_of(values) if command.name == "plan" else None,
        given=frozenset(given),
    )


def check_arguments(args: argparse.Namespace) -> Values:
    """The parsed ``args`` checked: each value by its declaration, each option where it
    applies, each planner setting for the planners that declare it.

    Raises:
        InvalidType, InvalidValue: naming the flag.

    """
    command = commands()[args.command]
    values: dict[str, Any] = {}
    given: set[str] = set()
    for option in command.options:
        raw = getattr(args, option.dest, None)
        p = option.param
        if option.dest in values and raw is None:
            continue
        if raw is None:
            values[option.dest] = p.default
            continue
        given.add(p.name)
        if option.repeat:
            values[option.dest] = [str(r) for r in raw]
        elif p.kind == "flag":
            values[option.dest] = True
        else:
            values[option.dest] = p.parse(str(raw), label=option.flag)
    planners = _planners(command, values)
    labels = {o.param.name: o.flag for o in command.options if o.const is None}
    refuse_inapplicable(
        [o.param for o in command.options if o.const is None],
        _context(command, values, given, planners),
        label=lambda p: labels.get(p.name, p.flag),
    )
    out = Values(command=command.name, values=values, given=frozenset(given), planners=planners)
    if command.planner_settings:
        out.configs = _configs(args, values, planners)
        out.raw_settings = {
            users[0].dest: getattr(args, users[0].dest, None)
            for users in planner_options().values()
            if getattr(args, users[0].dest, None) is not None
        }
    return out


def _configs(args: argparse.Namespace, values: Mapping[str, Any], planners: list[Planner]) -> dict[str, Any]:
    """Each chosen quantum planner's config: its preset with the settings given for it."""
    settings: dict[str, dict[str, Any]] = {p.name: {} for p in planners}
    chosen = {p.name for p in planners}
    for flag, users in planner_options().items():
        raw = getattr(args, users[0].dest, None)
        if raw is None:
            continue
        mine = [o for o in users if o.planner in chosen]
        if not mine:
            having = ", ".join(sorted({o.planner for o in users}))
            raise InvalidValue(f"{flag} applies to {having}, not to {', '.join(sorted(chosen)) or 'none'}.")
        for o in mine:
            value = (
                o.param.check(raw, label=flag)
                if isinstance(raw, bool)
                else o.param.parse(str(raw), label=flag)
            )
            settings[o.planner][o.param.name] = value
    preset = values.get("preset") or "default"
    return {p.name: p.make_config(preset, **settings[p.name]) if p.quantum else None for p in planners}


def named(exc: BaseException, command: str) -> str:
    """The message of ``exc`` with the parameters it names written as the flags that set them:
    a declared check's own parameter exactly, other names (``BackendConfig.shots``,
    ``batch_rows``, ``out=``) by pattern.
    """
    flags = flag_names(command)
    if isinstance(exc, ParamError) and getattr(exc, "label", None) in (exc.param.label, exc.param.name):
        return exc.named(flags.get(exc.param.name, exc.param.label))
    if isinstance(exc, ParamError):
        return _in_flags(str(exc), flags) if not str(getattr(exc, "label", "")).startswith("--") else str(exc)
    return _in_flags(str(exc), flags)


def _in_flags(message: str, flags: dict[str, str]) -> str:
    """``message`` with the parameters the command line sets written as their flags: names
    with an underscore (``batch_rows``, ``BackendConfig.optimization_level``), ``name=``, and
    ``function() name``.
    """
    message = re.sub(
        r"(?<![.\w])([a-z_]+)=(True|)(?=[\s,.;:)]|$)", lambda m: flags.get(m.group(1), m.group(0)), message
    )
    message = re.sub(r"\b[A-Z]\w*\.([a-z_]+)\b", lambda m: flags.get(m.group(1), m.group(0)), message)
    message = re.sub(r"\b[a-z_]+\(\) ([a-z_]+)\b", lambda m: flags.get(m.group(1), m.group(0)), message)
    return re.sub(r"(?<![.\w-])[a-z]+(?:_[a-z]+)+\b", lambda m: flags.get(m.group(0), m.group(0)), message)
