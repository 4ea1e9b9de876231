"""Stamps as integer nanoseconds, exact at any epoch.

A float64 second resolves only about 0.2 us at today's epoch (1.8e9 s), so a stamp that goes
through float seconds comes back a few hundred nanoseconds off, and lookups by stamp
(`message_filters` ExactTime) fail. Stamps are therefore carried as int nanoseconds end to end;
float seconds serve only for durations and for times relative to a nearby origin.
"""
import numpy as np

NS_PER_S = 1_000_000_000


def seconds_to_ns(seconds):
    """Return seconds (a float or an array) as int nanoseconds (an int or an int64 array)."""
    if np.ndim(seconds) == 0:
        return int(round(float(seconds) * NS_PER_S))
    return np.round(np.asarray(seconds, np.float64) * NS_PER_S).astype(np.int64)


def relative_seconds(stamps_ns) -> np.ndarray:
    """Return (F,) int nanosecond stamps as float64 seconds after the first one (exact to 1 ns)."""
    stamps_ns = np.asarray(stamps_ns, np.int64)
    return (stamps_ns - stamps_ns[0]).astype(np.float64) / NS_PER_S
