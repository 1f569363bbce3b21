"""A PR2 pick-and-place task for the pr2_tabletop scenario, in the paper's task API.

Run it:  skillplan task pr2_tabletop examples/pr2_tabletop_task.py:move_red_box
"""

from skills.task_api import drive_to_station, get_object_id, pick_up, place

TARGET = (0.40, 0.30)  # where the red box goes on table 2, in the table's frame [m]


def move_red_box() -> None:
    # Find the red box on the table in front of the robot
    box_id = get_object_id("red box", near="table 1 station")
    # Pick it up
    pick_up(box_id)
    # The PR2 may drive holding it (arm tucked): go to the second table
    drive_to_station("table 2 station")
    # Put it down at a given spot
    place("table 2", *TARGET)
