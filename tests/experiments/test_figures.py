"""Smoke test of every figure function: the file is written, its size is sane, a figure
of several panels is >= 1200 px wide, and matplotlib warns about nothing."""

from __future__ import annotations

import warnings
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
from figure_rows import tiny_rows, tiny_store
from PIL import Image

from optobal.controllers.biped_force_distribution import figures as stand_figures
from optobal.controllers.quadruped_decoupling import figures as trot_figures
from optobal.controllers.quadruped_zmp3d.command import plot_run
from optobal.controllers.quadruped_zmp3d.experiment import run_experiment
from optobal.controllers.quadruped_zmp3d.scenario import TrotConfig
from optobal.experiments.compare import pair_runs, plot_comparison, write_comparison
from optobal.experiments.report import (
    max_survivable_drop_height,
    plot_drop_heights,
    plot_metric_boxes,
    plot_survival_vs_energy,
    varied_parameters,
    write_report,
)
from optobal.experiments.runner import run_impact
from optobal.experiments.scenario import Scenario
from optobal.viz.figures import plot_cop
from optobal.viz.report_plots import MIN_BOX_SAMPLES, SURVIVAL_CAPTION
from optobal.viz.style import DPI, controller_style, metric_label


@pytest.fixture(autouse=True)
def warnings_are_errors():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        yield


def _check_png(path: Path | None, min_width_px: int = 800) -> tuple[int, int]:
    assert path is not None and Path(path).is_file()
    size = Path(path).stat().st_size
    assert 10_000 < size < 2_000_000, f"{path}: {size} bytes"
    with Image.open(path) as img:
        assert img.format == "PNG"
        assert img.width >= min_width_px, f"{path}: {img.width} px wide"
        assert img.width <= 3000 and img.height <= 2500
        return img.size


def test_the_report_figures_are_written_from_a_tiny_store(tmp_path):
    tiny_store(tmp_path / "store")
    report = write_report(tmp_path / "store").read_text()
    pngs = sorted((tmp_path / "store" / "report").glob("*.png"))
    assert len(pngs) == 3
    for png in pngs:
        _check_png(png)
    assert "Wilson 95 %" in report  # the error bars are explained under the figure


def test_each_report_figure_function_on_its_own(tmp_path):
    rows = tiny_rows()
    _check_png(plot_survival_vs_energy(rows, tmp_path / "s.png", "survival"))
    _check_png(plot_metric_boxes(rows, "peak_cop_excursion", tmp_path / "b.png", "cop"))
    heights = max_survivable_drop_height(rows, varied_parameters(rows))
    _check_png(plot_drop_heights(heights, tmp_path / "h.png", "heights"))


def test_figures_without_data_are_not_drawn(tmp_path):
    assert plot_survival_vs_energy([], tmp_path / "s.png", "x") is None
    assert plot_metric_boxes([], "peak_cop_excursion", tmp_path / "b.png", "x") is None
    assert plot_drop_heights([], tmp_path / "h.png", "x") is None
    # only heights with too few runs: nothing decided, no axis drawn
    few = [r for r in tiny_rows() if r["scenario.drop_height_m"] == 0.21]
    assert plot_drop_heights(max_survivable_drop_height(few, []), tmp_path / "h.png", "x") is None
    assert not list(tmp_path.iterdir())


def test_the_comparison_figure_is_two_panels_at_least_1200_px_wide(tmp_path):
    tiny_store(tmp_path / "store")
    write_comparison(tmp_path / "store", "vision", "fixed-high", out=tmp_path / "cmp")
    _check_png(tmp_path / "cmp" / "compare.png", min_width_px=1200)
    cmp = pair_runs(tiny_rows(), "vision", "blind")
    _check_png(plot_comparison(cmp, "peak_com_displacement_m", tmp_path / "c.png"), 1200)


def test_cop_png_of_a_run(tmp_path):
    result = run_impact(Scenario.at_level("blind", "low", duration_s=1.5))
    _check_png(plot_cop(result, tmp_path / "cop.png"), min_width_px=1200)


def _fake_trot(n: int = 400) -> SimpleNamespace:
    t = np.linspace(0.0, 4.0, n)
    wave = np.sin(t)[:, None] * np.ones((1, 3))
    trace = {
        "time_s": t, "com_m": wave, "com_velocity_m_s": wave, "angles_rad": 0.1 * wave,
        "angular_velocity_rad_s": wave, "wrench_realised": np.hstack([wave, wave]),
        "intervening": t > 2.0, "tilt_rad": 0.05 * np.sin(t), "torque_n_m": np.hstack([wave] * 4),
    }
    return SimpleNamespace(trace=trace, config=SimpleNamespace(controller="decoupling-ric",
                                                               duration_s=4.0),
                           sim_time_s=4.0)


def test_the_trot_figures_are_readable_without_zooming(tmp_path):
    fake = _fake_trot()
    _check_png(trot_figures.plot_states(fake, tmp_path / "states.png"), 1200)
    _check_png(trot_figures.plot_forces(fake, tmp_path / "forces.png"), 1200)
    result = run_experiment(TrotConfig(terrain="step", n_steps=2))
    plot_run(result, tmp_path / "trot.png")
    _check_png(tmp_path / "trot.png", min_width_px=1200)


def test_the_stand_figure_is_readable_without_zooming(tmp_path):
    t = np.linspace(0.0, 3.0, 3000)
    wave = 0.01 * np.sin(t)[:, None] * np.ones((1, 3))
    result = SimpleNamespace(
        trace={"time_s": t, "com_error_m": wave, "angle_error_rad": wave,
               "zmp_measured_m": wave, "zmp_command_m": wave, "com_support_m": wave},
        config=SimpleNamespace(disturbed=True, onset_s=1.0),
        support_domain_m=np.array([[-0.05, 0.1], [-0.1, 0.1]]),
        outcome="survived",
    )
    _check_png(stand_figures.plot_stand(result, tmp_path / "stand.png", title="stand"), 1200)


def test_labels_carry_units_and_controllers_keep_distinct_markers():
    assert metric_label("peak_com_displacement_m") == "peak CoM displacement [m]"
    assert metric_label("time_to_fall_s") == "time to fall [s]"
    styles = [controller_style(c) for c in ("vision", "oracle", "blind", "fixed-high")]
    assert len({s["marker"] for s in styles}) == 4
    assert controller_style("blind") == controller_style("blind", ["vision", "blind"])
    assert DPI == 150 and MIN_BOX_SAMPLES == 5 and "Wilson 95 %" in SURVIVAL_CAPTION
