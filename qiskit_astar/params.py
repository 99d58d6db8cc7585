"""Parameters declared once: type, range or choices, unit, default, help, and where each applies.

Every setting a user can give (a config field, an argument of :func:`~qiskit_astar.plan`, a
backend option, a ``--grid`` key, a command-line option) is a :class:`Param`. The checks of
the Python API, the command-line parser, the grid's keys, the option tables of the docs and
the common tests are all generated from these declarations, so a parameter added later is
checked, offered and tested without anyone writing that code again (scikit-learn's
``_param_validation`` is the model).

A config dataclass declares its fields with :func:`setting` and checks them all in
``__post_init__`` with :func:`check_fields`; a plugin's config does the same::

    @dataclass(frozen=True, kw_only=True)
    class CoinConfig:
        scale: float = setting(1.0, help="influence at which the coin flips", low=0, low_open=True)

        def __post_init__(self) -> None:
            check_fields(self)

Where a parameter applies is its :class:`Scope`: the planners (quantum ones, ones that draw
random numbers), the backend kinds, the schedules, the graph kinds and the sources it means
something for, and the parameters it needs or excludes. A parameter given where it does not
apply is refused with one message template, naming it (:func:`refuse_inapplicable`): an
option that changes nothing is an error, never silently ignored.
"""

from __future__ import annotations

import dataclasses
import enum
import math
import numbers
import os
import re
import sys
import typing
from collections.abc import Callable, Iterable, Mapping, Sequence
from collections.abc import Set as AbstractSet
from dataclasses import dataclass, field
from typing import Any

from .exceptions import InputError, InvalidType, InvalidValue

__all__ = [
    "BACKEND_KINDS",
    "Context",
    "Param",
    "ParamError",
    "Scope",
    "check_fields",
    "declared",
    "fields_dict",
    "given_arguments",
    "owners",
    "refuse_inapplicable",
    "register_owner",
    "setting",
]

KINDS = ("int", "real", "flag", "text", "choice", "point", "path", "seq", "object")
"""What a parameter's values are."""

EFFECTS = ("result", "output", "run")
"""What a parameter's value changes (:attr:`Param.effect`)."""

BACKEND_KINDS = {
    "exact": "exact",
    "aer": "aer",
    "aer-shots": "aer-shots",
    "fake": "fake:NAME",
    "ibm": "ibm[:NAME]",
    "backend": "a BackendV2",
    "sampler": "a BaseSamplerV2",
    "estimator": "a BaseEstimatorV2",
}
"""The kinds of backend a scope can name, with how reports write them."""

SOURCES = {"scenario": "--scenario (a generated scene)", "env": "--env (a GeoJSON file)", "map": "--map"}
"""Where an environment comes from (the command line's sources)."""

SMALLEST_NORMAL = sys.float_info.min
"""The smallest normal double: below it (and above 0) a number is subnormal, and refused, as a
declared real and as a coordinate (GEOS's prepared and plain predicates disagree beside one)."""


def is_subnormal(x: float) -> bool:
    """Whether ``x`` is non-zero and smaller in size than :data:`SMALLEST_NORMAL`."""
    return x != 0 and abs(x) < SMALLEST_NORMAL


class ParamError(InputError):
    """Base of the errors a declared check raises: they know their parameter, so the command
    line can name its flag where the Python API names the parameter.
    """

    param: Param
    detail: str

    def named(self, label: str) -> str:
        """The message with the parameter written as ``label`` (a flag, ``Owner.field``)."""
        return f"{label} {self.detail}"


class _Invalid(ParamError, InvalidValue):
    def __init__(self, param: Param, detail: str, label: str) -> None:
        self.param, self.detail, self.label = param, detail, label
        super().__init__(f"{label} {detail}")

    def __reduce__(self) -> Any:  # workers send their errors back pickled
        return (type(self), (self.param, self.detail, self.label))


class _Wrong(ParamError, InvalidType):
    def __init__(self, param: Param, detail: str, label: str) -> None:
        self.param, self.detail, self.label = param, detail, label
        super().__init__(f"{label} {detail}")

    def __reduce__(self) -> Any:
        return (type(self), (self.param, self.detail, self.label))


