"""pm_dynamics.ros.scheduling: the ticks' thread under SCHED_FIFO where the OS allows it (else the reason and how to
allow it), the intake's normally scheduled below it. Each case runs in a thread of its own: a thread's scheduling is
its own (Linux), and pytest's keeps its."""

import errno
import os
import threading

import pytest

from pm_dynamics.ros import scheduling
from pm_dynamics.ros.scheduling import INTAKE_NICE_INCREMENT, run_below_the_ticks, use_fifo

pytestmark = pytest.mark.skipif(not hasattr(os, 'sched_setscheduler') or not os.path.exists('/proc/self/task'),
                                reason='per-thread scheduling policies are Linux\'s')


def in_a_thread(function):
    """function()'s result, called in a new thread, with that thread's (policy, real-time priority, nice) after it."""
    out = []

    def run():
        result = function()
        tid = threading.get_native_id()
        out.append((result, (os.sched_getscheduler(0), os.sched_getparam(0).sched_priority,
                             os.getpriority(os.PRIO_PROCESS, tid))))
    thread = threading.Thread(target=run)
    thread.start()
    thread.join()
    return out[0]


def test_use_fifo_puts_the_calling_thread_under_sched_fifo_or_says_why_not():
    main = os.sched_getscheduler(0), os.sched_getparam(0).sched_priority
    (text, refusal), (policy, priority, _) = in_a_thread(lambda: use_fifo(7))
    if refusal is None:
        assert (text, policy, priority) == ('SCHED_FIFO 7', os.SCHED_FIFO, 7)
    else:                     # an unprivileged user without an rtprio limit
        assert text.startswith('normal (SCHED_FIFO 7 refused: ') and (policy, priority) == main
        assert 'rtprio' in refusal
    assert (os.sched_getscheduler(0), os.sched_getparam(0).sched_priority) == main     # only that thread's


def test_thread_priority_0_leaves_the_thread_as_it_is():
    main = os.sched_getscheduler(0), os.sched_getparam(0).sched_priority
    (text, refusal), (policy, priority, _) = in_a_thread(lambda: use_fifo(0))
    assert (text, refusal) == ('normal (thread_priority 0)', None) and (policy, priority) == main


def test_a_refusal_says_what_the_os_said_and_how_to_allow_it(monkeypatch):
    def refuse(*args):
        raise PermissionError(errno.EPERM, os.strerror(errno.EPERM))
    monkeypatch.setattr(scheduling.os, 'sched_setscheduler', refuse)
    text, refusal = use_fifo(50)
    assert text == f'normal (SCHED_FIFO 50 refused: {os.strerror(errno.EPERM)})'
    assert refusal.startswith(f'the OS refused SCHED_FIFO 50 ({os.strerror(errno.EPERM)}): allow it with an rtprio '
                              'limit')
    assert refusal.endswith('or set thread_priority 0')


def test_a_thread_made_from_a_sched_fifo_one_runs_below_the_ticks_normally_scheduled():
    def made_from_a_fifo_thread():
        _, refusal = use_fifo(5)
        if refusal is not None:
            return refusal
        before = os.getpriority(os.PRIO_PROCESS, threading.get_native_id())
        return before, run_below_the_ticks()
    result, (policy, priority, nice) = in_a_thread(made_from_a_fifo_thread)
    if isinstance(result, str):
        pytest.skip(f'SCHED_FIFO is not allowed here: {result}')
    before, reported = result
    assert (policy, priority) == (os.SCHED_OTHER, 0)
    assert nice == reported == min(19, before + INTAKE_NICE_INCREMENT)
