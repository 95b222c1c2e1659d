"""The cyclic garbage collector held off while work that allocates many small objects runs.

Analysing a 10,000-bond chain allocates about a million tree nodes, dicts and dataclasses that
all stay alive until the analysis is done; CPython's cyclic collector, triggered every 700
allocations, kept walking the ever larger young generations and then the whole heap, for a
third of the analysis time (1.76 s against 1.17 s with it off, measured side by side). Nothing
the analysis builds is garbage before it ends, so collecting during it only costs time.

:func:`collector_paused` switches the collector off for the duration of a block and back to
what it was before. The collector is one per process and analyses run on several threads at
once (the API's heavy-work pool), so the pauses are counted: the first block to enter turns it
off, the last to leave restores the state the first one found, and a thread in the middle of
an analysis never sees it turned back on under it. A block that raises restores it too.

Turned back on, the collector would find everything the analysis made in its youngest
generation and walk it all at its next allocation: 0.14-0.18 s after a 10,000-bond chain, 12% of
the analysis, to learn that nothing is garbage. So the last block out first moves the young
generations into the oldest one unwalked (``gc.freeze()`` then ``gc.unfreeze()``: two list
splices), where the analysis, long-lived in the cache, is walked only by the rare full
collections, as any old object is. This is skipped when the process has frozen objects of its
own (a server that froze its imports before forking), which ``unfreeze`` would thaw.
"""

from __future__ import annotations

import gc
import threading
from collections.abc import Iterator
from contextlib import contextmanager

_lock = threading.Lock()
_depth = 0  # blocks inside collector_paused, on every thread
_was_enabled = False  # the state the first of them found


@contextmanager
def collector_paused() -> Iterator[None]:
    """Run a block with the cyclic garbage collector off; on leaving (or raising), the last
    block out restores the collector to the state the first one in found."""
    global _depth, _was_enabled
    with _lock:
        if _depth == 0:
            _was_enabled = gc.isenabled()
            gc.disable()
        _depth += 1
    try:
        yield
    finally:
        with _lock:
            _depth -= 1
            if _depth == 0 and _was_enabled:
                if gc.get_freeze_count() == 0:
                    gc.freeze()  # (every tracked object out of the young generations...)
                    gc.unfreeze()  # (...and into the oldest, none of them walked)
                gc.enable()


def paused_blocks() -> int:
    """How many blocks are inside :func:`collector_paused` now, on every thread (for tests)."""
    with _lock:
        return _depth
