"""bench trials and bench reliability: the robots see through images unless told otherwise."""

from __future__ import annotations

import pytest

from planner.cli.app import build_parser


@pytest.mark.parametrize("bench", ["trials", "reliability"])
def test_image_perception_is_the_default(bench: str) -> None:
    assert build_parser().parse_args(["bench", bench]).perception == "images"


@pytest.mark.parametrize("bench", ["trials", "reliability"])
def test_geometric_perception_may_be_chosen(bench: str) -> None:
    args = build_parser().parse_args(["bench", bench, "--perception", "geometric"])
    assert args.perception == "geometric"


def test_an_unknown_perception_is_refused_with_the_choices(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        build_parser().parse_args(["bench", "trials", "--perception", "lidar"])
    assert exit_info.value.code == 2
    assert "images" in capsys.readouterr().err
