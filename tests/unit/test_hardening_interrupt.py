"""Issue 20, finding 3: Ctrl-C during `pedcert solve` stops within a second and keeps the
history computed so far as a clearly partial result; outputs are written atomically."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import h5py
import pytest

from pedcert.deck import write_deck
from tests.unit.solve_decks import bar_on_plate


@pytest.mark.skipif(sys.platform == "win32", reason="POSIX signals")
def test_sigint_during_solve_stops_fast_and_writes_a_partial_result(tmp_path):
    # 2000 ms of a steel bar at a ~1e-3 ms step: millions of steps, far longer than the test waits.
    deck = write_deck(bar_on_plate(t_end=2000.0, dt_out=0.5), tmp_path / "bar.k")
    out = tmp_path / "out"
    env = {**os.environ, "OMP_NUM_THREADS": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-m", "pedcert.cli", "solve", str(deck), "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env,
    )  # fmt: skip
    time.sleep(4.0)  # imports, read, compile; then the kernel runs
    assert proc.poll() is None, proc.communicate()
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    try:
        stdout, stderr = proc.communicate(timeout=15)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("pedcert solve ignored SIGINT for 15 s")
    waited = time.monotonic() - t0
    assert proc.returncode == 130, stdout + stderr
    assert "Traceback" not in stderr
    assert "interrupted" in stdout + stderr and "partial" in stdout + stderr
    with h5py.File(out / "solve.h5") as f:
        assert f.attrs["status"] == "interrupted"
        assert f.attrs["partial"]
        assert 0.0 < f.attrs["end_time"] < 2000.0
        assert len(f["time"]) >= 2
    for name in ("nodout", "rcforc", "glstat", "matsum"):
        head = (out / name).read_text(encoding="latin-1").splitlines()[:3]
        assert any("PARTIAL" in line for line in head), (name, head)
    assert not [p.name for p in out.iterdir() if ".partial-" in p.name]
    assert waited < 10.0  # writing included; the kernel itself stops within one step


def test_interrupt_while_writing_leaves_no_file_and_marks_earlier_outputs_stale(tmp_path, monkeypatch):
    """A failure (or Ctrl-C) in the middle of writing the outputs leaves no half-written set: the
    files written so far are temporary and removed; an earlier run's files are renamed *.stale."""
    import pedcert.solve.outputs as outputs
    from pedcert.solve import solve_deck

    deck = write_deck(bar_on_plate(t_end=0.02, dt_out=0.005), tmp_path / "bar.k")
    out = tmp_path / "out"
    solve_deck(deck, out)
    assert (out / "glstat").exists()

    def boom(path, data):
        raise KeyboardInterrupt

    monkeypatch.setattr(outputs, "write_glstat", boom)
    with pytest.raises(KeyboardInterrupt):
        solve_deck(deck, out)
    names = sorted(p.name for p in out.iterdir() if p.name != "bar.k")
    assert names == ["glstat.stale", "matsum.stale", "nodout.stale", "rcforc.stale", "solve.h5.stale"]
