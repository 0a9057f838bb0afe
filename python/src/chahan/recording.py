"""Recordings (JSON Lines, the format of README.md "Recordings"), read by the model's own
parser through the C ABI so Python, the CLI and the web app accept and refuse the same files.

``Recording.pose_at`` repeats the model's interpolation (``Recording::pose_at`` in
crates/chahan/src/recording.rs: linear position, normalised lerp of the orientation) operation
for operation in IEEE double arithmetic, so a replay from Python steps the model through the
same poses, bit for bit, as ``chahan replay``.
"""

from __future__ import annotations

import bisect
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Iterable, Optional, Sequence, Tuple

import numpy as np

from . import _abi
from ._abi import lib

Pose = Tuple[Tuple[float, float, float], Tuple[float, float, float, float]]

TOOL_NAMES = {1: "spatula", 2: "ladle"}
TOOL_CODES = {name: code for code, name in TOOL_NAMES.items()}

# The header's fixed fields, as crates/chahan/src/recording.rs writes and requires them.
_FORMAT = "chahan-recording"
_UNITS = {"time": "s", "position": "m", "orientation": "quaternion xyzw, pan-local to world"}
_FRAME = "world, y up, gravity -y"


class RecordingError(ValueError):
    """A recording the model's parser refused; ``line`` is the 1-based line it names (0 when
    the problem is not on one line)."""

    def __init__(self, message: str, line: int = 0, source: Optional[str] = None):
        self.line = line
        self.source = source
        super().__init__(f"{source}: {message}" if source else message)


def _nlerp(a: Sequence[float], b: Sequence[float], f: float) -> Tuple[float, float, float, float]:
    # Quat::nlerp: the shorter way round, then lerp, then Quat::normalized (divide by the norm).
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    if ax * bx + ay * by + az * bz + aw * bw < 0.0:
        bx, by, bz, bw = -bx, -by, -bz, -bw
    x = ax + (bx - ax) * f
    y = ay + (by - ay) * f
    z = az + (bz - az) * f
    w = aw + (bw - aw) * f
    n = math.sqrt(x * x + y * y + z * z + w * w)
    return (x / n, y / n, z / n, w / n)


def _lerp3(a: Sequence[float], b: Sequence[float], f: float) -> Tuple[float, float, float]:
    return (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f)