def _fmt(x: float) -> str:
    return f"{x:g}" if isinstance(x, float) else str(x)


PLANNER_PROPERTIES = {
    "quantum": ("quantum planners", "quantum planners"),
    "seeded": ("seeded planners", "planners that draw random numbers"),
    "cached": ("qaoa", "planners that cache optimised parameters"),
    "estimates": ("qaoa", "planners whose heuristic asks for expectation values"),
}
"""The planner properties a scope may ask for: how ``--help`` names them, and how a refusal does."""


@dataclass(frozen=True, kw_only=True)
class Scope:
    """Where a parameter means something. Every field left at None (or empty) holds anywhere;
    a parameter applies where all of them hold.
    """

    planner: str | None = None
    """A property that some chosen planner must have: ``quantum`` (runs circuits), ``seeded``
    (draws random numbers of its own) or ``cached`` (caches optimised parameters)."""
    backends: AbstractSet[str] | None = None
    """The backend kinds (:data:`BACKEND_KINDS`) it applies to."""
    label: str = ""
    """How messages name ``backends`` ("devices", "sampling backends")."""
    schedules: AbstractSet[str] | None = None
    """The schedules (``lazy``, ``eager``, ``frontier``) it applies to."""
    graphs: AbstractSet[str] | None = None
    """The graph kinds it applies to."""
    sources: AbstractSet[str] | None = None
    """Where the environment comes from (:data:`SOURCES`)."""
    needs: tuple[str, ...] = ()
    """Parameters that must be given beside it."""
    excludes: tuple[str, ...] = ()
    """Parameters that must not be given beside it."""

    def __post_init__(self) -> None:
        for name in ("backends", "schedules", "graphs", "sources"):
            value = getattr(self, name)
            if value is not None:
                object.__setattr__(self, name, frozenset(value))
        unknown = (self.backends or frozenset()) - set(BACKEND_KINDS)
        if unknown:
            raise ValueError(f"Scope.backends has unknown kinds {sorted(unknown)}.")

    def also(self, **more: Any) -> Scope:
        """The scope with more requirements (an unset field of this one takes ``more``'s)."""
        return dataclasses.replace(self, **{k: v for k, v in more.items() if not getattr(self, k)})

    def describe(self) -> str:
        """Where it applies, in a few words (for ``--help`` and the docs); "" for everywhere."""
        parts = []
        if self.planner is not None:
            parts.append(PLANNER_PROPERTIES.get(self.planner, (self.planner,))[0])
        if self.backends is not None:
            parts.append(self.label or self.backend_text())
        if self.schedules is not None:
            parts.append(" or ".join(sorted(self.schedules)) + " schedule")
        if self.graphs is not None:
            parts.append(" or ".join(sorted(self.graphs)) + " graph")
        if self.sources is not None:
            parts.append(" or ".join(sorted(self.sources)))
        if self.needs:
            parts.append("with " + " or ".join(self.needs))
        return "; ".join(parts)

    def backend_text(self) -> str:
        """The backend kinds in words."""
        kinds = ", ".join(BACKEND_KINDS[k] for k in BACKEND_KINDS if k in (self.backends or ()))
        return f"{self.label} ({kinds})" if self.label else kinds

    def why_not(self, ctx: Context, label: Callable[[str], str]) -> str | None:
        """What of this scope ``ctx`` lacks, as the end of ``"<name> applies to ..."``; None
        when it applies.
        """
        if self.planner is not None and ctx.planners is not None:
            having = [n for n, props in ctx.planners.items() if self.planner in props]
            if not having:
                chosen = ", ".join(ctx.planners) or "none"
                what = PLANNER_PROPERTIES.get(self.planner, ("", self.planner))[1]
                return f"applies to {what}, not to {chosen}"
        if self.backends is not None and ctx.backend is not None and ctx.backend not in self.backends:
            return f"applies to {self.backend_text()}, not to {ctx.backend_text or ctx.backend}"
        if self.schedules is not None and ctx.schedules is not None and not (ctx.schedules & self.schedules):
            wanted = " or ".join(sorted(self.schedules))
            return f"applies to the {wanted} schedule, not to {ctx.schedule_text or ', '.join(ctx.schedules)}"
        if self.graphs is not None and ctx.graph is not None and ctx.graph not in self.graphs:
            return f"applies to the {' or '.join(sorted(self.graphs))} graph, not to {ctx.graph}"
        if self.sources is not None and ctx.source is not None and ctx.source not in self.sources:
            wanted = " or ".join(SOURCES.get(s, s) for s in sorted(self.sources))
            return f"applies to {wanted}, not to {SOURCES.get(ctx.source, ctx.source)}"
        if self.needs and ctx.given is not None and not (set(self.needs) & ctx.given):
            return f"applies with {' or '.join(label(n) for n in self.needs)}, which is not given"
        for other in self.excludes:
            if ctx.given is not None and other in ctx.given:
                return f"applies without {label(other)}, not beside it: choose one"
        return None


