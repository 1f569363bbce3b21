"""The MuJoCo world: MJCF of robots and scene, the scene builder, handles into the model."""
