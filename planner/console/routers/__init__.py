"""One router per resource: scenarios, plans (goal resolution, plan, PDDL), runs."""
