"""Everything physical: MJCF models, robot profiles, the MuJoCo scene builder, primitives.

Importing this package does not import mujoco: profiles are plain data.
"""
