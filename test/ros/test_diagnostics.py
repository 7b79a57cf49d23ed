"""The node's tick statistics (pm_dynamics.ros.diagnostics.TickStats, TickWindow) on synthetic tick marks: the rate
of a window counts from the first tick ever (idle time before the first trajectory is not in it), then from the last
tick of the window before (a pause at a window's end shows in the next one); windows taken while ticks are added
from another thread lose none and count none twice."""

import sys
import threading
import time

import numpy as np
import pytest

from pm_dynamics.ros.diagnostics import PARTS, TickStats


def tick(stats, began, compute=1e-4, **flags):
    stats.add(began, began + compute / 4, began + compute / 2, began + 3 * compute / 4, began + compute, **flags)


def test_the_first_window_counts_from_the_first_tick_not_from_its_start():
    stats = TickStats()
    assert stats.take_window().rate() == (None, 0)            # idle: no trajectory, no tick
    for began in 100.6 + 0.002 * np.arange(201):     # 500 Hz from 0.6 s into a 1 s window
        tick(stats, began)
    rate, intervals = stats.take_window().rate()
    assert intervals == 200 and rate == pytest.approx(500.0, rel=1e-9)


def test_a_pause_at_the_end_of_a_window_counts_in_the_next():
    stats = TickStats()
    for began in 0.002 * np.arange(500):
        tick(stats, began)
    stats.take_window()
    resumed = 0.998 + 0.3                        # a 0.3 s pause across the report, then 500 Hz again
    for began in resumed + 0.002 * np.arange(350):
        tick(stats, began)
    window = stats.take_window()
    rate, intervals = window.rate()
    assert intervals == 350 and rate == pytest.approx(350 / (resumed + 0.002 * 349 - 0.998), rel=1e-9)
    assert window.longest_interval == pytest.approx(0.3, rel=1e-9)


def test_a_window_without_ticks_after_the_first_has_no_rate_and_the_counts_restart():
    stats = TickStats()
    tick(stats, 1.0, failed=True)
    tick(stats, 1.001, saturated=True)
    first = stats.take_window()
    assert (first.ticks, first.failed, first.saturated) == (2, 1, 1)
    window = stats.take_window()
    assert window.rate() == (None, 0) and window.ticks == window.failed == window.saturated == 0
    assert window.anchor == 1.001


def test_a_restart_does_not_measure_the_rate_across_the_time_before_it():
    stats = TickStats()
    tick(stats, 1.0)
    stats.restart()                      # the lifecycle node activated again
    for began in 5.0 + 0.001 * np.arange(11):
        tick(stats, began)
    rate, intervals = stats.take_window().rate()
    assert intervals == 10 and rate == pytest.approx(1000.0, rel=1e-9)


@pytest.mark.parametrize('count', [1, 2, 301])
def test_the_percentiles_are_those_of_the_window_s_ticks(count):
    stats = TickStats()
    computes = np.random.default_rng(count).uniform(1e-5, 1e-3, count)
    for k, compute in enumerate(computes):
        tick(stats, k * 1e-3, compute)
    (p50, p99), mean = stats.take_window().percentiles()
    assert p50.shape == p99.shape == (1 + len(PARTS),)
    assert p50[0] == pytest.approx(np.median(computes) * 1e3, rel=1e-12)
    assert p99[0] == pytest.approx(np.percentile(computes, 99) * 1e3, rel=1e-12)
    assert p50[1:] == pytest.approx([np.median(computes) * 250] * 4, rel=1e-12)      # each part a quarter
    assert p99[1:] == pytest.approx([np.percentile(computes, 99) * 250] * 4, rel=1e-12)
    assert mean == pytest.approx(computes.mean() * 1e3, rel=1e-12)


def test_windows_taken_while_another_thread_ticks_lose_no_tick_and_count_none_twice():
    stats, count, windows = TickStats(), 50_000, []
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)          # switch threads as often as the interpreter can
    try:
        ticking = threading.Thread(target=lambda: [tick(stats, k * 1e-3, failed=k % 7 == 0) for k in range(count)])
        ticking.start()
        while ticking.is_alive():
            windows.append(stats.take_window())
            time.sleep(1e-4)
        ticking.join()
        windows.append(stats.take_window())
    finally:
        sys.setswitchinterval(interval)
    assert len(windows) > 2
    assert sum(w.ticks for w in windows) == count
    assert sum(w.failed for w in windows) == len(range(0, count, 7))
    assert all(w.times.shape == (1 + len(PARTS), w.ticks) for w in windows)
