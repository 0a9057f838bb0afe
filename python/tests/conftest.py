import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
RECORDINGS = REPO / "recordings"


@pytest.fixture(scope="session")
def chahan_cli() -> Path:
    """The CLI binary built from this checkout (`cargo build --release -p chahan-cli`)."""
    target = Path(os.environ.get("CARGO_TARGET_DIR", REPO / "target"))
    binary = target / "release" / "chahan"
    if shutil.which("cargo") is not None:
        subprocess.check_call(["cargo", "build", "--release", "-q", "-p", "chahan-cli", "--manifest-path", str(REPO / "Cargo.toml")])
    if not binary.exists():
        pytest.fail(f"{binary} is missing: cargo build --release -p chahan-cli")
    return binary
