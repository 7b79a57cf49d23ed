"""The node's /diagnostics: what the ticks did since the last report, and the state of its inputs."""

import threading
from array import array

import numpy as np
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue

from ..model.node_settings import EFFORT_OUTPUTS
from .streams import StreamSample

PARTS = ('sampling', 'solve', 'message fill', 'publish')


class TickWindow:
    """The ticks of one diagnostics window, as TickStats.take_window left them: counts, the longest compute and
    interval (s), the starts (perf_counter s) of the last tick before the window (`anchor`; None before the first
    tick), of its first and of its last tick, and `times` (1 + len(PARTS), n) s: compute then each part per tick."""

    MIN_INTERVALS = 10      # fewer in a window (the first trajectory just came): the rate is not judged yet

    def __init__(self, ticks, failed, saturated, longest_compute, longest_interval, anchor, first_began, last_began,
                 times):
        self.ticks, self.failed, self.saturated = ticks, failed, saturated
        self.longest_compute, self.longest_interval = longest_compute, longest_interval
        self.anchor, self.first_began, self.last_began, self.times = anchor, first_began, last_began, times

    def rate(self):
        """(ticks per second over this window, intervals measured): from the last tick before the window (or, for
        the node's first ticks, the first tick in it: idle time before the first trajectory does not count) to the
        window's last tick; (None, 0) with no interval to measure. A pause at a window's end counts in the next."""
        start = self.anchor if self.anchor is not None else self.first_began
        intervals = self.ticks if self.anchor is not None else self.ticks - 1
        if intervals <= 0 or self.last_began is None or not self.last_began > start:
            return None, 0
        return intervals / (self.last_began - start), intervals

    def percentiles(self):
        """p50 and p99 (ms) of compute, then of each of PARTS, over this window: (2, 1 + len(PARTS)); and the
        mean compute (ms). numpy's percentile (its default, linear interpolation between the order statistics at
        q (n - 1)), from one partition at the four order statistics it needs: half np.percentile's time."""
        n = self.times.shape[1]
        if n == 0:
            return np.zeros((2, self.times.shape[0])), 0.0
        times = self.times * 1e3
        at = np.array([0.5, 0.99]) * (n - 1)
        low = np.floor(at).astype(int)
        high = np.minimum(low + 1, n - 1)
        ordered = np.partition(times, np.unique(np.concatenate([low, high])), axis=1)
        fraction = (at - low)[:, None]
        return (ordered[:, low].T * (1.0 - fraction) + ordered[:, high].T * fraction), float(times[0].mean())


class TickStats:
    """The ticks since the last report: compute time per tick (sampling + solve + message fill + publish) and its
    parts, for the last CAPACITY ticks of the window (buffers allocated once); the longest compute and the longest
    interval between the starts of two ticks; counts (failed ticks, ticks whose forces were held at force_limits).
    The ticks `add` to it and the diagnostics thread takes a window from it (`take_window`), under one lock held
    for microseconds: a window neither loses a tick nor counts one twice."""

    CAPACITY = 1 << 16

    def __init__(self):
        self.columns = [array('d', bytes(8 * self.CAPACITY)) for _ in range(1 + len(PARTS))]
        self.lock = threading.Lock()
        self.restart()

    def restart(self):
        """A new start (the lifecycle node's activation): the next window's rate is not measured across the time
        before it."""
        with self.lock:
            self.last_began = None
            self._reset()

    def _reset(self):
        self.anchor = self.last_began       # the last tick before this window; None before the first tick
        self.first_began = None
        self.ticks, self.failed, self.saturated, self.longest_compute, self.longest_interval = 0, 0, 0, 0.0, 0.0

    def add(self, began, sampled, solved, filled, done, failed=False, saturated=False):
        """One tick from its perf_counter marks: start, sampled, solved, messages filled, published; whether it
        failed, whether its forces were held at force_limits."""
        with self.lock:
            i = self.ticks % self.CAPACITY
            compute, sampling, solve, fill, publish = self.columns
            compute[i], sampling[i], solve[i], fill[i], publish[i] = (done - began, sampled - began, solved - sampled,
                                                                      filled - solved, done - filled)
            self.longest_compute = max(self.longest_compute, done - began)
            if self.last_began is not None:
                self.longest_interval = max(self.longest_interval, began - self.last_began)
            if self.first_began is None:
                self.first_began = began
            self.last_began = began
            self.ticks += 1
            self.failed += failed
            self.saturated += saturated

    def take_window(self):
        """The TickWindow of the ticks since the last one taken (their times copied), and a new window."""
        with self.lock:
            n = min(self.ticks, self.CAPACITY)
            times = np.array([np.frombuffer(column, dtype=float, count=n) for column in self.columns])
            window = TickWindow(self.ticks, self.failed, self.saturated, self.longest_compute, self.longest_interval,
                                self.anchor, self.first_began, self.last_began, times)
            self._reset()
        return window


