"""What the pan environment asks for: one ``Task`` per goal, looked up by name.

A task sets the serving up at reset and turns the change of the volumes over one control step
into a reward. ``register_task`` adds one; the environment knows no task by itself. Heating
through without burning needs the heat the model does not have yet: it is not offered rather
than faked.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Dict

import numpy as np

from ..simulation import Simulation


@dataclass(frozen=True)
class Shares:
    """Where the serving is, as shares of it (dimensionless, sum 1)."""

    pan: float
    air: float
    plate: float
    counter: float
    tool: float
    #: The egg's Lacey index over the pan's rice (NaN without egg): what the mix task rewards.
    egg_lacey: float = float("nan")

    @classmethod
    def of(cls, sim: Simulation) -> "Shares":
        v = sim.volumes
        return cls(
            v.pan_m3 / v.initial_m3,
            v.air_m3 / v.initial_m3,
            v.plate_m3 / v.initial_m3,
            v.counter_m3 / v.initial_m3,
            v.tool_m3 / v.initial_m3,
            sim.ingredient_lacey("egg"),
        )

    def as_array(self) -> np.ndarray:
        return np.array([self.pan, self.air, self.plate, self.counter, self.tool])


class Task:
    """A goal for ``PanEnv``. ``name`` is what ``PanEnv(task=...)`` takes."""

    name = ""
    #: Ingredients whose share per pan point the observation carries (``<name>_share``).
    observes = ()

    def setup(self, sim: Simulation, rng: np.random.Generator) -> None:
        """Puts the serving in its starting state (the simulation is freshly reset)."""
        # A heap just tipped in, of a seeded radius: each seed starts from its own serving.
        sim.heap_mound(float(rng.uniform(0.07, 0.12)))

    def reward(self, before: Shares, after: Shares, dt_s: float) -> float:
        raise NotImplementedError

    def terminated(self, shares: Shares) -> bool:
        return False

    def info(self, shares: Shares) -> dict:
        return {}


class Serve(Task):
    """Serve onto the plate (盛り付け): +1 for the whole serving landing on the plate, −1 for
    the whole serving on the counter; the episode ends once under 2 % is left to serve."""

    name = "serve"

    def reward(self, before: Shares, after: Shares, dt_s: float) -> float:
        return (after.plate - before.plate) - (after.counter - before.counter)

    def terminated(self, shares: Shares) -> bool:
        return shares.pan + shares.air + shares.tool < 0.02

    def info(self, shares: Shares) -> dict:
        return {"served_share": shares.plate, "lost_share": shares.counter}


class Toss(Task):
    """Toss without losing rice (煽り): a reward of the share of the serving in the air per
    second (rice in flight is what a toss is for), and −10 for the whole serving leaving the
    pan for good (plate or counter); the episode ends once 20 % is lost."""

    name = "toss"
    LOSS_WEIGHT = 10.0
    LOST_AT_MOST = 0.2

    def reward(self, before: Shares, after: Shares, dt_s: float) -> float:
        lost = (after.plate + after.counter) - (before.plate + before.counter)
        return after.air * dt_s - self.LOSS_WEIGHT * lost

    def terminated(self, shares: Shares) -> bool:
        return shares.plate + shares.counter > self.LOST_AT_MOST

    def info(self, shares: Shares) -> dict:
        return {"air_share": shares.air, "lost_share": shares.plate + shares.counter}


class Mix(Task):
    """Mix the egg in (炒める): 40 mL of egg is laid on the near half of the serving; the
    reward is the rise of its Lacey index over the pan's rice (0 segregated, 1 random; so an
    episode's rewards sum to how much it mixed), and −10 for the whole serving leaving the pan;
    the episode ends once 20 % is lost. The observation carries the egg's share per point."""

    name = "mix"
    observes = ("egg",)
    LOSS_WEIGHT = 10.0
    LOST_AT_MOST = 0.2
    EGG_M3 = 4e-5

    def setup(self, sim: Simulation, rng: np.random.Generator) -> None:
        super().setup(sim, rng)
        sim.lay_ingredient("egg", self.EGG_M3, (-0.05, 0.0), 0.05)

    def reward(self, before: Shares, after: Shares, dt_s: float) -> float:
        lost = (after.plate + after.counter) - (before.plate + before.counter)
        mixed = after.egg_lacey - before.egg_lacey
        return (mixed if np.isfinite(mixed) else 0.0) - self.LOSS_WEIGHT * lost

    def terminated(self, shares: Shares) -> bool:
        return shares.plate + shares.counter > self.LOST_AT_MOST

    def info(self, shares: Shares) -> dict:
        return {"lacey_egg": shares.egg_lacey, "lost_share": shares.plate + shares.counter}


TASKS: Dict[str, Callable[[], Task]] = {}


def register_task(name: str, factory: Callable[[], Task]) -> None:
    """Makes ``PanEnv(task=name)`` build its task with ``factory()``."""
    TASKS[name] = factory


def make_task(name: str) -> Task:
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r} (registered: {', '.join(sorted(TASKS))}; heat needs a model of heat not built yet)")
    return TASKS[name]()


register_task(Serve.name, Serve)
register_task(Toss.name, Toss)
register_task(Mix.name, Mix)
