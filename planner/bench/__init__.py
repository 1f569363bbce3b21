"""Benchmarks as libraries: planning suites and their harness, and simulation trials (the commands are in planner.cli.bench)."""
