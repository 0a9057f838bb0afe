"""``PanEnv``: a Gymnasium environment of the pan (registered as ``chahan/Pan-v0``).

The agent moves the pan by rates, as a hand does: each action holds for one control step
(1/control_hz s) of several model steps (1/sim_hz s each); the velocities ramp linearly from
the last action's to this one's over the control step, so the pan's acceleration stays finite
(a velocity that jumps within one model step would throw the rice by itself).
"""

from __future__ import annotations

import math
from typing import Any, Optional

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from ..simulation import ClosedError, Simulation
from .tasks import Shares, make_task

#: Largest tilt rate of the pan about each horizontal axis, rad/s (a quick flick of the wrist).
MAX_TILT_RATE_RAD_S = 3.0
#: Largest vertical speed (lift), m/s, and along world x (the toss's push and pull), m/s.
MAX_LIFT_SPEED_M_S = 1.0
MAX_TOSS_SPEED_M_S = 1.5
#: Tilt kept within ±this about each axis, rad (137°: past the 120° that tips a serving out).
MAX_TILT_RAD = 2.4
#: The box the pan's floor centre stays in, world m: from the stove (x = 0) to over the plate
#: (x = 0.25), 8 … 45 cm above the counter; z stays 0.
PAN_X_RANGE_M = (-0.10, 0.35)
PAN_Y_RANGE_M = (0.08, 0.45)
START_POSITION_M = (0.0, 0.15, 0.0)

#: The tool's largest speed, m/s, and pitch rate (turning its face), rad/s.
MAX_TOOL_SPEED_M_S = 0.5
MAX_TOOL_PITCH_RATE_RAD_S = 3.0
#: The tool's pitch stays within ±this, rad (turned right over, as a ladle serves).
MAX_TOOL_PITCH_RAD = math.pi
TOOL_X_RANGE_M = (-0.25, 0.45)
TOOL_Y_RANGE_M = (0.05, 0.45)
TOOL_Z_RANGE_M = (-0.20, 0.20)
#: The tool starts over the pan's -x side, its face turned towards +x (upright, pushing).
TOOL_START_POSITION_M = (-0.08, 0.20, 0.0)
TOOL_START_PITCH_RAD = -math.pi / 2


class ActionError(ValueError):
    """An action the environment refuses (shape, dtype, NaN, bounds); nothing was stepped."""


def pan_orientation(tilt_x_rad: float, tilt_z_rad: float) -> tuple:
    """The pan's orientation (quaternion x y z w) tilted by ``tilt_x_rad`` with its +x side
    down (towards the plate) and by ``tilt_z_rad`` with its +z side down: R_x(tilt_z) R_z(−tilt_x)."""
    sx, cx = math.sin(0.5 * tilt_z_rad), math.cos(0.5 * tilt_z_rad)
    sz, cz = math.sin(-0.5 * tilt_x_rad), math.cos(-0.5 * tilt_x_rad)
    return (sx * cz, -sx * sz, cx * sz, cx * cz)


def _about_z(angle_rad: float) -> tuple:
    return (0.0, 0.0, math.sin(0.5 * angle_rad), math.cos(0.5 * angle_rad))


