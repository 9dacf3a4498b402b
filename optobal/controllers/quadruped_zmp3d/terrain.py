"""Known terrains of paper 002 as height functions z(x, y) [m], world frame, z up.

- ``flat``: z = 0.
- ``eq35``: the x-z profile of eq. 35 extruded along y (paper Fig. 6(a)).
- ``rough``: rough in both x and y (our stand-in for Fig. 6(b), whose formula the paper
  does not give): a seeded sum of sinusoids, flat where the robot starts.
- ``step``: flat, then a step up (the flat-then-step comparison of Fig. 10; edge and
  height are not given in the paper: ours are 0.5 m and 0.1 m).

The planner queries these functions exactly; the MuJoCo height field samples them on
a grid (``Terrain.grid``), so the two agree at the grid nodes and differ between nodes
by the piecewise-linear interpolation error.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

ArrayLike = float | np.ndarray


def eq35_height(x: ArrayLike) -> np.ndarray:
    """Terrain height of eq. 35 [m] at x [m] (vectorised).

    z = 0 for x <= 0.4; z = 0.9 s^0.7 + 0.1 s + 0.15 s^0.5 cos(20 s^0.5) with
    s = x - 0.4 for 0.4 <= x <= 3; z = 2.17 for x >= 3. The middle branch reaches
    2.1789 m at x = 3, so the profile has a 9 mm drop there as printed; we keep the
    paper's constant 2.17.
    """
    x = np.asarray(x, dtype=float)
    s = np.clip(x - 0.4, 0.0, 2.6)
    middle = 0.9 * s**0.7 + 0.1 * s + 0.15 * np.sqrt(s) * np.cos(20.0 * np.sqrt(s))
    return np.where(x <= 0.4, 0.0, np.where(x >= 3.0, 2.17, middle))


@dataclass(frozen=True)
class Terrain:
    """A terrain: a name, a height function and the area its height field covers.

    x_range_m, y_range_m: the height-field extent [m]; grid_step_m: node spacing [m].
    """

    name: str
    x_range_m: tuple[float, float] = (-1.5, 5.5)
    y_range_m: tuple[float, float] = (-1.5, 1.5)
    grid_step_m: float = 0.01

    def __post_init__(self) -> None:
        for fname in ("x_range_m", "y_range_m"):
            lo, hi = getattr(self, fname)
            if not (math.isfinite(lo) and math.isfinite(hi) and hi > lo):
                raise ValueError(f"{fname} must be (lo, hi) with lo < hi, got {(lo, hi)}")
        if not (math.isfinite(self.grid_step_m) and 0.0 < self.grid_step_m <= 0.1):
            raise ValueError(f"grid_step_m must lie in (0, 0.1] m, got {self.grid_step_m}")

    def height(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        """Terrain height [m] at (x, y) [m]; broadcasts."""
        raise NotImplementedError

    def gradient(self, x: ArrayLike, y: ArrayLike, dx_m: float = 1e-4) -> np.ndarray:
        """(dz/dx, dz/dy) by central differences, shape (..., 2)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        gx = (self.height(x + dx_m, y) - self.height(x - dx_m, y)) / (2 * dx_m)
        gy = (self.height(x, y + dx_m) - self.height(x, y - dx_m)) / (2 * dx_m)
        return np.stack(np.broadcast_arrays(gx, gy), axis=-1)

    def grid(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Node coordinates and heights: xs (ncol,), ys (nrow,), z (nrow, ncol) [m].

        Row r is y = ys[r], column c is x = xs[c] (MuJoCo's height-field layout).
        """
        (x0, x1), (y0, y1) = self.x_range_m, self.y_range_m
        ncol = int(round((x1 - x0) / self.grid_step_m)) + 1
        nrow = int(round((y1 - y0) / self.grid_step_m)) + 1
        xs = np.linspace(x0, x1, ncol)
        ys = np.linspace(y0, y1, nrow)
        z = self.height(xs[None, :], ys[:, None])
        return xs, ys, np.broadcast_to(z, (nrow, ncol)).copy()


@dataclass(frozen=True)
class FlatTerrain(Terrain):
    name: str = "flat"

    def height(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        return np.zeros(np.broadcast(np.asarray(x), np.asarray(y)).shape)


@dataclass(frozen=True)
class Eq35Terrain(Terrain):
    """Eq. 35 extruded along y, its heights times height_scale (1: the paper's)."""

    name: str = "eq35"
    height_scale: float = 1.0
    # Extruded along y: a coarser y spacing loses nothing, but MuJoCo's grid is
    # uniform per axis only, so the same spacing is kept for simplicity.

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (math.isfinite(self.height_scale) and 0.0 < self.height_scale <= 1.0):
            raise ValueError(f"height_scale must lie in (0, 1], got {self.height_scale}")

    def height(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        x, _ = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return self.height_scale * eq35_height(x)


@dataclass(frozen=True)
class StepTerrain(Terrain):
    """Flat up to edge_x_m, then step_height_m higher (Fig. 10). The height field
    renders the edge as a ramp one grid cell wide."""

    name: str = "step"
    edge_x_m: float = 0.5
    step_height_m: float = 0.1

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (math.isfinite(self.step_height_m) and 0.0 <= self.step_height_m <= 0.3):
            raise ValueError(f"step_height_m must lie in [0, 0.3] m, got {self.step_height_m}")

    def height(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        x, _ = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        return np.where(x > self.edge_x_m, self.step_height_m, 0.0)


@dataclass(frozen=True)
class RoughTerrain(Terrain):
    """Rough in x and y: z = w(x) amplitude_m sum_k a_k sin(kx_k x + ky_k y + phi_k).

    n_waves sinusoids with wavelengths drawn uniformly in wavelength_range_m and random
    directions and phases from ``numpy.random.default_rng(seed)``; the a_k are
    normalised so that sum |a_k| = 1, bounding |z| by amplitude_m. w(x) is a smoothstep
    from 0 at flat_until_x_m to 1 at flat_until_x_m + 0.5 m, so the robot starts on
    flat ground.
    """

    name: str = "rough"
    seed: int = 0
    amplitude_m: float = 0.05
    n_waves: int = 12
    wavelength_range_m: tuple[float, float] = (0.6, 2.0)
    flat_until_x_m: float = 0.6
    _waves: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        super().__post_init__()
        if not (math.isfinite(self.amplitude_m) and 0.0 <= self.amplitude_m <= 0.3):
            raise ValueError(f"amplitude_m must lie in [0, 0.3] m, got {self.amplitude_m}")
        if not (isinstance(self.n_waves, int) and self.n_waves >= 1):
            raise ValueError(f"n_waves must be an integer >= 1, got {self.n_waves!r}")
        lo, hi = self.wavelength_range_m
        if not (0.0 < lo <= hi):
            raise ValueError(f"wavelength_range_m must be (lo, hi), 0 < lo <= hi, got {(lo, hi)}")
        rng = np.random.default_rng(self.seed)
        wavelength = rng.uniform(lo, hi, self.n_waves)
        direction = rng.uniform(0.0, 2.0 * np.pi, self.n_waves)
        phase = rng.uniform(0.0, 2.0 * np.pi, self.n_waves)
        weight = rng.uniform(0.5, 1.0, self.n_waves)
        weight /= weight.sum()
        k = 2.0 * np.pi / wavelength
        waves = np.stack([k * np.cos(direction), k * np.sin(direction), phase, weight], axis=1)
        object.__setattr__(self, "_waves", waves)  # (n_waves, 4): kx, ky, phi, a

    def height(self, x: ArrayLike, y: ArrayLike) -> np.ndarray:
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        z = np.zeros(x.shape)
        for kx, ky, phi, a in self._waves:
            z += a * np.sin(kx * x + ky * y + phi)
        s = np.clip((x - self.flat_until_x_m) / 0.5, 0.0, 1.0)
        window = s * s * (3.0 - 2.0 * s)
        return self.amplitude_m * window * z


TERRAINS: dict[str, type[Terrain]] = {
    "flat": FlatTerrain,
    "eq35": Eq35Terrain,
    "rough": RoughTerrain,
    "step": StepTerrain,
}


def make_terrain(name: str, **kwargs: object) -> Terrain:
    """The terrain called ``name`` (one of ``TERRAINS``), with optional parameters.

    Raises ValueError for an unknown name, listing the valid names.
    """
    try:
        cls = TERRAINS[name]
    except KeyError:
        raise ValueError(
            f"unknown terrain {name!r}; valid names: {', '.join(sorted(TERRAINS))}"
        ) from None
    return cls(**kwargs)  # type: ignore[arg-type]
