"""How a scene's pictures are made: offscreen buffer, shadows, multisampling, render thread.

Two settings are kept side by side: :data:`BEFORE` (issue 13's starting point: one 3840x2160
buffer and an 8192 px shadow map for every renderer, whatever it draws, frames drawn between
physics steps) and :data:`LEAN` (the default: each renderer's buffer is the size it draws;
keyframes and pictures with shadows from a 2048 px map and 4 samples a pixel (keyframes drawn
in the sensors' OpenGL context at twice the size, averaged in 2 x 2 blocks); video frames
without shadows or multisampling (a twentieth of the CPU of a frame before: shadows were two
thirds of it), drawn by a render thread while the physics runs). ``skillplan bench render``
measures one against the other.

The environment variable ``SKILLPLAN_RENDER`` chooses them for a process: ``lean`` (default),
``before``, or ``off`` (no offscreen rendering: runs write no keyframes and ``--video`` is
refused; for machines without OpenGL and for memory baselines). None of this touches the
physics: only ``model.vis`` fields, read when a renderer is made.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Literal

from domain.errors import BadInputError

ENV = "SKILLPLAN_RENDER"
Mode = Literal["lean", "before", "off"]


@dataclass(frozen=True)
class Quality:
    """shadows: whether lights cast shadows; shadowsize: side of the shadow map [px];
    samples: multisampling of the offscreen buffer [samples per pixel, 0: none]."""

    shadows: bool
    shadowsize: int
    samples: int


@dataclass(frozen=True)
class RenderSettings:
    """name: as in ``SKILLPLAN_RENDER``; buffer: the model's offscreen buffer (width, height)
    [px]; fit_buffer: each renderer gets a buffer of its own image size instead (the model's
    ``offwidth``/``offheight`` are set while it is made, then restored); still: the quality of
    keyframes and ``skillplan render`` pictures; video: of video frames (ten per simulated
    second, so it is what a video run pays for); worker: video frames drawn and encoded by a
    render thread fed with the joint positions to draw (keyframes stay between skills);
    preset: the x264 preset the video is encoded with (``veryfast`` takes half the CPU of
    ``medium`` for files of the same size at 480x360); enabled: False draws nothing;
    shared: keyframes drawn in the scene's one OpenGL context, the sensors'
    (:mod:`robots.sim.sensing.depth_renderer`), supersampled for ``still.samples`` (that
    context's buffer is not multisampled), instead of in a context of their own."""

    name: Mode
    buffer: tuple[int, int]
    fit_buffer: bool
    still: Quality
    video: Quality
    worker: bool
    preset: str = "medium"
    enabled: bool = True
    shared: bool = False


_SHARP = Quality(shadows=True, shadowsize=8192, samples=4)
BEFORE = RenderSettings(
    name="before", buffer=(3840, 2160), fit_buffer=False, still=_SHARP, video=_SHARP, worker=False
)
LEAN = RenderSettings(
    name="lean",
    buffer=(640, 480),
    fit_buffer=True,
    still=Quality(shadows=True, shadowsize=2048, samples=4),
    video=Quality(shadows=False, shadowsize=1024, samples=0),
    worker=True,
    preset="veryfast",
    shared=True,
)
_NONE = Quality(shadows=False, shadowsize=1024, samples=0)
OFF = RenderSettings(
    name="off",
    buffer=(640, 480),
    fit_buffer=True,
    still=_NONE,
    video=_NONE,
    worker=False,
    enabled=False,
)
SETTINGS: dict[str, RenderSettings] = {s.name: s for s in (LEAN, BEFORE, OFF)}


def current() -> RenderSettings:
    """The settings chosen by ``SKILLPLAN_RENDER`` (default ``lean``)."""
    name = os.environ.get(ENV, "lean").strip().lower() or "lean"
    if name not in SETTINGS:
        raise BadInputError(
            f"{ENV}={name!r} is not a render setting; use one of {', '.join(SETTINGS)}"
        )
    return SETTINGS[name]


def check_video(settings: RenderSettings | None = None) -> None:
    """Refuse ``--video`` when the settings (default: the process's) draw nothing."""
    if not (settings or current()).enabled:
        raise BadInputError(
            f"--video needs offscreen rendering, which {ENV}=off turns off;"
            f" unset {ENV} or drop --video"
        )
