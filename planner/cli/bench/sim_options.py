"""The option the sim benches (trials, reliability) share: how the robots see."""

from __future__ import annotations

import argparse

from planner.execution.backends import PERCEPTION


def add_perception(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--perception",
        default="images",
        choices=PERCEPTION,
        help="how the robots see: images (objects fitted to rendered depth images) or geometric "
        "(true poses through field-of-view and occlusion checks, with noise) (default images)",
    )
