"""The mobile base: the navigation map, obstacles, route planning and driving."""
