"""The node's periodic reports (/diagnostics, ~/markers) composed and published on a thread of their own.

Composing a report is ~1-2 ms of Python once a period: percentiles of the window's tick times, a solve of the last
sample, ~40 key-value strings. On the ticks' thread it delayed the next tick by as much (intervals of 2-2.5 ms at
1 kHz, every diagnostics_period). The node's timers only hand the work over (`submit`); the thread, normally
scheduled below the ticks (scheduling.run_below_the_ticks), does it, and the ticks wait for the interpreter no longer
than its switch interval (intake.SWITCH_INTERVAL_S).
"""

import threading

from .scheduling import run_below_the_ticks


class BackgroundWork:
    """A thread running the jobs handed to it, in order; a job submitted again while it still waits runs once.
    `logger`: where a failing job is reported (the thread goes on)."""

    def __init__(self, logger, name='pm_dynamics reports'):
        self.logger = logger
        self._pending, self._stopping = [], False
        self._wake = threading.Condition()
        self._thread = threading.Thread(target=self._run, name=name, daemon=True)
        self._thread.start()

    def submit(self, job):
        """Run job() on the thread (from a timer callback: returns at once)."""
        with self._wake:
            if job not in self._pending:
                self._pending.append(job)
                self._wake.notify()

    def destroy(self, timeout=5.0):
        """Stop the thread after the job it is running (the waiting ones are dropped)."""
        with self._wake:
            self._stopping = True
            self._pending.clear()
            self._wake.notify()
        self._thread.join(timeout)

    def _run(self):
        run_below_the_ticks(increment=0)
        while True:
            with self._wake:
                while not self._pending and not self._stopping:
                    self._wake.wait()
                if self._stopping:
                    return
                job = self._pending.pop(0)
            try:
                job()
            except Exception as err:      # a report that fails must not end the thread: say it
                self.logger.error(f'{getattr(job, "__name__", job)} failed: {err!r}', throttle_duration_sec=1.0)