ALWAYS = Scope()


@dataclass(frozen=True, kw_only=True)
class Context:
    """What a call is about, for the scopes to be checked against; None: not known here (that
    part of every scope is taken to hold).
    """

    planners: Mapping[str, frozenset[str]] | None = None
    """The chosen planners by name, each with its properties (``quantum``, ``seeded``)."""
    backend: str | None = None
    """The backend's kind (:data:`BACKEND_KINDS`)."""
    backend_text: str = ""
    """How messages name the backend (``backend 'aer'``)."""
    schedules: frozenset[str] | None = None
    """The schedules the planners will run on."""
    schedule_text: str = ""
    """How messages name them (``eager, euclidean's default``)."""
    graph: str | None = None
    """The graph kind."""
    source: str | None = None
    """Where the environment comes from."""
    given: frozenset[str] | None = None
    """The parameters given (explicitly, or away from their default)."""


@dataclass(frozen=True, kw_only=True)
class Param:
    """One parameter: what values it takes, its default, its help, and where it applies."""

    name: str
    """The Python name (``batch_rows``)."""
    kind: str
    """One of :data:`KINDS`."""
    help: str = ""
    """One line for ``--help`` and the docs."""
    default: Any = None
    """The default; None where the parameter is unset unless given."""
    low: float | None = None
    """Smallest value (``int``, ``real``)."""
    high: float | None = None
    """Largest value; every ``real`` parameter declares one (1e308 is nobody's setting)."""
    low_open: bool = False
    """Whether ``low`` itself is excluded."""
    high_open: bool = False
    """Whether ``high`` itself is excluded."""
    choices: tuple[str, ...] = ()
    """The valid strings of a ``choice`` (or a ``text`` limited to them)."""
    enum: type[enum.Enum] | None = None
    """The enum a ``choice`` parses into (its values are the choices)."""
    optional: bool = False
    """Whether None is a value (meaning unset: the default applies)."""
    required: bool = False
    """Whether it must be given (a config field without a default)."""
    pattern: str | None = None
    """A regular expression a ``text`` or ``path`` must match in full."""
    pattern_help: str = ""
    """What ``pattern`` asks for, in words (the rule then says this, not the expression)."""
    item: Param | None = None
    """The items' declaration of a ``seq``."""
    distinct: bool = False
    """Whether a ``seq``'s items must differ."""
    length: int | None = None
    """The number of items of a ``seq`` (None: any, at least one)."""
    unit: str = ""
    """The unit, for the docs (``s``, ``shots``)."""
    applies: Scope = ALWAYS
    """Where it applies."""
    flag: str = ""
    """The command-line flag, where one is offered ("": ``--`` and the name with dashes)."""
    cli: bool = True
    """Whether the command line offers it (a config field may be for the Python API only)."""
    effect: str = "result"
    """What a changed value changes: ``result`` (what the result records: the common tests
    check that it does), ``output`` (where or how results are written: a folder, a format) or
    ``run`` (how the run goes, not what it finds: worker processes, a progress bar, a limit)."""
    owner: str = ""
    """Who declares it, for messages (``QAOAConfig``, ``plan()``); set by :func:`register_owner`."""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"Param.kind must be one of {', '.join(KINDS)}, got {self.kind!r}.")
        if self.enum is not None and not self.choices:
            object.__setattr__(self, "choices", tuple(str(m.value) for m in self.enum))
        if self.kind == "choice" and not self.choices:
            raise ValueError(f"Param {self.name!r} is a choice without choices.")
        if self.effect not in EFFECTS:
            raise ValueError(f"Param.effect must be one of {', '.join(EFFECTS)}, got {self.effect!r}.")
        if self.kind == "real" and (self.high is None or self.high >= 1e300):
            raise ValueError(f"Param {self.name!r} is a real number without a finite upper limit.")
        if not self.flag:
            object.__setattr__(self, "flag", "--" + self.name.replace("_", "-"))

    # ------------------------------------------------------------------ naming
    @property
    def label(self) -> str:
        """How the Python API names it: ``QAOAConfig.p``, ``plan() seed``, or the bare name."""
        if not self.owner:
            return self.name
        return f"{self.owner} {self.name}" if self.owner.endswith(")") else f"{self.owner}.{self.name}"

    def rule(self) -> str:
        """What a valid value is, in words (``an integer in [1, 16]``)."""
        if self.kind in ("int", "real"):
            lo = None if self.low is None else ("(" if self.low_open else "[") + _fmt(self.low)
            hi = None if self.high is None else _fmt(self.high) + (")" if self.high_open else "]")
            if lo and hi:
                span = f"in {lo}, {hi}"
            elif lo:
                span = f"{'>' if self.low_open else '>='} {_fmt(self.low)}"  # type: ignore[arg-type]
            elif hi:
                span = f"{'<' if self.high_open else '<='} {_fmt(self.high)}"  # type: ignore[arg-type]
            else:
                span = ""
            if self.kind == "int":
                return f"an integer {span}".rstrip()
            return f"a number {span}".rstrip() if span else "a finite number"
        if self.kind == "flag":
            return "True or False"
        if self.kind == "choice" or self.choices:
            return "one of " + ", ".join(self.choices)
        if self.kind == "point":
            return "a pair of finite numbers x, y"
        if self.kind == "path":
            if self.pattern_help:
                return self.pattern_help
            return "a file or folder name" + (f" matching {self.pattern}" if self.pattern else " (not empty)")
        if self.kind == "seq":
            inner = self.item.rule() if self.item is not None else "values"
            count = str(self.length) if self.length is not None else "one or more"
            return f"{count} {'distinct ' if self.distinct else ''}values, each {inner}"
        if self.kind == "text":
            if self.pattern_help:
                return self.pattern_help
            return "a non-empty string" + (f" matching {self.pattern}" if self.pattern else "")
        return "a value"

    def _refuse(self, value: Any, label: str | None, *, wrong_type: bool = False, why: str = "") -> Exception:
        got = f"{type(value).__name__} {value!r}" if wrong_type else repr(value)
        rule = self.rule()
        if not wrong_type and self.kind == "real":  # the type is right: say the range
            rule = rule.removeprefix("a number ")
        detail = f"must be {rule}{why}, got {got}."
        name = label or self.label
        return _Wrong(self, detail, name) if wrong_type else _Invalid(self, detail, name)

    # ------------------------------------------------------------------ checking
    def check(self, value: Any, *, label: str | None = None) -> Any:
        """``value`` as this parameter takes it (ints as int, reals as float with -0.0 as 0.0,
        choices as their enum member), or :class:`~qiskit_astar.exceptions.InvalidType` /
        :class:`~qiskit_astar.exceptions.InvalidValue` naming it.
        """
        if value is None:
            if self.optional:
                return None
            raise self._refuse(value, label, wrong_type=True)
        kind = self.kind
        if kind in ("int", "real"):
            return self._check_number(value, label)
        if kind in ("point", "seq"):
            return self._check_items(value, label)
        if kind == "flag":
            if not isinstance(value, bool):
                if type(value).__name__ == "bool_":  # numpy's
                    return bool(value)
                raise self._refuse(value, label, wrong_type=True)
            return value
        if kind == "choice":
            if isinstance(value, enum.Enum) and self.enum is not None and isinstance(value, self.enum):
                return value
            if not isinstance(value, str):
                raise self._refuse(value, label, wrong_type=True)
            if value not in self.choices:
                raise self._refuse(value, label)
            return self.enum(value) if self.enum is not None else value
        if kind == "text":
            if not isinstance(value, str):
                raise self._refuse(value, label, wrong_type=True)
            if not value or (self.choices and value not in self.choices):
                raise self._refuse(value, label)
            if self.pattern is not None and re.fullmatch(self.pattern, value) is None:
                raise self._refuse(value, label)
            return value
        if kind == "path":
            if not isinstance(value, str | os.PathLike):
                raise self._refuse(value, label, wrong_type=True)
            text = os.fspath(value)
            if not isinstance(text, str) or not text or "\x00" in text:
                raise self._refuse(value, label)
            if self.pattern is not None and re.fullmatch(self.pattern, text) is None:
                raise self._refuse(value, label)
            return text
        return value

    def _check_number(self, value: Any, label: str | None) -> Any:
        """An int or a real, in range."""
        if self.kind == "int":
            if isinstance(value, bool) or not isinstance(value, numbers.Integral):
                raise self._refuse(value, label, wrong_type=True)
            v = int(value)
            if not self._in_range(v):
                raise self._refuse(value, label)
            return v
        if self.kind == "real":
            if isinstance(value, bool) or not isinstance(value, numbers.Real):
                raise self._refuse(value, label, wrong_type=True)
            x = float(value)
            if not math.isfinite(x) or not self._in_range(x):
                raise self._refuse(value, label)
            if is_subnormal(x):
                raise self._refuse(
                    value, label, why=f" and not subnormal (0, or at least {SMALLEST_NORMAL:.3g} in size)"
                )
            return x + 0.0  # -0.0 is 0.0
        raise AssertionError(self.kind)  # only called for its kinds

    def _check_items(self, value: Any, label: str | None) -> Any:
        """A point or a sequence, item by item."""
        if self.kind == "point":
            if isinstance(value, str) or not isinstance(value, Sequence | tuple) or len(value) != 2:
                raise self._refuse(value, label, wrong_type=True)
            xy = []
            for v in value:
                if isinstance(v, bool) or not isinstance(v, numbers.Real):
                    raise self._refuse(value, label, wrong_type=True)
                if not math.isfinite(float(v)):
                    raise self._refuse(value, label)
                xy.append(float(v) + 0.0)
            return (xy[0], xy[1])
        if self.kind == "seq":
            if isinstance(value, str | bytes) or not isinstance(value, Iterable):
                raise self._refuse(value, label, wrong_type=True)
            items = tuple(value)
            if self.item is not None:
                items = tuple(
                    self.item.check(v, label=f"{label or self.label}[{i}]") for i, v in enumerate(items)
                )
            if not items or (self.length is not None and len(items) != self.length):
                raise self._refuse(value, label)
            if self.distinct and len(set(map(_plain, items))) != len(items):
                raise self._refuse(value, label, why=" (one is given twice)")
            return items
        raise AssertionError(self.kind)  # only called for its kinds

    def _in_range(self, v: float) -> bool:
        if self.low is not None and (v <= self.low if self.low_open else v < self.low):
            return False
        return not (self.high is not None and (v >= self.high if self.high_open else v > self.high))

    def parse(self, text: str, *, label: str | None = None) -> Any:
        """A command-line string as this parameter's value, checked (``"3"`` -> 3)."""
        name = label or self.flag
        if self.kind == "int":
            try:
                value: Any = int(text.strip())
            except ValueError:
                raise _Wrong(self, f"must be {self.rule()}, got {text!r}.", name) from None
        elif self.kind == "real":
            try:
                value = float(text.strip())
            except ValueError:
                raise _Wrong(self, f"must be {self.rule()}, got {text!r}.", name) from None
        elif self.kind == "flag":
            lowered = text.strip().lower()
            if lowered not in ("true", "false", "1", "0", "yes", "no"):
                raise _Wrong(self, f"must be true or false, got {text!r}.", name)
            value = lowered in ("true", "1", "yes")
        elif self.kind == "point":
            parts = text.split(",")
            try:
                if len(parts) != 2:
                    raise ValueError
                value = (float(parts[0]), float(parts[1]))
            except ValueError:
                raise _Wrong(self, f"must be X,Y (two numbers), got {text!r}.", name) from None
        elif self.kind == "seq" and self.item is not None:
            value = tuple(self.item.parse(t.strip(), label=name) for t in text.split(","))
            try:
                return self.check(value, label=name)
            except _Invalid as exc:  # the list as a whole: say it as it was written
                raise _Invalid(self, exc.detail.rsplit(", got ", 1)[0] + f", got {text!r}.", name) from None
        else:
            value = text
        return self.check(value, label=name)

    # ------------------------------------------------------------------ for the common tests
    def invalid_values(self) -> list[Any]:
        """Values this declaration refuses, derived from it (as scikit-learn's common tests
        derive them): the wrong type, NaN, infinities, 1e308, a subnormal, each side of the
        range, a string outside the choices, an empty string.
        """
        out: list[Any] = []
        if self.kind in ("int", "real"):
            out += ["3", [1], True, 1e308]
            if self.kind == "int":
                out += [2.5]
            else:
                out += [math.nan, math.inf, -math.inf, 1e-320]
            for edge, side, opened in ((self.low, -1, self.low_open), (self.high, 1, self.high_open)):
                if edge is None:
                    continue
                if self.kind == "int":
                    out.append(int(edge) + side * (0 if opened else 1))
                else:
                    out.append(edge if opened else math.nextafter(edge, side * math.inf))
        elif self.kind == "flag":
            out += ["yes", 1]
        elif self.kind in ("choice", "text"):
            out += [3, "", " "] + (["no-such-choice"] if self.choices else [])
        elif self.kind == "path":
            out += [3, ""]
        elif self.kind == "point":
            out += ["1,2", (1.0,), (math.nan, 0.0), (math.inf, 1.0)]
        elif self.kind == "seq":
            out += ["ab", 3, ()]
        if not self.optional and self.kind != "object":
            out.append(None)
        return out

    def other_value(self) -> Any:
        """A valid value other than the default (for the tests that a changed value changes
        what a result records), or None where none can be derived.
        """
        d = self.default
        if self.kind == "flag":
            return not bool(d)
        if self.kind == "choice":
            current = getattr(d, "value", d)
            return next((c for c in self.choices if c != current and not (d is None and c == "none")), None)
        if self.kind == "int":
            lo = int(self.low) + (1 if self.low_open else 0) if self.low is not None else 0
            hi = int(self.high) - (1 if self.high_open else 0) if self.high is not None else lo + 10
            for v in (lo + 1, lo, hi):
                if v != d and lo <= v <= hi:
                    return v
            return None
        if self.kind == "real":
            low = self.low if self.low is not None else -1.0
            high = self.high if self.high is not None else low + 2
            for x in (low + (high - low) * 0.37, (low + d) / 2 if isinstance(d, int | float) else low):
                if x != d and self._in_range(x):
                    return float(x)
        return None