class PanEnv(gym.Env):
    """The pan of fried rice as a Gymnasium environment.

    Actions (all in [−1, 1], float32): the pan's tilt rate towards the plate (+x side down)
    and about the other axis (+z side down), up to 3 rad/s; its lift (vertical speed, up to
    1 m/s); its toss (speed along world x, towards the plate positive, up to 1.5 m/s). With a
    ``tool`` ('spatula' or 'ladle') four more: the tool's speed along x, y, z (up to 0.5 m/s)
    and its pitch rate (up to 3 rad/s).

    Observations (a Dict, float32): ``heights`` the pan's heightfield, m, one per lattice
    point (``PanEnv.lattice_xz`` gives where); ``volumes`` the shares of the serving in the
    pan, the air, on the plate, the counter and the tool; ``pan`` its x and y (m; z stays 0),
    tilts towards +x and +z (rad), their rates (rad/s), lift and toss speeds (m/s); with a tool, ``tool`` its position (m) and
    pitch (rad). Ingredient and heat maps join when the model has those fields.

    ``task``: 'serve' (onto the plate) or 'toss' (without losing rice); see ``chahan.envs.tasks``.
    Same seed, same actions: the same trajectory, bit for bit.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        task: str = "serve",
        tool: Optional[str] = None,
        lattice: str = "ring:10",
        model: str = "thesis",
        volume_m3: float = 0.0008,
        control_hz: float = 30.0,
        sim_hz: float = 120.0,
        render_mode: Optional[str] = None,
    ):
        if render_mode is not None:
            raise ValueError(f"PanEnv draws nothing (render_mode {render_mode!r}); read the observation's heights")
        if tool not in (None, "spatula", "ladle"):
            raise ValueError(f"unknown tool {tool!r} (None, spatula, ladle)")
        substeps = sim_hz / control_hz
        if not (math.isfinite(substeps) and substeps >= 1 and substeps == round(substeps)):
            raise ValueError(f"sim_hz ({sim_hz}) must be a whole multiple of control_hz ({control_hz})")
        self.task = make_task(task)
        self.tool = tool
        self.render_mode = None
        self._substeps = int(round(substeps))
        self._dt_s = 1.0 / sim_hz
        self._control_dt_s = 1.0 / control_hz
        self._sim = Simulation(lattice=lattice, model=model, volume_m3=volume_m3)
        n = self._sim.lattice_len("pan")
        controls = 4 + (4 if tool else 0)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(controls,), dtype=np.float32)
        # No point can hold more than the whole serving: its volume over one cell's area.
        cell_area_m2 = self._sim.volumes.pan_m3 / float(self._sim.heights.sum())
        rates = [MAX_TILT_RATE_RAD_S, MAX_TILT_RATE_RAD_S, MAX_LIFT_SPEED_M_S, MAX_TOSS_SPEED_M_S]
        pan_low = [PAN_X_RANGE_M[0], PAN_Y_RANGE_M[0], -MAX_TILT_RAD, -MAX_TILT_RAD] + [-r for r in rates]
        pan_high = [PAN_X_RANGE_M[1], PAN_Y_RANGE_M[1], MAX_TILT_RAD, MAX_TILT_RAD] + rates
        observation = {
            "heights": spaces.Box(0.0, float(np.float32(1.01 * volume_m3 / cell_area_m2)), shape=(n,), dtype=np.float32),
            "volumes": spaces.Box(0.0, 1.0, shape=(5,), dtype=np.float32),
            "pan": spaces.Box(np.array(pan_low, np.float32), np.array(pan_high, np.float32), dtype=np.float32),
        }
        for name in self.task.observes:
            observation[f"{name}_share"] = spaces.Box(0.0, 1.0, shape=(n,), dtype=np.float32)
        if tool:
            low = [TOOL_X_RANGE_M[0], TOOL_Y_RANGE_M[0], TOOL_Z_RANGE_M[0], -MAX_TOOL_PITCH_RAD]
            high = [TOOL_X_RANGE_M[1], TOOL_Y_RANGE_M[1], TOOL_Z_RANGE_M[1], MAX_TOOL_PITCH_RAD]
            observation["tool"] = spaces.Box(np.array(low, np.float32), np.array(high, np.float32), dtype=np.float32)
        self.observation_space = spaces.Dict(observation)
        self._reset_state()

    # ---- Gymnasium API ----

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        super().reset(seed=seed)
        sim = self._open_sim()
        sim.reset(int(self.np_random.integers(0, 2**32)))
        self.task.setup(sim, self.np_random)
        self._reset_state()
        sim.teleport(self._position, pan_orientation(*self._tilt))
        if self.tool:
            sim.set_tool(self.tool, self._tool_position, _about_z(self._tool_pitch))
        shares = Shares.of(sim)
        return self._observation(shares), self._info(shares)

    def step(self, action):
        sim = self._open_sim()
        a = self._checked_action(action)
        pan_target = np.array([a[0] * MAX_TILT_RATE_RAD_S, a[1] * MAX_TILT_RATE_RAD_S, a[2] * MAX_LIFT_SPEED_M_S, a[3] * MAX_TOSS_SPEED_M_S])
        tool_target = np.array([a[4] * MAX_TOOL_SPEED_M_S, a[5] * MAX_TOOL_SPEED_M_S, a[6] * MAX_TOOL_SPEED_M_S, a[7] * MAX_TOOL_PITCH_RATE_RAD_S]) if self.tool else None
        pan_start, tool_start = self._pan_rates.copy(), self._tool_rates.copy()
        before = Shares.of(sim)
        for k in range(1, self._substeps + 1):
            f = k / self._substeps
            self._pan_rates = pan_start + (pan_target - pan_start) * f
            self._move_pan()
            if tool_target is not None:
                self._tool_rates = tool_start + (tool_target - tool_start) * f
                self._move_tool()
                sim.set_tool_pose(self._tool_position, _about_z(self._tool_pitch))
            sim.step(self._dt_s, self._position, pan_orientation(*self._tilt))
        after = Shares.of(sim)
        reward = float(self.task.reward(before, after, self._control_dt_s))
        return self._observation(after), reward, bool(self.task.terminated(after)), False, self._info(after)

    def close(self):
        if getattr(self, "_sim", None) is not None:
            self._sim.close()
        super().close()

    # ---- for callers that want more than the observation ----

    @property
    def simulation(self) -> Simulation:
        """The model behind the environment (its views: heights, particles, …)."""
        return self._open_sim()

    @property
    def lattice_xz(self) -> np.ndarray:
        """Where each of ``heights``' points is on the pan floor, (n, 2) x z pan-local m."""
        return self._open_sim().lattice_xz("pan").copy()

    # ---- inside ----

    def _open_sim(self) -> Simulation:
        if self._sim.closed:
            raise ClosedError("this chahan PanEnv is closed")
        return self._sim

    def _reset_state(self) -> None:
        self._position = list(START_POSITION_M)
        self._tilt = [0.0, 0.0]
        # tilt rate x, tilt rate z (rad/s), lift speed, toss speed (m/s)
        self._pan_rates = np.zeros(4)
        self._tool_position = list(TOOL_START_POSITION_M)
        self._tool_pitch = TOOL_START_PITCH_RAD
        # speed x, y, z (m/s), pitch rate (rad/s)
        self._tool_rates = np.zeros(4)

    def _move_pan(self) -> None:
        r, dt = self._pan_rates, self._dt_s
        # A limit stops the motion along its axis, as the hand would be stopped.
        for axis in range(2):
            tilt = self._tilt[axis] + r[axis] * dt
            if abs(tilt) > MAX_TILT_RAD:
                tilt, r[axis] = math.copysign(MAX_TILT_RAD, tilt), 0.0
            self._tilt[axis] = tilt
        for index, rate, (low, high) in ((1, 2, PAN_Y_RANGE_M), (0, 3, PAN_X_RANGE_M)):
            value = self._position[index] + r[rate] * dt
            if not low <= value <= high:
                value, r[rate] = min(max(value, low), high), 0.0
            self._position[index] = value

    def _move_tool(self) -> None:
        r, dt = self._tool_rates, self._dt_s
        for axis, (low, high) in enumerate((TOOL_X_RANGE_M, TOOL_Y_RANGE_M, TOOL_Z_RANGE_M)):
            value = self._tool_position[axis] + r[axis] * dt
            if not low <= value <= high:
                value, r[axis] = min(max(value, low), high), 0.0
            self._tool_position[axis] = value
        pitch = self._tool_pitch + r[3] * dt
        if abs(pitch) > MAX_TOOL_PITCH_RAD:
            pitch, r[3] = math.copysign(MAX_TOOL_PITCH_RAD, pitch), 0.0
        self._tool_pitch = pitch

    def _checked_action(self, action) -> np.ndarray:
        try:
            a = np.asarray(action)
        except Exception as e:  # an object NumPy cannot read
            raise ActionError(f"action must be an array of {self.action_space.shape[0]} numbers: {e}") from None
        if a.dtype.kind not in "fiu":
            raise ActionError(f"action must be real numbers (a float array), got dtype {a.dtype}")
        if a.shape != self.action_space.shape:
            raise ActionError(f"action must have shape {self.action_space.shape}, got {a.shape}")
        a = a.astype(np.float64)
        if not np.isfinite(a).all():
            bad = int(np.argwhere(~np.isfinite(a))[0][0])
            raise ActionError(f"action[{bad}] is {a[bad]}: actions must be finite")
        outside = np.flatnonzero(np.abs(a) > 1.0)
        if outside.size:
            i = int(outside[0])
            raise ActionError(f"action[{i}] = {a[i]} is outside the action space's bounds [-1, 1]")
        return a

    def _observation(self, shares: Shares) -> dict:
        sim = self._sim
        r = self._pan_rates
        obs = {
            "heights": np.asarray(sim.heights, dtype=np.float32),
            "volumes": np.clip(shares.as_array(), 0.0, 1.0).astype(np.float32),
            "pan": np.array([self._position[0], self._position[1], *self._tilt, r[0], r[1], r[2], r[3]], dtype=np.float32),
        }
        for name in self.task.observes:
            field = sim.ingredient_field(name)
            share = sim.field_values(field) if field is not None else np.zeros(len(sim.heights))
            obs[f"{name}_share"] = np.clip(share, 0.0, 1.0).astype(np.float32)
        if self.tool:
            obs["tool"] = np.array([*self._tool_position, self._tool_pitch], dtype=np.float32)
        return obs

    def _info(self, shares: Shares) -> dict[str, Any]:
        return {"time_s": self._sim.time_s, **self.task.info(shares)}
