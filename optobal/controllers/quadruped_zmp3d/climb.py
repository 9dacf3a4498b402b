"""Footholds chosen by search for a climb (paper 002 on eq. 35).

The paper's footholds over eq. 35 were "specified by an expert user with precise
consideration of the terrains equation and physical specification of the robot"; it
gives no rule. Ours, in the expert's place:

1. Start from the regular trot pattern (``plan_trot_footholds``: every foot advances by
   gait.stride_m per swing), which sets the pace of the climb.
2. Plan the whole trot on the current footholds (ZMP reference, CoG, swing paths, body
   attitude: ``plan_trot`` without its check) and measure, swing by swing, how far inside
   its leg's workspace the landing foot stays from lift-off to its next lift-off
   (``TrotPlan.workspace_margin_m``: the hip-foot distance between the knee's full fold
   and the longest reach).
3. Where a swing keeps less than WORKSPACE_MARGIN_M, move its landing x, leg by leg and
   swing by swing in time order, to the nearest x (SEARCH_STEP_M grid, up to SEARCH_M
   either way, never behind its lift-off) whose swing path clears the terrain
   (``plan_swing``) and keeps the margin, with the body of the last plan; then plan again
   (the CoG follows the footholds) until every swing keeps the margin.

Footholds may sit anywhere on the profile, risers included: the paper assumes
sufficient friction. No foothold is moved sideways (the terrain is flat along y).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

import numpy as np

from .footholds import FootstepPlan, plan_trot_footholds
from .params import GaitParams, RobotGeometry
from .swing import SwingPath, plan_swing
from .terrain import Terrain
from .trot import TrotPlan, plan_trot

#: Least distance [m] every planned foot keeps from the edges of its workspace (the
#: knee's full fold at 0.45 m, the 0.95 m reach): the servos track a few cm behind the
#: plan (docs/controllers/quadruped_zmp3d.md), and the planner samples every
#: MARGIN_SAMPLE_S, between which a 0.2 m/s foot moves 4 mm.
WORKSPACE_MARGIN_M = 0.03
#: How far a landing may move from the regular pattern's, and the grid [m].
SEARCH_M = 0.3
SEARCH_STEP_M = 0.01
#: Sample time of the margin along each swing and stance [s].
MARGIN_SAMPLE_S = 0.02
#: Re-plans before giving up.
MAX_PASSES = 10


def _swing(plan: TrotPlan, k: int, leg: int, start: np.ndarray, end: np.ndarray) -> SwingPath:
    g = plan.gait
    t0 = plan.timeline.step_start_s(k)
    return plan_swing(start, end, t0, t0 + g.step_time_s, plan.terrain, g.swing_height_m,
                      g.min_clearance_m, 0.0, g.vertical_landing, g.swing_profile)  # fmt: skip


def _landing_window_s(plan: TrotPlan, k: int) -> np.ndarray:
    """Times from the start of step k (a leg's swing) to its next lift-off (step k + 2)
    or the end of the plan."""
    tl = plan.timeline
    end = tl.step_start_s(k + 2) if k + 2 <= plan.footsteps.n_steps else tl.duration_s
    return np.arange(tl.step_start_s(k), end, MARGIN_SAMPLE_S)


def _leg_margin(plan: TrotPlan, leg: int, times: np.ndarray) -> float:
    return float(min(plan.workspace_margin_m(float(t))[leg] for t in times))


def _with_landing(plan: TrotPlan, k: int, leg: int, x_m: float) -> TrotPlan:
    """``plan`` with leg's step-k landing at x_m (height from the terrain) and its swing
    re-planned; CoG kept (the caller re-plans it). Raises ValueError if no swing clears."""
    f = np.array(plan.footsteps.footholds)
    y = f[k, leg, 1]
    stay = k + 1 if k + 1 <= plan.footsteps.n_steps else k
    f[k : stay + 1, leg] = (x_m, y, float(plan.terrain.height(x_m, y)))
    swings = [dict(s) for s in plan.swings]
    swings[k - 1][leg] = _swing(plan, k, leg, f[k - 1, leg], f[k, leg])
    footsteps = FootstepPlan(f, plan.footsteps.swing_pairs)
    return dataclasses.replace(plan, footsteps=footsteps, swings=tuple(swings))


def _repair(plan: TrotPlan) -> tuple[TrotPlan, int]:
    """Move every landing that keeps less than WORKSPACE_MARGIN_M (see module docstring);
    returns the plan (stale CoG) and how many landings moved."""
    offsets = np.arange(1, int(round(SEARCH_M / SEARCH_STEP_M)) + 1) * SEARCH_STEP_M
    offsets = np.concatenate([[0.0], np.ravel(np.column_stack([offsets, -offsets]))])
    moved = 0
    for k, pair in enumerate(plan.footsteps.swing_pairs, start=1):
        times = _landing_window_s(plan, k)
        for leg in pair:
            f = plan.footsteps.footholds
            x_now = float(f[k, leg, 0])
            best: tuple[float, TrotPlan] | None = None
            for off in offsets:
                x = x_now + off
                if x < f[k - 1, leg, 0] - 1e-9:
                    continue
                try:
                    trial = _with_landing(plan, k, leg, x)
                except ValueError:  # no swing path clears the terrain
                    continue
                margin = _leg_margin(trial, leg, times)
                if best is None or margin > best[0]:
                    best = (margin, trial)
                if margin >= WORKSPACE_MARGIN_M:
                    break
            if best is not None:
                moved += int(best[1].footsteps.footholds[k, leg, 0] != x_now)
                plan = best[1]
    return plan, moved


def swing_margins_m(plan: TrotPlan) -> np.ndarray:
    """(n_steps, 2): the least workspace margin [m] of each swinging leg of each step
    from its lift-off to its next lift-off (MARGIN_SAMPLE_S apart)."""
    out = np.zeros((plan.footsteps.n_steps, 2))
    for k, pair in enumerate(plan.footsteps.swing_pairs, start=1):
        times = _landing_window_s(plan, k)
        out[k - 1] = [_leg_margin(plan, leg, times) for leg in pair]
    return out


def plan_climb_footholds(
    terrain: Terrain,
    geometry: RobotGeometry,
    gait: GaitParams,
    start_x_m: float = 0.0,
    progress: Callable[[str], None] | None = None,
) -> FootstepPlan:
    """Footholds of a straight trot along +x over ``terrain`` by the search of the module
    docstring; the body starts at (start_x_m, 0) with each foot under its hip.

    Raises ValueError if MAX_PASSES re-plans leave a swing with less than
    WORKSPACE_MARGIN_M.
    """
    plain = dataclasses.replace(gait, edge_margin_m=0.0)
    footsteps = plan_trot_footholds(terrain, geometry, plain, start_xy_m=(start_x_m, 0.0))
    worst = -np.inf
    for i in range(MAX_PASSES):
        plan = plan_trot(terrain, geometry, gait, footsteps, check_every_s=0.0)
        worst = float(swing_margins_m(plan).min())
        if progress is not None:
            progress(f"climb footholds: pass {i + 1}, least workspace margin {worst:.3f} m")
        if worst >= WORKSPACE_MARGIN_M:
            return footsteps
        repaired, moved = _repair(plan)
        footsteps = repaired.footsteps
        if moved == 0:
            break
    raise ValueError(
        f"no foothold search within {SEARCH_M} m keeps every foot {WORKSPACE_MARGIN_M} m "
        f"inside its workspace: least margin {worst:.3f} m after {i + 1} passes"
    )