def _plain(value: Any) -> Any:
    """A hashable form for the distinctness check."""
    if isinstance(value, enum.Enum):
        return value.value
    if isinstance(value, list):
        return tuple(_plain(v) for v in value)
    return value


# ---------------------------------------------------------------------- dataclass fields
_PARAM = "qiskit_astar.param"


def setting(
    default: Any = dataclasses.MISSING, *, help: str = "", cli: bool = True, **declaration: Any
) -> Any:
    """A dataclass field declared as a :class:`Param` (its name and owner come from the class).

    ``cli=False`` keeps it off the command line (it stays checked and in the docs). The kind is
    taken from the default where not given: an int, a float, a bool, a str or an enum member.
    """
    kind = declaration.pop("kind", None) or _kind_of(default, declaration)
    if kind == "choice" and declaration.get("enum") is None and isinstance(default, enum.Enum):
        declaration["enum"] = type(default)
    param = Param(
        name="_",
        kind=kind,
        help=help,
        cli=cli,
        default=None if default is dataclasses.MISSING else default,
        **declaration,
    )
    meta = {_PARAM: param, "cli": help if cli else None}
    if default is dataclasses.MISSING:
        return field(metadata=meta)
    if isinstance(default, list | dict | set):
        return field(default_factory=lambda: type(default)(default), metadata=meta)
    return field(default=default, metadata=meta)


