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
    """The synthetic run of the recording tests, written by the test
    `write_sample_recording`: 3 rigid bodies, 100 samples every 0.05 s, 2 events."""
    cargo = os.environ.get("CARGO") or shutil.which("cargo")
    assert cargo, "cargo is needed to write the sample recording"
    out = tmp_path_factory.mktemp("mcap") / "sample.mcap"
    subprocess.run(
        [
            cargo,
            "test",
            "--quiet",
            "-p",
            "formation-sim",
            "--test",
            "record_roundtrip",
            "--",
            "--ignored",
            "--exact",
            "write_sample_recording",
        ],
        cwd=CRATE_DIR,
        env={**os.environ, "FORMATION_SAMPLE_MCAP": str(out)},
        check=True,
        stdout=subprocess.DEVNULL,
    )
    assert out.exists(), "the recording was not written"
    return out
