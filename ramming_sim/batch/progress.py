"""A text progress bar on stderr: cases done, elapsed time and an estimate of the rest.

On a terminal the bar redraws in place; in a log (not a tty) it writes one
line per finished case so the log stays readable.
"""

import sys
import time


class ProgressBar:
    """``[#####-----] 5/10 cases  12.3 s  ~12 s left``, updated once per finished case."""

    WIDTH = 30

    def __init__(self, total, stream=None, label='cases'):
        self.total = total
        self.done = 0
        self.label = label
        self.stream = sys.stderr if stream is None else stream
        self.start = time.monotonic()
        self.inline = getattr(self.stream, 'isatty', lambda: False)()
        self._draw()

    def advance(self, count=1):
        self.done += count
        self._draw()

    def close(self):
        if self.inline:
            self.stream.write('\n')
            self.stream.flush()

    def _draw(self):
        elapsed = time.monotonic() - self.start
        filled = self.WIDTH * self.done // max(self.total, 1)
        text = (f"[{'#' * filled}{'-' * (self.WIDTH - filled)}] "
                f'{self.done}/{self.total} {self.label}  {elapsed:.1f} s')
        if 0 < self.done < self.total:
            text += f'  ~{elapsed * (self.total - self.done) / self.done:.0f} s left'
        if self.inline:
            self.stream.write('\r' + text.ljust(self.WIDTH + 50))
        elif self.done:
            self.stream.write(text + '\n')
        self.stream.flush()