def _kind_of(default: Any, declaration: Mapping[str, Any]) -> str:
    if declaration.get("enum") is not None or isinstance(default, enum.Enum) or declaration.get("choices"):
        return "choice"
    if isinstance(default, bool):
        return "flag"
    if isinstance(default, numbers.Integral):
        return "int"
    if isinstance(default, numbers.Real):
        return "real"
    if isinstance(default, str):
        return "text"
    if isinstance(default, tuple) and len(default) == 2:
        return "point"
    raise ValueError(f"setting(): cannot tell the kind of {default!r}; pass kind=.")


_DECLARED: dict[type, tuple[Param, ...]] = {}


def declared(cls: type) -> tuple[Param, ...]:
    """The parameters of a config dataclass: its fields declared with :func:`setting`, and
    (for configs written before it) the fields with ``metadata={"cli": help}``, typed from
    their annotation and default, with no range beyond their type's.

    Raises:
        TypeError: ``cls`` is not a dataclass, or a ``cli`` field has a type the command line
            cannot give (the message names the field and its type).

    """
    if cls in _DECLARED:
        return _DECLARED[cls]
    if not dataclasses.is_dataclass(cls):
        raise TypeError(f"{getattr(cls, '__name__', cls)!r} is not a dataclass.")
    hints = _hints(cls)
    out = []
    for f in dataclasses.fields(cls):
        param = f.metadata.get(_PARAM)
        if param is None and f.metadata.get("cli") is None:
            continue
        if param is None:
            param = _inferred(cls, f, hints.get(f.name))
        required = f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
        out.append(
            dataclasses.replace(
                param,
                name=f.name,
                flag="--" + f.name.replace("_", "-"),
                owner=cls.__name__,
                default=None if required else param.default,
                required=required,
            )
        )
    _DECLARED[cls] = tuple(out)
    return _DECLARED[cls]


