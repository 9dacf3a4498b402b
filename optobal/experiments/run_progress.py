"""The progress line of one run on a terminal: simulated time and camera frames processed.

`RunProgress` is handed to the runner as its recorder: it only counts (ticks give the
simulated time, frames the frames processed) and passes every call on to the real
recorder, if any, so a run with or without it gives the same numbers. It draws with tqdm
on stderr when stderr is a terminal and is silent otherwise (logs, pipes, CI).
"""

from __future__ import annotations

import sys
from typing import Any, TextIO

from tqdm import tqdm

BAR_FORMAT = "  simulating {n:.2f}/{total:.2f} s |{bar:20}| {desc} [{elapsed}]"


class RunProgress:
    """A recorder that draws progress and forwards to `inner` (a RunRecorder or None)."""

    def __init__(
        self,
        duration_s: float,
        inner: Any = None,
        stream: TextIO | None = None,
        enabled: bool | None = None,
        frames: bool = True,
    ) -> None:
        self.inner = inner
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.frames = 0
        self.sim_time_s = 0.0
        self._show_frames = frames
        self._bar = tqdm(
            total=round(duration_s, 3),
            file=self.stream,
            disable=not self.enabled,
            bar_format=BAR_FORMAT,
            leave=False,
            mininterval=0.2,
            dynamic_ncols=True,
            desc=f"{self.frames} camera frames" if frames else "",
        )

    def _postfix(self) -> None:
        if self._show_frames:
            self._bar.set_description_str(f"{self.frames} camera frames", refresh=False)

    # ---- the recorder interface the runner calls --------------------------------
    def on_tick(self, state: Any, *args: Any) -> None:
        step = float(state.time_s) - self.sim_time_s
        self.sim_time_s = float(state.time_s)
        if step > 0:
            self._bar.update(step)
        if self.inner is not None:
            self.inner.on_tick(state, *args)

    def on_frame(self, frame: Any, result: Any) -> None:
        self.frames += 1
        self._postfix()
        if self.inner is not None:
            self.inner.on_frame(frame, result)

    def on_estimate(self, stamp_s: float, estimate: Any) -> None:
        if self.inner is not None:
            self.inner.on_estimate(stamp_s, estimate)

    def close(self) -> None:
        self._bar.close()
        if self.inner is not None:
            self.inner.close()
