"""Signals and pipes: Ctrl-C (SIGINT) and SIGTERM in the middle of writing an output file
leave the old file as it was and no temporary file, with one line and the conventional
status; a closed stdout ends the command quietly. Each runs the real command in a child
process (the signal must arrive from outside)."""

import signal
import subprocess
import sys

import pytest

# The child runs the CLI with os.fsync slowed down: the temporary file then exists, holding
# the new content, until the signal arrives (fsync is the last step before the rename).
# The child starts with Python's own Ctrl-C handler, as from a shell: a child inherits an
# ignored SIGINT, and an earlier test's dask cluster start may have had it ignored here.
CHILD = """
import os, signal, sys, time
signal.signal(signal.SIGINT, signal.default_int_handler)
def slow_fsync(fd):
    print("writing", flush=True)
    time.sleep(60)
os.fsync = slow_fsync
from hoistcable.analysis.cli.commands import main
sys.exit(main(sys.argv[1:]))
"""
OLD = '{"old": "content"}\n'


@pytest.mark.parametrize(
    ("signum", "status", "word"),
    [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")],
)
def test_signal_during_write_keeps_the_old_file(tmp_path, signum, status, word):
    out = tmp_path / "profile.json"
    out.write_text(OLD)
    child = subprocess.Popen(
        [sys.executable, "-c", CHILD, "profile", "-o", str(out), "--force"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert child.stdout.readline().strip() == "writing"
        temporary = list(tmp_path.glob(".profile.json.*.tmp"))
        assert len(temporary) == 1 and temporary[0].stat().st_size > 0  # mid-write
        child.send_signal(signum)
        _, err = child.communicate(timeout=30)
    finally:
        child.kill()
    assert child.returncode == status
    assert err.strip().splitlines() == [f"hoistcable: {word}"]
    assert out.read_text() == OLD
    assert sorted(p.name for p in tmp_path.iterdir()) == ["profile.json"]


def test_closed_stdout_exits_quietly():
    with subprocess.Popen(
        [sys.executable, "-m", "hoistcable", "design"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
    ) as child:
        child.stdout.close()  # like `hoistcable design | head -0`
        err = child.stderr.read().decode()
        child.wait(timeout=60)
    assert child.returncode == 128 + signal.SIGPIPE
    assert err == ""
