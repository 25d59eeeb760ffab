"""Timing helper shared by the bench entries: median of repeats, same process."""
import time


def median_time(fn, repeats=5, min_time=0.05):
    """Median wall time of one call of ``fn()`` over ``repeats`` samples.

    Each sample repeats ``fn`` until it has run for at least ``min_time`` seconds, so that short calls
    are not dominated by the timer's resolution.
    """
    samples = []
    for _ in range(repeats):
        n, t0 = 0, time.perf_counter()
        while True:
            fn()
            n += 1
            elapsed = time.perf_counter() - t0
            if elapsed >= min_time:
                break
        samples.append(elapsed / n)
    samples.sort()
    return samples[len(samples) // 2]
