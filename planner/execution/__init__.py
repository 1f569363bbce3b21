"""Plan -> execution: the executor with monitoring and recovery, sessions, traces, run folders, resume."""
