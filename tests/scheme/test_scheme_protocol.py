"""The humanoid controllers' protocol: reset, then step; the scheme's ball-aware extension."""

from __future__ import annotations

from optobal.balance.fixed_gain import fixed_high, fixed_low
from optobal.balance.scheme import OpticalImpedanceController
from optobal.control.base import BalanceController, BallAwareController, uses_ball_estimates


def test_every_humanoid_controller_steps_and_only_the_scheme_is_ball_aware():
    blind = OpticalImpedanceController("blind", vision=False)
    oracle = OpticalImpedanceController("oracle", vision=True, t_res=lambda d: 0.3)
    fixed = [fixed_high(), fixed_low()]
    for ctl in (blind, oracle, *fixed):
        assert isinstance(ctl, BalanceController) and callable(ctl.step)
        assert not hasattr(ctl, "reference")  # the one protocol: reset, then step
    assert isinstance(blind, BallAwareController) and isinstance(oracle, BallAwareController)
    assert not any(isinstance(ctl, BallAwareController) for ctl in fixed)
    assert [uses_ball_estimates(c) for c in (blind, oracle, *fixed)] == [False, True, False, False]
