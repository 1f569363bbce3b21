"""The world store: SQLite file, journal, and the human-readable JSON of a world."""
