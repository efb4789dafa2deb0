"""
Free the spaces of finished episodes now, and give their pages back to the system.

A pymunk space and its collision handler refer to each other, so the space of a finished
episode, with its native (Chipmunk) memory, waits for Python's cycle collector; its oldest
generation runs rarely, since the Python objects hardly grow. Over a soak the simulator's
resident memory grew by about 0.5 MB a minute although no space stayed reachable: 2,000
resets in one node took it from 80.8 to 85.8 MB, and a collection and one malloc_trim
brought it to 77.3 MB. Every 25 resets the node collects and trims (glibc only); a
collection costs a few milliseconds.
"""

import ctypes
import ctypes.util
import gc


def _find_malloc_trim():
    name = ctypes.util.find_library('c')
    if not name:
        return None
    try:
        return ctypes.CDLL(name).malloc_trim  # glibc only
    except (OSError, AttributeError):
        return None


_MALLOC_TRIM = _find_malloc_trim()


def release_free_memory():
    """Collect unreachable cycles, then return free heap pages (False: not glibc)."""
    gc.collect()
    if _MALLOC_TRIM is None:
        return False
    _MALLOC_TRIM(0)
    return True
