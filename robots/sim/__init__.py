"""MuJoCo simulation of the robots: scene, primitives (IK, planning, Cartesian motion, gripper, perception)."""
