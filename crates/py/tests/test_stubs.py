"""The hand-written stubs of the extension module match what it exports."""

import subprocess
import sys

import pytest


def test_stubtest_finds_no_mismatch():
    pytest.importorskip("mypy")
    result = subprocess.run(
        [sys.executable, "-m", "mypy.stubtest", "formation._formation"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr


def test_package_type_checks_strictly():
    pytest.importorskip("mypy")
    from pathlib import Path

    package = Path(__file__).resolve().parents[1] / "python" / "formation"
    result = subprocess.run(
        [sys.executable, "-m", "mypy", "--strict", "--no-incremental", str(package)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert result.returncode == 0, result.stdout + result.stderr
