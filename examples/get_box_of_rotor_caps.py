from skills.task_api import drive_to_station, get_object_id, pick_up, place


def get_box_of_rotor_caps():
    # Drive to rotor cap press
    drive_to_station('warehouse')
    # Get ID of a box of rotors near the robot
    box_id = get_object_id('full rotor box', near='warehouse')
    # Pick up a box of rotors
    pick_up(box_id)
    # Place on robot platform at a specific position
    place('platform', 0.30, 0.55)
    # Drive to the rotor assembly station
    drive_to_station('rotor press station')
    # Pick up the box from the platform
    pick_up(box_id)
    # Place the box on the table next to the press
    place('rotor press table', 1.40, 0.25)
    return
