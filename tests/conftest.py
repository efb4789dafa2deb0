"""Shared helpers for the system tests: processes started by handle, stopped by handle."""

import fcntl
import os
import re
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


def interrupt_when(run, ready, what, sig, group=False, before=None, timeout=300):
    """
    Signal a running command once `ready()` holds; return its stderr once it has exited.

    `group`: the whole process group, as Ctrl-C in a terminal does. `before()` runs just
    before the signal. A command still running 60 s after it is killed by its handle.
    """
    try:
        wait_for(lambda: ready() or run.poll() is not None, what, timeout=timeout)
        if before is not None:
            before()
        if group:
            os.killpg(run.pid, sig)
        else:
            run.send_signal(sig)
        _, err = run.communicate(timeout=60)
    finally:
        if run.poll() is None:
            run.kill()
            run.wait()
    return err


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


SHM = '/dev/shm'
# Fast DDS shared-memory files: a segment or a port, each with a lock file ("_el"/"_sl") that
# its live users hold; a port also has a mutex ("sem.<port>_mutex").
_SHM_LOCK = re.compile(r'^fastrtps_([0-9a-z]{16}|port\d{1,5})(_el|_sl)$')
_SHM_FILE = re.compile(r'^fastrtps_([0-9a-z]{16}|port\d{1,5})$')


def _held(path):
    try:
        with open(path, 'ab') as stream:
            fcntl.flock(stream, fcntl.LOCK_EX | fcntl.LOCK_NB)
            fcntl.flock(stream, fcntl.LOCK_UN)
        return False
    except OSError:
        return True


def reclaim_shared_memory(before):
    """
    Remove the Fast DDS shared-memory files made since `before` whose users are all dead.

    The tests SIGKILL processes on purpose, and a killed process cannot remove its files; a
    file that existed before the tests, or that a live process holds, is never touched.
    Returns the names removed.
    """
    removed = []
    new = set(os.listdir(SHM)) - before
    for name in sorted(new):
        lock = _SHM_LOCK.match(name)
        orphan = _SHM_FILE.match(name) and not any(
            os.path.exists(os.path.join(SHM, name + suffix)) for suffix in ('_el', '_sl'))
        if lock and not _held(os.path.join(SHM, name)):
            base = name[:-3]
        elif orphan:  # a clean exit may take the lock file away and leave the rest
            base = name
        else:
            continue
        for victim in (base, base + '_el', base + '_sl', f'sem.{base}_mutex'):
            if victim in new and victim not in removed:
                try:
                    os.remove(os.path.join(SHM, victim))
                    removed.append(victim)
                except FileNotFoundError:
                    pass
    return removed


@pytest.fixture(scope='session', autouse=True)
def shared_memory_left_behind():
    """Reclaim what the tests' killed processes left in /dev/shm, and only that."""
    before = set(os.listdir(SHM)) if os.path.isdir(SHM) else None
    yield
    if before is not None:
        reclaim_shared_memory(before)
