"""One scenario identity for every robot: flat dict, stable hash, construction from a dict.

Every run configuration (the humanoid's `Scenario`, the comparison controllers' configs)
is a frozen dataclass with this mixin, so the results store, sweeps and resuming agree on
what "the same scenario" means.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
from collections.abc import Mapping
from typing import Any

from optobal.errors import ConfigError


def scenario_hash(scenario: Mapping[str, Any]) -> str:
    """16-hex-digit identity of a full flat scenario: SHA-256 of its sorted-key JSON."""
    text = json.dumps(dict(scenario), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


class ScenarioIdentity:
    """Mixin for frozen dataclasses: `to_dict`, `hash` and `from_dict`."""

    def to_dict(self) -> dict[str, Any]:
        """Flat, JSON-able scenario (every field, defaults resolved)."""
        return dataclasses.asdict(self)  # type: ignore[call-overload]

    def hash(self) -> str:
        """`scenario_hash` of `to_dict()`."""
        return scenario_hash(self.to_dict())

    @classmethod
    def from_dict(cls, values: Mapping[str, Any], coerce: bool = False):
        """A config from a (partial) flat dict; unknown keys are refused by name. With
        `coerce`, values (e.g. text from the command line) are first converted to their
        fields' declared types (`coerce_value`)."""
        fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
        unknown = sorted(set(values) - set(fields))
        if unknown:
            raise ConfigError(f"unknown parameter(s) {unknown}: allowed are {', '.join(fields)}")
        missing = [
            name
            for name, f in fields.items()
            if f.default is dataclasses.MISSING
            and f.default_factory is dataclasses.MISSING
            and name not in values
        ]
        if missing:
            raise ConfigError(f"{missing[0]}: required (no default)")
        if coerce:
            values = {k: coerce_value(k, v, fields[k].type) for k, v in values.items()}
        return cls(**values)

    @classmethod
    def defaults(cls) -> dict[str, Any]:
        """Field name -> default value (None where the field is required)."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(cls):  # type: ignore[arg-type]
            if f.default is not dataclasses.MISSING:
                out[f.name] = f.default
            elif f.default_factory is not dataclasses.MISSING:
                out[f.name] = f.default_factory()
            else:
                out[f.name] = None
        return out


_TRUE = ("true", "yes", "on", "1")
_FALSE = ("false", "no", "off", "0")


def coerce_value(name: str, value: Any, annotation: Any) -> Any:
    """`value` (possibly text from the command line) as a field of type `annotation`
    (``float``, ``int``, ``bool``, ``str``, optionally ``| None``); other types pass as
    they are. Raises ConfigError naming the field and the type expected."""
    if not isinstance(annotation, str):
        annotation = getattr(annotation, "__name__", str(annotation))
    kinds = {part.strip() for part in annotation.split("|")}
    if value is None or (
        "None" in kinds and isinstance(value, str) and value.lower() in ("none", "null")
    ):
        if "None" in kinds:
            return None
        raise ConfigError(f"{name}=None: a value of type {annotation} is required")
    try:
        if "bool" in kinds:
            if isinstance(value, bool):
                return value
            text = str(value).strip().lower()
            if text in _TRUE or text in _FALSE:
                return text in _TRUE
            raise ValueError
        if "float" in kinds and not isinstance(value, bool):
            return float(value)
        if "int" in kinds and not isinstance(value, bool):
            number = float(value)
            if not number.is_integer():
                raise ValueError
            return int(number)
        if "str" in kinds:
            return str(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{name}={value!r}: expected a value of type {annotation}") from None
    return value
