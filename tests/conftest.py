"""Shared helpers for the system tests: processes started by handle, stopped by handle."""

import os
import signal
import subprocess
import time

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TIMEOUT = 30.0  # s; a failing condition gives up after this (never a measured time)


class Processes:
    """Start commands as child processes; stop exactly those, by their handles."""

    def __init__(self):
        self.children = []

    def start(self, *argv, **kwargs):
        child = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                 text=True, start_new_session=True, **kwargs)
        self.children.append(child)
        return child

    def stop(self, child, sig=signal.SIGINT, timeout=15.0):
        """Signal one child and wait for it; return (returncode, stdout, stderr)."""
        if child.poll() is None:
            child.send_signal(sig)
        try:
            out, err = child.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            child.kill()
            out, err = child.communicate()
        return child.returncode, out, err

    def stop_all(self):
        for child in self.children:
            if child.poll() is None:
                self.stop(child, signal.SIGTERM)


@pytest.fixture
def processes():
    procs = Processes()
    yield procs
    procs.stop_all()


def wait_for(condition, what, spin=None, timeout=TIMEOUT):
    """Wait until condition() holds, spinning `spin(timeout)` meanwhile; fail after timeout."""
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        if spin is not None:
            spin(0.05)
        else:
            time.sleep(0.05)
