"""Keep freed memory in the process while IPOPT runs: MUMPS allocates and frees its factor
storage (tens of MB) at every factorization.

glibc serves blocks that large with mmap and gives them back to the system when freed, so every
factorization pays fresh page faults. With mmap off (M_MMAP_MAX 0) and the heap trimmed only
above 1 GB of free top (M_TRIM_THRESHOLD), the exact polish at 1.2 m/s (50 intervals, one
thread, 160 iterations) spent 16.0 s inside IPOPT instead of 19.2 s, with the same iterates and
the same peak resident memory (283 MB), on 2026-12-18. Elsewhere than glibc: nothing is changed.
"""
from __future__ import annotations

import ctypes
import ctypes.util
import functools

M_TRIM_THRESHOLD = -1
M_MMAP_MAX = -4
TRIM_THRESHOLD_BYTES = 1 << 30


@functools.cache
def keep_freed_memory() -> bool:
    """Set glibc's allocator as above, once per process; False where there is no glibc."""
    name = ctypes.util.find_library("c")
    try:
        mallopt = ctypes.CDLL(name).mallopt if name else None
    except (OSError, AttributeError):
        mallopt = None
    if mallopt is None:
        return False
    return bool(mallopt(M_MMAP_MAX, 0)) and bool(mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD_BYTES))
