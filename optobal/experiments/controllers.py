"""The humanoid balance controllers the runner knows, by name."""

from __future__ import annotations

from optobal.balance.fixed_gain import fixed_high, fixed_low
from optobal.balance.scheme import OpticalImpedanceController
from optobal.control.base import BalanceController
from optobal.errors import ConfigError
from optobal.experiments.calibration import TresTable
from optobal.robots import coman

#: name -> what it is (paper 003 section V and DESIGN.md "The balance scheme")
CONTROLLERS: dict[str, str] = {
    "vision": "paper 003's scheme with the camera and perception in the loop",
    "oracle": "the same scheme fed the true ball state (isolates perception error)",
    "blind": "the scheme without vision: CoP at the polygon centre, gains react to E_SGN",
    "fixed-high": "constant high gains, constant reference (paper 003 Fig. 6)",
    "fixed-low": "constant low gains, constant reference (paper 003 Fig. 7)",
}
#: controllers that need ball estimates, and those that need the t_res calibration
NEEDS_CAMERA = ("vision",)
NEEDS_ESTIMATES = ("vision", "oracle")


def make_controller(
    name: str, scene_xml=None, stance: str = coman.DEFAULT_STANCE
) -> BalanceController:
    """The controller `name`; the scheme's t_res table is the one of `scene_xml` and `stance`
    (the robot's stance decides how long a lean takes)."""
    if name not in CONTROLLERS:
        raise ConfigError(f"controller={name!r}: allowed values are {', '.join(CONTROLLERS)}")
    if name == "fixed-high":
        return fixed_high()
    if name == "fixed-low":
        return fixed_low()
    if name == "blind":
        return OpticalImpedanceController("blind", vision=False)
    table = TresTable(scene_xml or coman.SCENE_PENDULUM_XML, stance=stance)
    return OpticalImpedanceController(name, vision=True, t_res=table)
