"""Gymnasium environments of the pan: ``chahan/Pan-v0`` (``PanEnv``); tasks in ``tasks``."""

from __future__ import annotations

#: One episode: 300 control steps at 30 Hz, 10 s of cooking.
MAX_EPISODE_STEPS = 300


def register() -> None:
    """Registers ``chahan/Pan-v0`` with Gymnasium (done by ``import chahan``; idempotent)."""
    import gymnasium

    if "chahan/Pan-v0" not in gymnasium.registry:
        gymnasium.register(id="chahan/Pan-v0", entry_point="chahan.envs.pan_env:PanEnv", max_episode_steps=MAX_EPISODE_STEPS)


def __getattr__(name):
    # PanEnv needs gymnasium: imported only when asked for.
    if name == "PanEnv":
        from .pan_env import PanEnv

        return PanEnv
    if name in ("Task", "TASKS", "register_task", "Shares"):
        from . import tasks

        return getattr(tasks, name)
    raise AttributeError(name)
