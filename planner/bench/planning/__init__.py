"""Planning benchmarks: IPC-style suites, planners under limits, validation, reports, Downward Lab."""
