"""String options as enums that list their valid values in errors (shapely's ``ParamEnum``)."""

from __future__ import annotations

import enum
from typing import TypeVar

from .exceptions import InvalidValue

__all__ = ["Choice"]

_C = TypeVar("_C", bound="Choice")


class Choice(str, enum.Enum):
    """A string enum whose :meth:`parse` names the setting and the valid choices on error."""

    def __str__(self) -> str:
        return str(self.value)

    @classmethod
    def parse(cls: type[_C], value: str | _C, setting: str) -> _C:
        """The member named ``value``; ``ValueError("<setting> must be one of ..., got ...")``."""
        try:
            return cls(value)
        except ValueError:
            valid = ", ".join(m.value for m in cls)
            raise InvalidValue(f"{setting} must be one of {valid}, got {value!r}.") from None
