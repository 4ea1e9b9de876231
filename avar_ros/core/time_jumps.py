"""Stamps that go back: out-of-order delivery (dropped) or a restarted stream (started over).

A recording replayed with its own stamps (`ros2 bag play --loop`, sensor_sim with /clock) starts
again at its first stamp; a node that only drops frames "not after the last one" then answers
nothing for the whole second pass. A step back of more than `max_gap` therefore means the stream
restarted, and a small step back is late or out-of-order delivery.
"""

IN_ORDER = 'in_order'
OUT_OF_ORDER = 'stamp_not_increasing'
JUMPED_BACK = 'time_jumped_back'


def classify_step(stamp, last, max_gap) -> str:
    """Return IN_ORDER, OUT_OF_ORDER or JUMPED_BACK for `stamp` after `last` (None = first).

    Args:
        stamp: the new stamp (seconds or integer nanoseconds).
        last: the last stamp in order, same unit.
        max_gap: largest step back, in the same unit, still taken as out-of-order delivery.
    """
    if last is None or stamp > last:
        return IN_ORDER
    return JUMPED_BACK if stamp < last - max_gap else OUT_OF_ORDER


def frames_missing(step, period, max_gap) -> int:
    """Frames a stream of nominal `period` lacks in a forward `step` (0 for a pause > max_gap).

    Counts what was lost on the way (dropped upstream, or by an overloaded executor whose
    subscription queue overflowed). All three in one unit; period <= 0 counts nothing.
    """
    if period <= 0 or step <= 0 or step > max_gap:
        return 0
    return max(int(round(step / period)) - 1, 0)
