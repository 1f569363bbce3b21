"""PDDL through unified-planning: domain and problem export, action costs, names, plans."""
