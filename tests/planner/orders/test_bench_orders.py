"""`skillplan bench orders --json` on a tiny symbolic run: the keys it promises, and the truth
audited (nothing lost or duplicated)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from planner.bench.orders import arrivals
from planner.cli.app import main

KEYS = {
    "throughput_per_h",
    "batch_throughput_per_h",
    "latency_p95_s",
    "batch_latency_p95_s",
    "lost",
    "duplicated",
    "done",
    "orders",
}


def test_bench_orders_json_has_the_keys_and_loses_nothing(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    argv = ["bench", "orders", "--orders", "2", "--rate", "4", "--backend", "symbolic"]
    assert main([*argv, "--json", "--out", str(tmp_path / "out")]) == 0
    result = json.loads(capsys.readouterr().out)
    assert set(result) >= KEYS
    assert result["orders"] == 2 and result["done"] + result["refused"] + result["failed"] == 2
    assert result["lost"] == 0 and result["duplicated"] == 0
    assert result["batch"]["orders"] == 2


def test_arrivals_are_poisson_on_the_simulated_clock_and_cycle_the_objects() -> None:
    items = arrivals("factory_trio", 12, 3.0, seed=1)
    times = [a.at_s for a in items]
    assert times == sorted(times) and times[0] == 0.0
    assert arrivals("factory_trio", 12, 3.0, seed=1) == items  # seeded
    labels = [a.goal.split(" on ")[0] for a in items]
    assert len(set(labels[:6])) == 6 and labels[:6] == labels[6:]


def test_bench_orders_refuses_a_bad_rate(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["bench", "orders", "--rate", "0"]) != 0
    assert "--rate must be > 0" in capsys.readouterr().err