def _hints(cls: type) -> dict[str, Any]:
    try:
        return typing.get_type_hints(cls)
    except Exception:  # an annotation that does not resolve: fall back to the defaults' types
        return {}


def _inferred(cls: type, f: dataclasses.Field[Any], hint: Any) -> Param:
    """A :class:`Param` for a field declared only with ``metadata={"cli": help}``."""
    optional = False
    origin = typing.get_origin(hint)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        optional = len(args) < len(typing.get_args(hint))
        hint = args[0] if len(args) == 1 else None
    default = f.default if f.default is not dataclasses.MISSING else None
    kind: str | None = None
    extra: dict[str, Any] = {}
    if isinstance(hint, type) and issubclass(hint, enum.Enum):
        kind, extra["enum"] = "choice", hint
    elif hint is bool or (hint is None and isinstance(default, bool)):
        kind = "flag"
    elif hint is int or (hint is None and isinstance(default, int) and not isinstance(default, bool)):
        kind = "int"
    elif hint is float or (hint is None and isinstance(default, float)):
        kind, extra["high"] = "real", 1e12
        extra["low"] = -1e12
    elif hint is str or (hint is None and isinstance(default, str)):
        kind = "text"
    elif typing.get_origin(hint) is typing.Literal:
        kind, extra["choices"] = "choice", tuple(str(a) for a in typing.get_args(hint))
    if kind is None:
        raise TypeError(
            f"{cls.__name__}.{f.name} has metadata 'cli' but type {hint!r}, which the command line "
            "cannot give; use int, float, bool, str, an Enum or a Literal, or declare it with "
            "qiskit_astar.params.setting(kind=...)."
        )
    return Param(
        name=f.name,
        kind=kind,
        help=str(f.metadata.get("cli") or ""),
        default=default,
        optional=optional,
        **extra,
    )


