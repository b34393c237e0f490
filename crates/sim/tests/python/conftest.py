"""Fixtures for the recording tests: a recording written by the Rust recorder."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest

CRATE_DIR = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def sample_mcap(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Runs the `write_sample_mcap` example: 3 agents, 100 samples every 0.05 s, 2 events."""
    cargo = os.environ.get("CARGO") or shutil.which("cargo")
    assert cargo, "cargo is needed to write the sample recording"
    out = tmp_path_factory.mktemp("mcap") / "sample.mcap"
    subprocess.run(
        [cargo, "run", "--quiet", "-p", "formation-sim", "--example", "write_sample_mcap", "--", str(out)],
        cwd=CRATE_DIR,
        check=True,
    )
    return out
