"""The progress display: cases done / failed / running and an ETA. On a terminal a tqdm
bar on stderr; otherwise (CI logs, pipes) a plain line every 10 % or 30 s."""

import sys
import threading
import time

from tqdm import tqdm


class Progress:
    """Counts finished cases; `running` is set from the scheduler by the engine."""

    def __init__(self, total, quiet=False, stream=None):
        self.total, self.done, self.failed, self.running = total, 0, 0, 0
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.tty = hasattr(self.stream, "isatty") and self.stream.isatty()
        self.t0 = time.monotonic()
        self._last_line = (0.0, -1)
        self._lock = threading.Lock()
        self.bar = None
        if not quiet and self.tty:
            self.bar = tqdm(total=total, unit="case", file=self.stream, dynamic_ncols=True, smoothing=0.1)

    def _running(self):
        # the scheduler is polled once a second: a batch that just finished may still be
        # counted, so never more than the cases left ("85/85 done, 13 running" was that)
        return max(0, min(self.running, self.total - self.done))

    def _postfix(self):
        return f"failed {self.failed}, running {self._running()}"

    def advance(self, ok, failed):
        """`ok` + `failed` more cases finished."""
        with self._lock:
            self.done += ok + failed
            self.failed += failed
            if self.bar is not None:
                self.bar.set_postfix_str(self._postfix(), refresh=False)
                self.bar.update(ok + failed)
            elif not self.quiet:
                self._plain()

    def set_running(self, n):
        """Cases in batches the workers are processing now."""
        with self._lock:
            self.running = n
            if self.bar is not None:
                self.bar.set_postfix_str(self._postfix())

    def _plain(self):
        now = time.monotonic() - self.t0
        decile = int(10 * self.done / max(self.total, 1))
        last_t, last_d = self._last_line
        if decile > last_d or now - last_t >= 30.0 or self.done == self.total:
            rate = self.done / now if now > 0 else 0.0
            eta = (self.total - self.done) / rate if rate > 0 else float("nan")
            print(f"sweep: {self.done}/{self.total} cases done, {self.failed} failed, {self._running()} running, {now:.0f} s, ETA {eta:.0f} s", file=self.stream, flush=True)
            self._last_line = (now, decile)

    def close(self):
        """Ends the display."""
        if self.bar is not None:
            self.bar.close()
