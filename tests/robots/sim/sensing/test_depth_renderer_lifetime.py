"""A scene's depth renderer lives as long as the scene, and freeing a scene never deadlocks."""

from __future__ import annotations

import gc
import threading
from concurrent.futures import thread as futures_thread

import mujoco

from robots.sim.sensing.depth_renderer import close_freed, depth_renderer

MODEL = mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>")


class Scene:  # what the registry keys on: any object that can be weakly referenced
    pass


def test_one_renderer_per_scene_closed_after_the_scene_is_freed() -> None:
    a, b = Scene(), Scene()
    ra = depth_renderer(a, MODEL)
    assert depth_renderer(a, MODEL) is ra and depth_renderer(b, MODEL) is not ra
    del a
    gc.collect()
    close_freed()
    assert ra._thread._shutdown  # its thread stopped


def test_a_scene_freed_while_a_thread_pool_is_being_used_does_not_deadlock() -> None:
    """The garbage collector may free a scene inside ThreadPoolExecutor.submit (any pool's),
    which holds the module's shutdown lock: the scene's finalizer must not take it again."""
    scene = Scene()
    renderer = depth_renderer(scene, MODEL)
    done = threading.Event()

    def free_while_locked() -> None:
        nonlocal scene
        with futures_thread._global_shutdown_lock:  # as submit holds it
            del scene
            gc.collect()  # runs the scene's finalizer here, with the lock held
        done.set()

    worker = threading.Thread(target=free_while_locked, daemon=True)
    worker.start()
    assert done.wait(30), "freeing a scene deadlocked on the thread pools' shutdown lock"
    close_freed()
    assert renderer._thread._shutdown