def _state(current, now):
    if current is None:
        return 'idle: no trajectory yet'
    trajectory = current.trajectory
    if isinstance(trajectory, StreamSample):
        return 'pose stream' if current.at_rest is not None else 'holding a stream sample at rest'
    if trajectory.times.size == 1:
        return 'set-point' if trajectory.twist is not None else 'holding a set-point at rest'
    t = (now - current.start_ns) * 1e-9
    if t < trajectory.start:
        return 'waiting: holding the first point'
    return 'holding the last point' if t > trajectory.end else 'following'


def _rate_text(current, window, rate):
    if current is None:
        return 'idle'
    if rate is None:
        return '0.0' if window.ticks == 0 and window.anchor is not None else 'starting'
    return f'{rate:.1f}'


def _slow(rate, intervals, window, rate_hz):
    """Below 90 % of rate_hz, judged on MIN_INTERVALS intervals at least (or no tick in a whole window)."""
    if rate is None:
        return window.ticks == 0 and window.anchor is not None
    return intervals >= window.MIN_INTERVALS and rate < 0.9 * rate_hz


def diagnostics(node, tick, window, stamp):
    """The DiagnosticArray of `node` (its current trajectory, wrench, rejections, intake) and its `tick`
    (EffortTick) over `window` (TickWindow), stamped `stamp` (a rclpy Time)."""
    now, current = stamp.nanoseconds, node.current
    rate, intervals = window.rate()
    (p50, p99), mean = window.percentiles()
    result = tick.last_result
    condition = float(result.condition) if result is not None else float('nan')
    wrench_age = (now - node.wrench_ns) * 1e-9 if node.wrench is not None else None
    mechanism = node.manipulator.mechanism
    values = {
        'state': _state(current, now),
        'model': node.model,
        'backend': node.manipulator.backend,
        'effort output': f'{node.effort_output} ({EFFORT_OUTPUTS[node.effort_output]})',
        'force limits': (f'force_limit_policy {mechanism.force_limit_policy}'
                         if node.manipulator.model.bounds.force_limited else 'none configured'),
        'tick rate configured (Hz)': f'{node.rate_hz:g}',
        'tick thread scheduling': node.tick_scheduling,
        'tick rate achieved (Hz)': _rate_text(current, window, rate),
        'compute time mean (ms)': f'{mean:.4f}',
        'compute time max (ms)': f'{window.longest_compute * 1e3:.4f}',
    }
    for name, low, high in zip(('compute',) + PARTS, p50, p99):
        values[f'{name} time p50 (ms)'] = f'{low:.4f}'
        values[f'{name} time p99 (ms)'] = f'{high:.4f}'
    values.update({
        'longest interval between ticks (ms)': f'{window.longest_interval * 1e3:.3f}',
        'trajectory arrival to first efforts (ms)':
            f'{tick.first_efforts_delay * 1e3:.3f}' if tick.first_efforts_delay is not None else 'none',
        'J_D condition number': f'{condition:.6g}',
        'trajectory age (s)': f'{(now - current.received_ns) * 1e-9:.3f}' if current is not None else 'none',
        'wrench age (s)': f'{wrench_age:.3f}' if wrench_age is not None else 'none',
        'wrench applied': str(wrench_age is not None and now - node.wrench_ns <= node.wrench_timeout_ns),
        'efforts published': str(tick.published),
        'failed ticks': str(tick.failed),
        'last tick failure': tick.last_failure,
        'ticks refused at force_limits': str(tick.refused_at_limits),
        'ticks saturated at force_limits': str(tick.saturated),
        'last saturated limbs': tick.last_saturated,
        'accepted trajectories': str(node.accepted),
        'rejected trajectories': str(node.rejected['trajectory']),
        'superseded trajectories': str(node.intake.superseded),
        'rejected wrenches': str(node.rejected['wrench']),
        'stream samples': str(node.streams.samples),
        'rejected stream messages': str(sum(node.rejected[kind] for kind in ('pose', 'twist', 'accel'))),
        'measured poses': str(node.measured.published),
        'rejected joint states': str(node.rejected['joint_states']),
        'last rejection': node.last_rejection,
        'nodes with this name': str(node.same_name.count),
    })
    name = node.get_fully_qualified_name()
    level, message = DiagnosticStatus.OK, values['state']
    if node.same_name.count > 1:
        level, message = DiagnosticStatus.ERROR, f'{node.same_name.count} nodes named {name} in the graph'
    elif window.failed:
        level, message = DiagnosticStatus.ERROR, f'{window.failed} ticks without efforts: {tick.last_failure}'
    elif window.saturated:
        level, message = DiagnosticStatus.WARN, (f'{window.saturated} ticks with forces held at force_limits '
                                                 f'(limbs {tick.last_saturated})')
    elif current is not None and _slow(rate, intervals, window, node.rate_hz):
        level, message = DiagnosticStatus.WARN, f'tick rate {rate or 0.0:.0f} Hz is below rate_hz {node.rate_hz:g}'
    status = DiagnosticStatus(level=level, name=f'{name}: inverse dynamics', message=message, hardware_id=name,
                              values=[KeyValue(key=k, value=v) for k, v in values.items()])
    result = DiagnosticArray(status=[status])
    result.header.stamp = stamp.to_msg()
    return result
