"""`formation recover` on recordings cut at many byte offsets, read back with the reference
Python `mcap` reader: every recovered file is finished and indexed, holds no more messages
than the original, and more the later the cut."""

from __future__ import annotations

import os
import shutil
import subprocess
from pathlib import Path

import pytest
from mcap.reader import make_reader

CRATE_DIR = Path(__file__).resolve().parents[2]


def formation(*args: str) -> subprocess.CompletedProcess[str]:
    """The command-line simulator (`FORMATION_CLI`, or built by cargo)."""
    cli = os.environ.get("FORMATION_CLI")
    if cli:
        command = [cli]
    else:
        cargo = os.environ.get("CARGO") or shutil.which("cargo")
        assert cargo, "cargo is needed to build the formation command"
        command = [cargo, "run", "--quiet", "-p", "formation-sim", "--bin", "formation", "--"]
    return subprocess.run(
        [*command, *args], cwd=CRATE_DIR, capture_output=True, text=True, check=False
    )


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The 13-agent tree of Fig. 3.11, 12 s (some fifteen chunks of 1 MiB)."""
    out = tmp_path_factory.mktemp("recover") / "run.mcap"
    done = formation("run", "tree13", "--record", str(out))
    assert done.returncode == 0, done.stderr
    return out


def read_all(path: Path) -> tuple[int, int, int]:
    """(messages streamed, messages in the statistics, chunk indexes) of a finished file."""
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None, f"{path} has no summary"
        assert summary.statistics is not None
        streamed = sum(1 for _ in reader.iter_messages())
        return streamed, summary.statistics.message_count, len(summary.chunk_indexes)


def test_cut_recordings_recover_into_indexed_files_monotonically(
    recording: Path, tmp_path: Path
) -> None:
    original, indexed, chunks = read_all(recording)
    assert original == indexed and chunks > 5
    data = recording.read_bytes()
    size = len(data)
    last = 0
    for i in range(1, 25):
        at = i * size // 24
        cut = tmp_path / f"cut_{i}.mcap"
        cut.write_bytes(data[:at])
        out = tmp_path / f"out_{i}.mcap"
        done = formation("recover", str(cut), "-o", str(out))
        assert done.returncode == 0, done.stderr
        streamed, indexed, _ = read_all(out)
        assert streamed == indexed, at
        assert streamed <= original, at
        assert streamed >= last, at
        last = streamed
        if at == size:
            assert streamed == original
            assert "complete" in done.stdout
        elif at > size // 4:
            assert 0 < streamed < original, at


def test_messages_recovered_are_the_original_ones(recording: Path, tmp_path: Path) -> None:
    data = recording.read_bytes()
    cut = tmp_path / "half.mcap"
    cut.write_bytes(data[: len(data) // 2])
    out = tmp_path / "half.recovered.mcap"
    done = formation("recover", str(cut))
    assert done.returncode == 0, done.stderr
    with recording.open("rb") as f:
        original = [
            (c.topic, m.log_time, m.data) for _, c, m in make_reader(f).iter_messages(log_time_order=False)
        ]
    with out.open("rb") as f:
        recovered = [
            (c.topic, m.log_time, m.data) for _, c, m in make_reader(f).iter_messages(log_time_order=False)
        ]
    assert recovered == original[: len(recovered)]
    assert 0 < len(recovered) < len(original)
