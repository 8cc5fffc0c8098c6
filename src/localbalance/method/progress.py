"""Progress of a render in samples: a tqdm bar on a terminal, plain lines in a log file.

Snakemake sends a job's stderr to its log file, where a redrawn bar would leave one
line per redraw; there, a line every ``interval`` seconds says how far the render is.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from tqdm import tqdm


def _count(n: float) -> str:
    """``1234567`` -> ``1.23M``, as tqdm scales."""
    return tqdm.format_sizeof(n, divisor=1000)


class Progress:
    """Samples done out of ``total_samples``; ``update(samples)`` after each pass, then ``close()``.

    On a terminal (``stream.isatty()``) a tqdm bar (scaled samples, rate, ETA); otherwise at
    most one line per ``interval`` seconds with percent done, samples/s and time left,
    plus a final line.  A context manager: leaving the block closes it.
    """

    def __init__(self, total_samples: int, stream: TextIO = sys.stderr, interval: float = 5.0):
        if total_samples <= 0:
            raise ValueError(f"total_samples must be positive, got {total_samples}")
        if interval < 0:
            raise ValueError(f"interval must be >= 0 seconds, got {interval}")
        self.total, self.done = total_samples, 0
        self._stream, self._interval = stream, interval
        self._start = self._last = time.monotonic()
        self._bar = (tqdm(total=total_samples, unit="samples", unit_scale=True, file=stream, dynamic_ncols=True)
                     if stream.isatty() else None)
        self._closed = False

    def update(self, samples: int) -> None:
        """Count ``samples`` more as done."""
        self.done += samples
        if self._bar is not None:
            self._bar.update(samples)
            return
        now = time.monotonic()
        if now - self._last >= self._interval:
            self._last = now
            elapsed = now - self._start
            rate = self.done / elapsed if elapsed > 0 else 0.0
            left = tqdm.format_interval((self.total - self.done) / rate) if rate > 0 else "?"
            self._write(f"{100 * self.done / self.total:.1f}% of {_count(self.total)} samples, "
                        f"{_count(rate)} samples/s, {left} left")

    def close(self) -> None:
        """End the bar, or write the final line (samples done, time taken, rate); only the first call counts."""
        if self._closed:
            return
        self._closed = True
        if self._bar is not None:
            self._bar.close()
            return
        elapsed = time.monotonic() - self._start
        rate = self.done / elapsed if elapsed > 0 else 0.0
        self._write(f"done: {_count(self.done)} of {_count(self.total)} samples "
                    f"({100 * self.done / self.total:.1f}%) in {tqdm.format_interval(elapsed)}, "
                    f"{_count(rate)} samples/s")

    def _write(self, line: str) -> None:
        self._stream.write(line + "\n")
        self._stream.flush()

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc) -> None:
        self.close()