@dataclass
class Recording:
    """A parsed recording: ``samples`` is (count, 8) — t s, position m (x y z), orientation
    quaternion (x y z w) — or (count, 15) with the tool's world pose after it (version 2)."""

    samples: np.ndarray
    tool: Optional[str] = None
    description: str = ""
    scene: dict = field(default_factory=dict)

    # ---- reading ----

    @classmethod
    def parse(cls, text: str | bytes, source: Optional[str] = None) -> "Recording":
        """Parses JSON Lines text exactly as ``chahan replay`` does; raises RecordingError
        naming the line and the problem."""
        data = text.encode("utf-8") if isinstance(text, str) else bytes(text)
        if len(data) >= 2**32:
            raise RecordingError("recording is larger than 4 GiB", 0, source)
        handle = lib.chahan_recording_parse(data, len(data))
        try:
            if lib.chahan_recording_status(handle) != _abi.OK:
                message = _abi.text(lib.chahan_recording_error(handle), lib.chahan_recording_error_len(handle))
                raise RecordingError(message, lib.chahan_recording_error_line(handle), source)
            count = lib.chahan_recording_sample_count(handle)
            stride = lib.chahan_recording_sample_stride(handle)
            pointer = lib.chahan_recording_samples(handle)
            # Copied out: the handle is freed here, the recording outlives it.
            samples = np.ctypeslib.as_array(pointer, shape=(count * stride,)).reshape(count, stride).copy()
            tool = TOOL_NAMES.get(lib.chahan_recording_tool_kind(handle))
            description = _abi.text(lib.chahan_recording_description(handle), lib.chahan_recording_description_len(handle))
            scene_text = _abi.text(lib.chahan_recording_scene_json(handle), lib.chahan_recording_scene_json_len(handle))
        finally:
            lib.chahan_recording_free(handle)
        samples.setflags(write=False)
        return cls(samples, tool, description, json.loads(scene_text) if scene_text else {})

    @classmethod
    def load(cls, path: str | Path) -> "Recording":
        path = Path(path)
        return cls.parse(path.read_bytes(), source=str(path))

    # ---- the motion ----

    @property
    def times_s(self) -> np.ndarray:
        return self.samples[:, 0]

    @property
    def duration_s(self) -> float:
        """Time of the last sample, s (recordings start at t = 0)."""
        return float(self.samples[-1, 0]) if len(self.samples) else 0.0

    def _rows(self) -> list:
        # Python floats for the interpolation (exact copies of the doubles), cached per array.
        if getattr(self, "_rows_of", None) is not self.samples:
            self._rows_cache = self.samples.tolist()
            self._times_cache = [r[0] for r in self._rows_cache]
            self._rows_of = self.samples
        return self._rows_cache

    def _pose_at(self, t: float, offset: int) -> Pose:
        if isinstance(t, bool) or not isinstance(t, (int, float)) or math.isnan(t):
            raise ValueError(f"time {t!r} s is not a number")
        rows = self._rows()
        if not rows:
            return ((0.0, 0.15, 0.0), (0.0, 0.0, 0.0, 1.0))  # PanPose::default
        t = float(t)
        # The model's partition_point(|s| s.time_s <= t): the first sample after t.
        i = bisect.bisect_right(self._times_cache, t)

        def pick(r: list) -> Pose:
            return (tuple(r[offset : offset + 3]), tuple(r[offset + 3 : offset + 7]))

        if i == 0:
            return pick(rows[0])
        if i == len(rows):
            return pick(rows[-1])
        a, b = rows[i - 1], rows[i]
        if t == a[0]:
            return pick(a)
        f = (t - a[0]) / (b[0] - a[0])
        return (
            _lerp3(a[offset : offset + 3], b[offset : offset + 3], f),
            _nlerp(a[offset + 3 : offset + 7], b[offset + 3 : offset + 7], f),
        )

    def pose_at(self, t: float) -> Pose:
        """The pan's world pose at time t s: (position m, quaternion xyzw), held at the first
        and last samples outside their span."""
        return self._pose_at(t, 1)

    def tool_pose_at(self, t: float) -> Optional[Pose]:
        """The tool's world pose at time t s, or None for a recording without a tool."""
        if self.tool is None:
            return None
        return self._pose_at(t, 8)

    # ---- writing ----

    @classmethod
    def from_samples(cls, samples: Iterable[Sequence[float]], tool: Optional[str] = None, description: str = "", scene: Optional[dict] = None) -> "Recording":
        """A recording from rows of (t, px, py, pz, qx, qy, qz, qw[, the tool's 7]), checked by
        the model's parser (a RecordingError names the first bad line)."""
        if tool is not None and tool not in TOOL_CODES:
            raise ValueError(f"unknown tool {tool!r} (spatula or ladle)")
        rows = np.asarray(list(samples), dtype=np.float64)
        stride = RECORDING_STRIDE_TOOL if tool else RECORDING_STRIDE
        if rows.ndim != 2 or rows.shape[1] != stride:
            raise ValueError(f"samples must be rows of {stride} numbers, got shape {rows.shape}")
        draft = cls(rows, tool, description, dict(scene or {}))
        return cls.parse(draft.to_jsonl())

    def to_jsonl(self) -> str:
        """The recording as JSON Lines, numbers in Python's shortest round-trip form (the model
        reads them back to the same bits)."""
        header: dict[str, Any] = {"format": _FORMAT, "version": 2 if self.tool else 1, "units": _UNITS, "frame": _FRAME}
        if self.description:
            header["description"] = self.description
        if self.scene:
            header["scene"] = self.scene
        if self.tool:
            header["tool"] = self.tool
        if not np.isfinite(self.samples).all():
            bad = int(np.argwhere(~np.isfinite(self.samples))[0][0])
            raise ValueError(f"sample {bad} (line {bad + 2}) has a number that is not finite")
        lines = [json.dumps(header, separators=(",", ":"), ensure_ascii=False, allow_nan=False)]
        for row in self.samples.tolist():
            line = {"t": row[0], "p": row[1:4], "q": row[4:8]}
            if self.tool:
                line["tp"] = row[8:11]
                line["tq"] = row[11:15]
            lines.append(json.dumps(line, separators=(",", ":"), allow_nan=False))
        return "\n".join(lines) + "\n"

    def save(self, path: str | Path) -> None:
        Path(path).write_text(self.to_jsonl(), encoding="utf-8")


RECORDING_STRIDE = _abi.RECORDING_STRIDE
RECORDING_STRIDE_TOOL = _abi.RECORDING_STRIDE_TOOL
