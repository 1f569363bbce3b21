"""The arm and hand: IK (mink), motion planning (OMPL), collision checks, Cartesian motions, tracking, gripper."""