def check_fields(obj: Any, context: Context | None = None, *, write: bool = True) -> None:
    """Check every declared field of the frozen dataclass ``obj`` against its declaration
    (writing back the normalised value, unless ``write`` is False: an object of someone
    else's), then refuse those given where they do not apply in ``context``. A field away
    from its default counts as given.

    Raises:
        InvalidType: a field has the wrong type.
        InvalidValue: a field is out of its range or choices, or does not apply here.

    """
    params = declared(type(obj))
    given = set()
    for p in params:
        if p.kind == "object":  # checked by its owner, which says in ``context`` whether it was given
            continue
        value = p.check(getattr(obj, p.name))
        if write:
            object.__setattr__(obj, p.name, value)
        if not _same(value, p.default):
            given.add(p.name)
    if context is not None:
        refuse_inapplicable(
            params, dataclasses.replace(context, given=frozenset(given) | (context.given or set()))
        )


def refuse_inapplicable(
    params: Iterable[Param], context: Context, *, label: Callable[[Param], str] | None = None
) -> None:
    """Refuse the first of ``params`` given in ``context`` (``context.given``) where its scope
    does not hold, with one message template: ``"<name> applies to <where>, not to <what>."``.

    Raises:
        InvalidValue: naming the parameter, where it applies and what the call is.

    """
    params = list(params)
    by_name = {p.name: p for p in params}
    name_of = label or (lambda p: p.label)

    def other(name: str) -> str:
        return name_of(by_name[name]) if name in by_name else name

    failing = []
    for p in params:
        if context.given is not None and p.name not in context.given:
            continue
        why = p.applies.why_not(context, other)
        if why is not None:
            failing.append((p, why))
    if failing:
        p, why = failing[0]
        others = sorted({name_of(q) for q, _ in failing[1:]} - {name_of(p)})
        more = (
            f" Nor does {others[0]}."
            if len(others) == 1
            else f" Nor do {', '.join(others)}."
            if others
            else ""
        )
        raise _Invalid(p, why + "." + more, name_of(p))


