"""Trot footholds of paper 002 (Fig. 3): the regular plan over a terrain, kept off
edges and steep ground (ours), checked against the legs' reach.

Legs are indexed 0..3 = paper legs 1..4 (LF, LH, RH, RF); trot diagonals are
(0, 2) (paper 1-3) and (1, 3) (paper 2-4). World frame, z up, robot faces +x.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .params import DIAGONAL_13, DIAGONAL_24, DIAGONALS, GaitParams, RobotGeometry
from .terrain import Terrain

# A foothold is "on an edge" when the terrain within edge_margin_m deviates from the
# plane through the foothold (its local gradient) by more than this [m]: a third of the
# 2 cm foot radius, so the sphere rests on one planar patch.
EDGE_TOLERANCE_M = 0.007
# Footholds on an edge are moved along x by up to this much, in 1 cm steps [m].
EDGE_SEARCH_M = 0.12
EDGE_SEARCH_STEP_M = 0.01


@dataclass(frozen=True)
class FootstepPlan:
    """Footholds of a trot: contact points [m] before and after every step.

    footholds: (n_steps + 1, 4, 3); footholds[0] is the initial stance, footholds[k]
    the stance after step k. swing_pairs[k - 1] is the diagonal swinging in step k;
    the other two feet must not move in that step.
    """

    footholds: np.ndarray
    swing_pairs: tuple[tuple[int, int], ...]

    def __post_init__(self) -> None:
        f = np.asarray(self.footholds, dtype=float)
        if f.ndim != 3 or f.shape[1:] != (4, 3) or f.shape[0] < 2:
            raise ValueError(f"footholds must have shape (n_steps + 1, 4, 3), got {f.shape}")
        if not np.all(np.isfinite(f)):
            raise ValueError("footholds must be finite")
        if len(self.swing_pairs) != f.shape[0] - 1:
            raise ValueError(
                f"swing_pairs needs one pair per step ({f.shape[0] - 1}), "
                f"got {len(self.swing_pairs)}"
            )
        for k, pair in enumerate(self.swing_pairs):
            if tuple(pair) not in DIAGONALS:
                raise ValueError(
                    f"swing_pairs[{k}] must be a trot diagonal {DIAGONALS}, got {pair}"
                )
            stance = stance_pair(pair)
            if not np.allclose(f[k + 1, list(stance)], f[k, list(stance)]):
                raise ValueError(f"stance feet {stance} move during step {k + 1}")
        f.setflags(write=False)
        object.__setattr__(self, "footholds", f)

    @property
    def n_steps(self) -> int:
        return len(self.swing_pairs)


def stance_pair(swing: tuple[int, int]) -> tuple[int, int]:
    """The supporting diagonal while ``swing`` swings."""
    return DIAGONAL_24 if tuple(swing) == DIAGONAL_13 else DIAGONAL_13


def max_step_length_m(geometry: RobotGeometry, gait: GaitParams) -> float:
    """Longest horizontal foot displacement in one swing [m].

    A foot must be reachable from its hip both at lift-off and at touch-down; with the
    hip about cog_height_m above the ground, the horizontal reach on either side of the
    hip is sqrt(L^2 - h^2), L = ``geometry.reach_max_m``.
    """
    reach = geometry.reach_max_m
    h = gait.cog_height_m - geometry.foot_radius_m
    if h >= reach:
        raise ValueError(
            f"cog_height_m={gait.cog_height_m} leaves no reach for a {reach:.3f} m leg"
        )
    return 2.0 * float(np.sqrt(reach * reach - h * h))


def validate_footstep_plan(plan: FootstepPlan, geometry: RobotGeometry, gait: GaitParams) -> None:
    """Raise ValueError if a swing is longer than the leg can reach."""
    limit = max_step_length_m(geometry, gait)
    for k, pair in enumerate(plan.swing_pairs):
        for leg in pair:
            d = plan.footholds[k + 1, leg, :2] - plan.footholds[k, leg, :2]
            length = float(np.hypot(*d))
            if length > limit:
                raise ValueError(
                    f"infeasible footstep plan: step {k + 1} moves leg {leg + 1} by "
                    f"{length:.3f} m, longer than the leg reach allows ({limit:.3f} m)"
                )


def foothold_on_edge(terrain: Terrain, x_m: float, y_m: float, margin_m: float) -> bool:
    """Whether the terrain within margin_m of (x_m, y_m) leaves the tangent plane at the
    foothold by more than EDGE_TOLERANCE_M (a step edge, a kink or a sharp ripple)."""
    if margin_m <= 0.0:
        return False
    r = np.linspace(0.0, margin_m, 7)[1:]
    ang = np.linspace(0.0, 2.0 * np.pi, 12, endpoint=False)
    dx = (r[:, None] * np.cos(ang)[None, :]).ravel()
    dy = (r[:, None] * np.sin(ang)[None, :]).ravel()
    z0 = float(terrain.height(x_m, y_m))
    # The plane's slope from a coarse central difference (a finer one at a kink would
    # see one side only).
    g = terrain.gradient(x_m, y_m, dx_m=0.5 * margin_m)
    plane = z0 + g[0] * dx + g[1] * dy
    dev = np.abs(terrain.height(x_m + dx, y_m + dy) - plane)
    return bool(dev.max() > EDGE_TOLERANCE_M)


def foothold_too_steep(
    terrain: Terrain, x_m: float, y_m: float, margin_m: float, max_slope_rad: float
) -> bool:
    """Whether the terrain slope anywhere within margin_m of (x_m, y_m) (9 points along
    x and along y) exceeds max_slope_rad (ours: the generalisation of the edge margin to
    eq. 35's cosine ripples, whose flanks reach 60-86 degrees)."""
    if max_slope_rad >= 0.5 * np.pi:
        return False
    r = np.linspace(-margin_m, margin_m, 9)
    xs = np.concatenate([x_m + r, np.full_like(r, x_m)])
    ys = np.concatenate([np.full_like(r, y_m), y_m + r])
    g = terrain.gradient(xs, ys)
    return bool(np.max(np.hypot(g[:, 0], g[:, 1])) > np.tan(max_slope_rad))


def keep_off_edges(
    footholds: np.ndarray,
    terrain: Terrain,
    margin_m: float,
    moved_legs: np.ndarray,
    max_slope_rad: float = 0.5 * np.pi,
    search_m: float = EDGE_SEARCH_M,
) -> np.ndarray:
    """Footholds (n + 1, 4, 3) with every foothold of a swinging leg that lies on an edge
    (``foothold_on_edge``) or on ground steeper than max_slope_rad within margin_m
    (``foothold_too_steep``) moved along x to the nearest position off it, trying
    +-1 cm, +-2 cm, ... up to search_m, nearer-to-the-hip-start first (backward
    first), never behind the leg's previous foothold. moved_legs (n, 4) bool: which
    legs land in each step; stance feet keep their footholds. Heights are re-read from
    the terrain. Raises ValueError if no position within the search range qualifies.
    """
    f = np.array(footholds, dtype=float)
    n = f.shape[0] - 1
    offsets = [0.0]
    for k in range(1, int(round(search_m / EDGE_SEARCH_STEP_M)) + 1):
        offsets += [-k * EDGE_SEARCH_STEP_M, k * EDGE_SEARCH_STEP_M]
    for k in range(1, n + 1):
        for leg in range(4):
            if not moved_legs[k - 1, leg]:
                f[k, leg] = f[k - 1, leg]
                continue
            x, y = f[k, leg, 0], f[k, leg, 1]
            for off in offsets:
                xo = x + off
                if xo < f[k - 1, leg, 0] - 1e-9:
                    continue
                if not foothold_on_edge(terrain, xo, y, margin_m) and not foothold_too_steep(
                    terrain, xo, y, margin_m, max_slope_rad
                ):
                    f[k, leg, 0] = xo
                    break
            else:
                raise ValueError(
                    f"infeasible footstep plan: no foothold within {search_m} m of "
                    f"x = {x:.3f} m for leg {leg + 1} in step {k} is {margin_m} m off an edge "
                    f"and no steeper than {np.degrees(max_slope_rad):.0f} degrees"
                )
            f[k, leg, 2] = float(terrain.height(f[k, leg, 0], y))
    return f


def plan_trot_footholds(
    terrain: Terrain,
    geometry: RobotGeometry,
    gait: GaitParams,
    start_xy_m: tuple[float, float] = (0.0, 0.0),
) -> FootstepPlan:
    """Footholds of a straight trot along +x over ``terrain``.

    The body starts centred at start_xy_m with each foot under its hip. Each step
    advances the nominal body position by d = stride_m / 2: the first step moves
    diagonal (1, 3) (paper legs 2-4) by d, the middle steps move a diagonal by
    stride_m, and the last step moves the trailing diagonal by d so that the robot ends
    square. Foothold heights come from the terrain (the paper's "expert" footstep
    choice is replaced by this regular pattern). Raises ValueError if a step is longer
    than the leg reach (``validate_footstep_plan``). With gait.edge_margin_m > 0 the
    landing footholds are moved off edges and off ground steeper than
    gait.max_foothold_slope_deg (``keep_off_edges``; ours, not the paper's).
    """
    hips = geometry.hip_offsets_m()
    d = 0.5 * gait.stride_m
    n = gait.n_steps
    f = np.zeros((n + 1, 4, 3))
    f[0, :, 0] = start_xy_m[0] + hips[:, 0]
    f[0, :, 1] = start_xy_m[1] + hips[:, 1]
    pairs: list[tuple[int, int]] = []
    for k in range(1, n + 1):
        swing = DIAGONAL_24 if k % 2 == 1 else DIAGONAL_13
        pairs.append(swing)
        f[k] = f[k - 1]
        advance = k * d if k < n else (n - 1) * d
        for leg in swing:
            f[k, leg, 0] = start_xy_m[0] + hips[leg, 0] + advance
    f[..., 2] = terrain.height(f[..., 0], f[..., 1])
    if gait.edge_margin_m > 0.0:
        moved = np.zeros((n, 4), dtype=bool)
        for k, pair in enumerate(pairs):
            moved[k, list(pair)] = True
        f = keep_off_edges(
            f,
            terrain,
            gait.edge_margin_m,
            moved,
            np.radians(gait.max_foothold_slope_deg),
            gait.foothold_search_m,
        )
    plan = FootstepPlan(f, tuple(pairs))
    validate_footstep_plan(plan, geometry, gait)
    return plan
