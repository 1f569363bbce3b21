"""The goal language: clauses, parsing and name resolution, checks, limits and explanations."""