def given_arguments(params: Iterable[Param], arguments: Mapping[str, Any]) -> dict[str, Any]:
    """The arguments of a call that were given (not None, not their default), each checked by
    its declaration (objects pass as they are): what :func:`refuse_inapplicable` then checks.
    """
    out = {}
    for p in params:
        value = arguments.get(p.name)
        if value is None and p.kind != "object" and not p.optional and p.default is not None:
            p.check(value)  # None is no value of it: refused, naming it
        if value is None or (p.kind != "object" and _same(value, p.default)):
            continue
        out[p.name] = value if p.kind == "object" else p.check(value)
    return out


def _same(a: Any, b: Any) -> bool:
    """Equal and of one type (``True`` is not ``1``, nor ``1.0`` the int ``1``'s equal here)."""
    a, b = _plain(a), _plain(b)
    return type(a) is type(b) and bool(a == b)


def fields_dict(config: Any) -> dict[str, Any]:
    """Every field of a frozen config dataclass, JSON-ready (enums as their values, tuples as
    lists): what reports record and cache keys hash, so a field added later is in both
    without anyone remembering to add it.
    """

    def plain(value: Any) -> Any:
        if isinstance(value, enum.Enum):
            return value.value
        if isinstance(value, tuple | list):
            return [plain(v) for v in value]
        if isinstance(value, numbers.Integral) and not isinstance(value, bool):
            return int(value)
        if isinstance(value, numbers.Real) and not isinstance(value, bool):
            return float(value)
        return value

    return {f.name: plain(getattr(config, f.name)) for f in dataclasses.fields(config)}


# ---------------------------------------------------------------------- the registry of owners
_OWNERS: dict[str, tuple[Param, ...]] = {}


def register_owner(owner: str, params: Iterable[Param]) -> tuple[Param, ...]:
    """Record the parameters of a function or class (``plan()``, ``check_scen()``) under
    ``owner``, for the docs and the common tests; returns them with their owner set.
    """
    out = tuple(dataclasses.replace(p, owner=owner) for p in params)
    _OWNERS[owner] = out
    return out


def owners() -> dict[str, tuple[Param, ...]]:
    """Every owner registered so far with its parameters (config classes once declared)."""
    found = dict(_OWNERS)
    for cls, params in _DECLARED.items():
        found.setdefault(cls.__name__, params)
    return found
