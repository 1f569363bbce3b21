"""The world model: entities, poses and the World that holds them and answers queries."""
