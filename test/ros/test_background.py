"""pm_dynamics.ros.background.BackgroundWork: the node's reports run on a thread of their own, in order, each
waiting job once, a failing one logged without ending the thread, nothing after destroy()."""

import os
import threading
import time

import pytest

from pm_dynamics.ros.background import BackgroundWork
from pm_dynamics.ros.scheduling import use_fifo


class Logger:
    def __init__(self):
        self.errors = []

    def error(self, text, **kwargs):
        self.errors.append(text)


def wait_for(condition, timeout=5.0):
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, 'timed out'
        time.sleep(0.001)


def test_jobs_run_in_order_on_the_thread_and_a_waiting_one_once():
    work, ran, release = BackgroundWork(Logger()), [], threading.Event()
    try:
        def blocking():
            release.wait(5.0)
            ran.append(('blocking', threading.get_ident()))

        def report():
            ran.append(('report', threading.get_ident()))

        def markers():
            ran.append(('markers', threading.get_ident()))
        work.submit(blocking)
        wait_for(lambda: not work._pending)          # blocking is running
        for job in (report, markers, report, report):
            work.submit(job)
        release.set()
        wait_for(lambda: len(ran) == 3)
        time.sleep(0.05)
        assert [name for name, _ in ran] == ['blocking', 'report', 'markers']
        assert {thread for _, thread in ran} == {work._thread.ident} != {threading.get_ident()}
    finally:
        work.destroy()


def test_a_failing_job_is_logged_and_the_thread_goes_on():
    logger, ran = Logger(), []
    work = BackgroundWork(logger)
    try:
        def broken():
            raise ValueError('no window')
        work.submit(broken)
        work.submit(lambda: ran.append(1))
        wait_for(lambda: ran)
        assert logger.errors == ["broken failed: ValueError('no window')"]
    finally:
        work.destroy()


def test_nothing_runs_after_destroy():
    work, ran = BackgroundWork(Logger()), []
    work.destroy()
    assert not work._thread.is_alive()
    work.submit(lambda: ran.append(1))
    time.sleep(0.05)
    assert not ran


@pytest.mark.skipif(not hasattr(os, 'sched_setscheduler'), reason='scheduling policies are Linux\'s')
def test_made_from_the_ticks_sched_fifo_thread_it_runs_normally_scheduled():
    made = []

    def make():
        _, refusal = use_fifo(3)
        made.append((refusal, BackgroundWork(Logger())))
    thread = threading.Thread(target=make)
    thread.start()
    thread.join()
    refusal, work = made[0]
    try:
        if refusal is not None:
            pytest.skip(f'SCHED_FIFO is not allowed here: {refusal}')
        policies = []
        work.submit(lambda: policies.append(os.sched_getscheduler(0)))
        wait_for(lambda: policies)
        assert policies == [os.SCHED_OTHER]
    finally:
        work.destroy()
