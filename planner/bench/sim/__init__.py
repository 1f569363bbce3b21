"""Simulation benchmarks: seeded physics trials and reliability episodes with faults."""
