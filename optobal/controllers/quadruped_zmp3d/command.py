"""``run_experiment trot --robot quadruped_zmp3d``: arguments and the command.

Registered inside the shared ``trot`` subcommand (quadruped_decoupling/command.py calls
``add_arguments`` and dispatches here for this robot). Writes result.json and
trot.png (base path, height over terrain, tumbling moments) to --out.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from optobal.viz.style import legend_outside, multi_panel_size, plt, save

from .experiment import CONTROLLERS, REDUCTIONS, ROBOT, TERRAIN_NAMES, TrotConfig, TrotResult
from .moments import multibody_moments, point_mass_moments


def add_arguments(p: argparse.ArgumentParser) -> None:
    """The options only this robot reads (ignored by the others)."""
    g = p.add_argument_group(f"--robot {ROBOT} (paper 002)")
    g.add_argument("--terrain", choices=list(TERRAIN_NAMES), default="step")
    g.add_argument("--method", choices=list(CONTROLLERS), default="zmp3d")
    g.add_argument("--steps", type=int, default=16, help="trot steps (default 16)")
    g.add_argument("--reduction", choices=list(REDUCTIONS), default="none",
                   help="Table 2 tumbling-moment reduction")  # fmt: skip
    g.add_argument("--body-feedback", type=float, default=0.0, metavar="GAIN",
                   help="beyond the paper: body-position feedback gain in [0, 1]")  # fmt: skip


def cmd_trot(args: argparse.Namespace) -> int:
    from optobal.runs.output import prepare_out_dir, write_json_atomic

    disturbance = "none" if args.disturbance == "none" else args.disturbance
    config = TrotConfig(
        terrain=args.terrain,
        method=args.method,
        n_steps=args.steps,
        reduction=args.reduction,
        body_feedback_gain=args.body_feedback,
        disturbance=disturbance,
        disturbance_magnitude=args.magnitude,
        disturbance_time_s=args.disturbance_time if args.disturbance != "none" else 3.0,
        seed=args.seed,
    )
    out = (
        args.out or Path("runs") / f"trot-{ROBOT}-{config.terrain}-{config.method}-{config.hash()}"
    )
    out = prepare_out_dir(Path(out), args.force)
    from .experiment import run_experiment

    result = run_experiment(config)
    plot_run(result, out / "trot.png")
    summary = result.summary()
    summary["files"] = {"trot": "trot.png"}
    write_json_atomic(out / "result.json", summary)
    m = result.metrics
    print(
        f"{ROBOT} {config.method} on {config.terrain}: {result.outcome} [{result.reason}] | "
        f"travelled {m.get('travelled_x_m', float('nan')):.3f} of "
        f"{m.get('planned_x_m', float('nan')):.3f} m, point-mass |M| max "
        f"{max(m['pm_m13_max_abs_nm'], m['pm_m24_max_abs_nm']):.3f} N m, multibody "
        f"{max(m['mb_m13_max_abs_nm'], m['mb_m24_max_abs_nm']):.3f} N m | wall "
        f"{result.wall_time_s:.1f} s for {result.sim_time_s:.1f} s simulated -> {out}"
    )
    return 0


def plot_run(result: TrotResult, path: Path) -> None:
    """Base x-z path with the terrain, and the planned multibody M13 / M24 (Fig. 12)."""
    run, plan = result.run, result.plan
    fig, ax = plt.subplots(3, 1, figsize=multi_panel_size(9.0, 7.5), layout="constrained")
    xs = np.linspace(run.base_pos_m[:, 0].min() - 0.5, run.base_pos_m[:, 0].max() + 0.5, 400)
    ax[0].plot(xs, plan.terrain.height(xs, np.zeros_like(xs)), "k-", label="terrain")
    ax[0].plot(run.planned_base_pos_m[:, 0], run.planned_base_pos_m[:, 2], "b--", label="planned")
    ax[0].plot(run.base_pos_m[:, 0], run.base_pos_m[:, 2], "r-", label="simulated")
    ax[0].set(xlabel="x [m]", ylabel="base height z [m]", title=result.outcome)
    legend_outside(ax[0])
    mb, pm = multibody_moments(plan), point_mass_moments(plan)
    for a, key in ((ax[1], "m13_nm"), (ax[2], "m24_nm")):
        a.plot(mb.t_s, getattr(mb, key), label="multibody (planned)")
        a.plot(pm.t_s, getattr(pm, key), label="point mass")
        a.set(xlabel="t [s]", ylabel=key.replace("_nm", "").upper() + " tumbling moment [N m]")
        legend_outside(a)
    save(fig, path)
