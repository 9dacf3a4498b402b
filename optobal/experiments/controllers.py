"""The humanoid balance controllers the runner knows, by name."""

from __future__ import annotations

from collections.abc import Callable

from optobal.balance.fixed_gain import fixed_high, fixed_low
from optobal.control.base import BalanceController
from optobal.errors import ConfigError

CONTROLLERS: dict[str, Callable[[], BalanceController]] = {
    "fixed-high": fixed_high,
    "fixed-low": fixed_low,
}


def make_controller(name: str) -> BalanceController:
    try:
        factory = CONTROLLERS[name]
    except KeyError:
        raise ConfigError(
            f"controller={name!r}: allowed values are {', '.join(CONTROLLERS)}"
        ) from None
    return factory()
