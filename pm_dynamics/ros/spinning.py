"""Running a node until it is stopped: the one place that decides the executor and what a clean stop is.

The executor is rclpy's EventsExecutor (rclpy.experimental): it dispatches from the middleware's events in C++
where SingleThreadedExecutor rebuilds a wait set in Python every time, so an empty 1 kHz tick costs ~55-75 us of
CPU instead of ~190-260 us on this machine at the same achieved rate (bench/bench_node.py prints both). Timers,
subscriptions and the parameter services work on it (test/test_node.py); it has no guard conditions, which the
nodes do not use. Its spin() without a timeout busy-waits and starves the timers in rclpy 7.1.6 (and a Ctrl-C does not
stop it), so it is spun in steps with a timeout: spin_until_future_complete of a future that never completes, which
dispatches every event of the step in C++ (spin_once would come back to Python, and take the interpreter lock, after
each callback). The package's executables take signals as a stop.StopRequest and pass it as `done`.

The thread that calls spin() runs the ticks: the node has put it under SCHED_FIFO (its thread_priority) before it
made its timers, and the EventsExecutor's timers thread, made from it at the first spin, inherits that
(scheduling.py).

Before spinning, the objects made so far (the imports, rclpy, the node: ~40 000 tracked by the garbage collector) are
frozen (gc.freeze): a full collection, which holds the interpreter lock while it scans them all, took 14-25 ms here,
a stall of 14-25 ticks at 1 kHz; frozen, they are never scanned again, and a collection scans only what came after.
"""

import gc

import rclpy
from rclpy.executors import ExternalShutdownException
from rclpy.experimental import EventsExecutor
from rclpy.task import Future

SPIN_STEP_S = 0.1


def spin(node, done=None):
    """Spin `node` until Ctrl-C / SIGTERM (rclpy shuts the context down) or, if given, until done() is true;
    then destroy it and shut rclpy down. Both ways are a clean stop."""
    executor, never = EventsExecutor(), Future()
    executor.add_node(node)
    gc.freeze()
    try:
        while rclpy.ok() and not (done is not None and done()):
            executor.spin_until_future_complete(never, timeout_sec=SPIN_STEP_S)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # The signal shut the context down while a callback was publishing ('context is invalid'): a clean stop.
    finally:
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown()
