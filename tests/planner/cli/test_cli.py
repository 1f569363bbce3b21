"""The skillplan CLI: results, exit codes, and bad input that gets a message and exit 2."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from planner.cli.app import COMMANDS, build_parser, main

ROOT = Path(__file__).parents[3]
EXAMPLE = ROOT / "examples" / "get_box_of_rotor_caps.py"


def _run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_scenarios_lists_every_bundled_one(capsys):
    code, out, _ = _run(capsys, "scenarios")
    assert code == 0
    assert {line.split()[0] for line in out.splitlines()} >= {
        "rotor_press",
        "pr2_tabletop",
        "factory_small",
    }


def test_plan_json_has_the_documented_fields(capsys):
    code, out, _ = _run(capsys, "plan", "rotor_press", "--goal", "box1 on press table", "--json")
    data = json.loads(out)
    assert code == 0
    assert {"status", "planner", "time_s", "goal", "plan"} <= set(data)
    assert data["goal"] == ["on(box1, rotor_press_table)"]
    assert [s["skill"] for s in data["plan"]] == ["drive_to_station", "pick", "place"] * 2
    assert data["plan"][0]["args"]["station"] == "warehouse"


def test_task_runs_the_papers_script(capsys, tmp_path):
    code, out, _ = _run(
        capsys,
        "task",
        "rotor_press",
        f"{EXAMPLE}:get_box_of_rotor_caps",
        "--backend",
        "symbolic",
        "--json",
        "--run-dir",
        str(tmp_path / "run"),
    )
    data = json.loads(out)
    assert code == 0 and data["status"] == "succeeded"
    box = data["objects"]["box1"]
    assert box["on"] == "rotor_press_table"
    assert (box["x"], box["y"]) == pytest.approx((1.40, 0.25))
    assert (tmp_path / "run" / "trace.jsonl").read_text().count('"event": "step"') == 6


def test_run_writes_the_run_folder(capsys, tmp_path):
    run_dir = tmp_path / "run"
    code, out, _ = _run(
        capsys,
        "run",
        "rotor_press",
        "--goal",
        "box1 on press table",
        "--faults",
        "grasp_slip@2",
        "--backend",
        "symbolic",
        "--run-dir",
        str(run_dir),
        "--json",
    )
    assert code == 0 and json.loads(out)["replans"] == 1
    assert {p.name for p in run_dir.iterdir()} >= {
        "trace.jsonl",
        "world.sqlite",
        "run.json",
        "result.json",
    }
    lines = [json.loads(line) for line in (run_dir / "trace.jsonl").read_text().splitlines()]
    step = next(e for e in lines if e["event"] == "step")
    assert {"skill", "args", "preconditions", "postconditions", "outcome", "duration_s"} <= set(
        step
    )


def test_export_pddl_writes_domain_and_problem(capsys, tmp_path):
    code, _, _ = _run(
        capsys,
        "export-pddl",
        "rotor_press",
        "--goal",
        "box1 on press table",
        "--out",
        str(tmp_path),
    )
    assert code == 0
    assert "(:action pick" in (tmp_path / "domain.pddl").read_text()
    assert "(on box1 rotor_press_table)" in (tmp_path / "problem.pddl").read_text()


@pytest.mark.parametrize(
    ("goal", "expected"),
    [
        ("boxx on press table", ["no object or robot is called 'boxx'", "Did you mean", "box1"]),
        (
            "the box on the press table",
            ["ambiguous", "box1 (full rotor box)", "box2 (empty rotor box)"],
        ),
        ("make me a sandwich", ["cannot read", "box on"]),
        ("box1 on warehouse table and box1 on press table", ["contradictory goal", "box1"]),
        ("", ["empty goal"]),
        ("box " * 3000 + "on press table", ["characters long", "at most 2000"]),
        ("box box box on press table", ["'box' twice in a row"]),
    ],
)
def test_bad_goals_exit_2_with_a_message(capsys, goal, expected):
    code, out, err = _run(capsys, "plan", "rotor_press", "--goal", goal)
    assert code == 2 and out == ""
    assert "Traceback" not in err
    for text in expected:
        assert text in err


def test_unreachable_goal_exits_3(capsys):
    code, out, _ = _run(
        capsys, "plan", "factory_small", "--goal", "box1 on platform", "--robot", "pr2"
    )
    assert code == 3
    assert "unsolvable" in out


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["plan", "no_such_scenario", "--goal", "box"], "unknown scenario 'no_such_scenario'"),
        (["plan", "rotor_press", "--goal", "box", "--robot", "r2d2"], "--robot 'r2d2'"),
        (
            ["run", "rotor_press", "--goal", "box1 on press table", "--faults", "gravity@2"],
            "unknown fault 'gravity'",
        ),
        (["task", "rotor_press", "examples/nothing.py:f"], "does not exist"),
        (["task", "rotor_press", f"{EXAMPLE}:nope"], "has no function 'nope'"),
    ],
)
def test_bad_arguments_exit_2_with_a_message(capsys, argv, expected):
    code, _, err = _run(capsys, *argv)
    assert code == 2
    assert expected in err


def test_a_malformed_scenario_file_names_file_key_expected_and_found(capsys, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        (ROOT / "scenarios" / "bundled" / "rotor_press.toml")
        .read_text()
        .replace("height = 0.75", 'height = "tall"', 1)
    )
    before = bad.read_bytes()
    code, _, err = _run(capsys, "plan", str(bad), "--goal", "box1 on press table")
    assert code == 2
    assert (
        f"{bad}: surfaces[0].height: expected a number > 0" in err
        or f"{bad}: surfaces[0].height: expected a number, found 'tall'" in err
    )
    assert bad.read_bytes() == before


def test_every_command_has_help(capsys):
    for command in ("scenarios", "plan", "export-pddl", "run", "task", "bench"):
        with pytest.raises(SystemExit) as done:
            main([command, "--help"])
        assert done.value.code == 0
    assert "grasp_slip@2" in capsys.readouterr().out


def _listed(parser) -> dict[str, str]:
    """The commands of ``parser``'s list (its --help), each with its line."""
    (sub,) = [a for a in parser._actions if a.dest == "command"]
    return {c.dest: c.help for c in sub._choices_actions}


def test_the_list_of_commands_says_what_each_command_says_of_itself():
    """`skillplan --help` lists the commands from the registry without importing them; each
    line is the one the command's own module gives."""
    brief = _listed(build_parser([], brief=True))
    assert brief == {name: about for name, (_, about) in COMMANDS.items()}
    assert brief == _listed(build_parser([]))


def test_the_list_of_commands_loads_no_command():
    code = (
        "import sys; from planner.cli import main\n"
        "try:\n    main(['--help'])\nexcept SystemExit:\n    pass\n"
        "print([m for m in ('planner.execution.session', 'mujoco', 'unified_planning')"
        " if m in sys.modules])"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "plan a goal (no execution)" in done.stdout
    assert done.stdout.strip().splitlines()[-1] == "[]"


def test_output_cut_short_by_its_reader_is_not_an_error() -> None:
    """stdout is a pipe whose reader has gone (as after `| head`): exit 0, no error message."""
    code = (
        "import os, sys; r, w = os.pipe(); os.close(r); os.dup2(w, 1); "
        "from planner.cli import main; sys.exit(main(['scenarios']))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=False)
    assert done.returncode == 0 and done.stderr == ""
