"""The world and its symbols: entities, poses, the world model, predicates, goals, PDDL export.

Knows nothing of MuJoCo or of robots.
"""
