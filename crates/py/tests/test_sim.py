"""formation.sim: recordings and runs as numpy arrays."""

import pytest

import formation
from formation import sim


def test_missing_recording_raises_file_not_found(tmp_path):
    with pytest.raises(FileNotFoundError, match=r"nope\.mcap"):
        sim.read_recording(tmp_path / "nope.mcap")


def test_a_file_that_is_not_mcap_raises_recording_error(tmp_path):
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"this is not an MCAP file")
    with pytest.raises(formation.RecordingError, match=r"bad\.mcap"):
        sim.read_recording(bad)
    assert issubclass(formation.RecordingError, ValueError)
