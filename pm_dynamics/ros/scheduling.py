"""How the OS schedules the node's threads: the ticks' at a real-time priority, the intake's below every other.

The ticks run on the thread that spins the node. The EventsExecutor wakes it from a timers thread of its own, which
it makes from the spinning thread when it first spins a timer, so that thread takes the spinning thread's scheduling
(Linux: a new thread inherits its creator's policy and priority). With ``thread_priority`` above 0, the node puts
the thread that starts it (DynamicsNode's constructor; the lifecycle node's configure, a callback of the thread that
spins it) under SCHED_FIFO at that priority before it makes its timers: `use_fifo`. As ros2_control's
controller_manager does for its update loop (SCHED_FIFO 50 by default, on any kernel), and for the same reason: a
SCHED_FIFO thread runs as soon as it wakes, before every normally scheduled one. On this 2-core machine, while
another thread kept a core busy (the intake checking 10 000 points, or a C loop without the interpreter lock),
normally scheduled 1 kHz ticks came up to 8-13 ms apart; under SCHED_FIFO they kept to 1.0-1.5 ms but for rare
outliers (README, "Timing"). Where the OS refuses it (no rtprio permission), the node says how to allow it and runs
normally scheduled. The middleware's threads, made before, keep the normal policy.

The intake thread (intake.py) checks a trajectory for up to seconds of CPU: it runs normally scheduled whatever it
was made from, at a nice value INTAKE_NICE_INCREMENT above the node's, so that the OS runs the ticks and the
middleware first when they want a core (`run_below_the_ticks`).
"""

import os
import threading

# The intake thread's nice value above the node's (Linux keeps one per thread). 19 is the largest a process may set.
INTAKE_NICE_INCREMENT = 10

HOW_TO_ALLOW = ('allow it with an rtprio limit for the user (e.g. a realtime group with "@realtime - rtprio 99" in '
                '/etc/security/limits.conf; in a container: --cap-add=sys_nice --ulimit rtprio=99), or set '
                'thread_priority 0')


def use_fifo(priority):
    """Put the calling thread under SCHED_FIFO at ``priority`` (1..99; 0: leave its scheduling as it is). Returns
    (what it runs at, None) or, where the OS refuses, (what it runs at, the reason)."""
    if priority == 0:
        return 'normal (thread_priority 0)', None
    if not hasattr(os, 'sched_setscheduler'):
        return 'normal (no SCHED_FIFO on this OS)', f'SCHED_FIFO {priority} is not available on this OS'
    try:
        os.sched_setscheduler(0, os.SCHED_FIFO, os.sched_param(priority))
    except OSError as err:
        return (f'normal (SCHED_FIFO {priority} refused: {err.strerror})',
                f'the OS refused SCHED_FIFO {priority} ({err.strerror}): {HOW_TO_ALLOW}')
    return f'SCHED_FIFO {priority}', None


def run_below_the_ticks(increment=INTAKE_NICE_INCREMENT):
    """Schedule the calling thread normally (SCHED_OTHER: it may have been made from a SCHED_FIFO one) at a nice
    value ``increment`` above its own (at most 19). Returns the new nice value, or None where the OS has no
    per-thread nice values (it is then left as it is)."""
    try:
        thread = threading.get_native_id()
        if hasattr(os, 'sched_setscheduler') and os.sched_getscheduler(0) != os.SCHED_OTHER:
            os.sched_setscheduler(0, os.SCHED_OTHER, os.sched_param(0))
        nice = min(19, os.getpriority(os.PRIO_PROCESS, thread) + increment)
        os.setpriority(os.PRIO_PROCESS, thread, nice)
    except (AttributeError, OSError):
        return None
    return nice
