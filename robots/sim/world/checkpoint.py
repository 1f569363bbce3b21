"""Physics checkpoints: the truth of a simulated world, saved with each committed step.

A checkpoint (``.npz``) holds MuJoCo's full integration state (``mjSTATE_INTEGRATION``: time,
qpos, qvel, act, warm start, ctrl, mocap, equality flags) and every model parameter that a seed
draws or a primitive changes at run time: the geoms' friction, solref and solimp, and the
actuators' force ranges (the grip force). Restoring it into a scene built from the same world
layout gives the same physics state: an object taken out of the factory stays out, frictions are
those drawn at the start. Files are written atomically (temporary file, fsync, rename).
"""

from __future__ import annotations

import io
from pathlib import Path

import mujoco
import numpy as np

from domain.errors import StoreError
from domain.store.atomic_file import write_atomic

STATE = mujoco.mjtState.mjSTATE_INTEGRATION
MODEL_FIELDS = ("geom_friction", "geom_solref", "geom_solimp", "actuator_forcerange")


def save(model: mujoco.MjModel, data: mujoco.MjData, path: Path) -> None:
    """Write the physics state of ``data`` (and the run-time model parameters) to ``path``."""
    state = np.empty(mujoco.mj_stateSize(model, STATE))
    mujoco.mj_getState(model, data, state, STATE)
    arrays = {name: np.asarray(getattr(model, name)) for name in MODEL_FIELDS}
    buf = io.BytesIO()
    np.savez(buf, state=state, **arrays)  # type: ignore[arg-type]
    write_atomic(path, buf.getvalue())


def restore(model: mujoco.MjModel, data: mujoco.MjData, path: Path) -> None:
    """Put the checkpoint at ``path`` into ``model`` and ``data``; refuses (StoreError) a file
    that does not fit this model, and then changes nothing."""
    try:
        with np.load(path) as f:
            saved = {k: f[k] for k in ("state", *MODEL_FIELDS)}
    except (OSError, ValueError, KeyError) as e:
        raise StoreError(f"physics checkpoint {path} cannot be read ({e})") from e
    if saved["state"].shape != (mujoco.mj_stateSize(model, STATE),) or any(
        saved[k].shape != np.asarray(getattr(model, k)).shape for k in MODEL_FIELDS
    ):
        raise StoreError(
            f"physics checkpoint {path} does not fit this scene (another layout or robot set); "
            "the run cannot be resumed with its physics"
        )
    for k in MODEL_FIELDS:
        getattr(model, k)[:] = saved[k]
    mujoco.mj_setState(model, data, saved["state"], STATE)
    mujoco.mj_forward(model, data)
