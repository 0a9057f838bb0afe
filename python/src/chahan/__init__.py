"""Chahan 炒飯: real-time fried rice in a pan — the model over its C ABI, with NumPy views of
its buffers, recordings in and out, and a Gymnasium environment (``chahan.envs``).

    >>> import chahan
    >>> sim = chahan.Simulation()            # the thesis's pan, a 0.8 L serving
    >>> sim.step(1 / 120, (0.0, 0.15, 0.0), (0.0, 0.0, 0.0, 1.0))
    >>> sim.heights.shape                    # the pan's heightfield, m, one per lattice point
    (331,)
"""

from __future__ import annotations

from pathlib import Path
from typing import Union

from .recording import Recording, RecordingError
from .simulation import ChahanError, ClosedError, Simulation, Volumes

__version__ = "0.1.0"


def replay(recording: Union[Recording, str, Path], hz: float | None = None, **overrides) -> Simulation:
    """Replays a recording (a Recording or a path) in its scene, as ``chahan replay`` does,
    and returns the simulation at its end."""
    if not isinstance(recording, Recording):
        recording = Recording.load(recording)
    sim = Simulation.for_recording(recording, **overrides)
    sim.replay(recording, hz=hz)
    return sim


def _register_environments() -> None:
    # gymnasium is optional: the model works without it.
    try:
        import gymnasium  # noqa: F401
    except ImportError:
        return
    from .envs import register

    register()


_register_environments()

__all__ = ["Simulation", "Volumes", "Recording", "RecordingError", "ChahanError", "ClosedError", "replay"]
