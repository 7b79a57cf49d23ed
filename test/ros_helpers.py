"""Helpers of the tests that touch ROS: a DDS domain of their own, the node as a separate process, a test client.

Every test that uses them stays on this machine (ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST) in a domain id of its
own (from the pid and a counter, in 1..100), so concurrent test runs never hear each other. The node and the other
console scripts are run as an installed package has them (`installed_executable`): from a colcon install (the
ament index, what `ros2 run` finds) or on PATH (a pip install; `make test` puts the venv's bin first on PATH).
"""

import itertools
import os
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
# Where child processes run: not the source tree. With `python -c` or `-m` the working directory comes first on
# sys.path, and under `colcon test` the source tree's pm_dynamics (whose kernel is built into the install tree only)
# would shadow the installed package the tests use (conftest.import_the_built_package).
OUTSIDE_THE_SOURCE = Path(tempfile.gettempdir())
CONFIG = REPO / 'config'
PACKAGE = 'pm_dynamics'
_counter = itertools.count()


def unique_domain_id():
    """A DDS domain id in 1..100 for one test: the pid spreads concurrent runs, the counter the tests of a run."""
    return (os.getpid() * 37 + next(_counter) * 11) % 100 + 1


def ament_prefix():
    """The install prefix of pm_dynamics in the ament index (AMENT_PREFIX_PATH), or None where it is not there."""
    try:
        from ament_index_python.packages import get_package_prefix
        return Path(get_package_prefix(PACKAGE))
    except (ImportError, LookupError, OSError, ValueError):    # no ament_index_python, not indexed, no index at all
        return None


def installed_executable(name):
    """The console script `name` of the installed package, found as ROS 2 finds it: <prefix>/lib/pm_dynamics/<name>
    of pm_dynamics' prefix in the ament index (a colcon install: what `ros2 run pm_dynamics <name>` runs), else on
    PATH (a pip install puts console scripts in its environment's bin). Raises FileNotFoundError saying where it
    looked."""
    prefix = ament_prefix()
    if prefix is not None and (prefix / 'lib' / PACKAGE / name).is_file():
        return prefix / 'lib' / PACKAGE / name
    found = shutil.which(name)
    if found is not None:
        return Path(found)
    raise FileNotFoundError(
        f'{name} is not installed where ROS 2 looks: not in lib/{PACKAGE} of an ament prefix '
        f'({"pm_dynamics is at " + str(prefix) if prefix else "pm_dynamics is not in the ament index"}: source '
        'install/setup.sh of a colcon workspace) and not on PATH (a pip install puts it in its environment\'s bin: '
        '`make test` puts .venv/bin first on PATH, or activate the venv)')


def ros_environment(domain_id, extra=None):
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain_id), ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST',
               PYTHONUNBUFFERED='1', RCUTILS_COLORIZED_OUTPUT='0', RCUTILS_LOGGING_BUFFERED_STREAM='0',
               OPENBLAS_NUM_THREADS='1', OMP_NUM_THREADS='1')
    env.update(extra or {})
    return env


class Process:
    """A child process with its output (stdout and stderr) in a temporary file; `stop` sends SIGINT."""

    def __init__(self, command, domain_id, env=None, cwd=OUTSIDE_THE_SOURCE):
        self.log_file = tempfile.NamedTemporaryFile('w+', suffix='.log', delete=False)
        self.command = [str(c) for c in command]
        self.process = subprocess.Popen(self.command, stdout=self.log_file, stderr=subprocess.STDOUT, cwd=cwd,
                                        env=ros_environment(domain_id, env))

    def output(self):
        return Path(self.log_file.name).read_text()

    def wait(self, timeout=20.0):
        return self.process.wait(timeout=timeout)

    def running(self):
        return self.process.poll() is None

    def stop(self, timeout=10.0):
        """SIGINT, then the exit status (killed after `timeout`: returns None)."""
        if self.process.poll() is None:
            self.process.send_signal(signal.SIGINT)
            try:
                self.process.wait(timeout=timeout)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
                return None
        return self.process.returncode

    def close(self):
        self.stop()
        self.log_file.close()
        os.unlink(self.log_file.name)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def params_file_for(node_name, directory, config='stewart_6ups.yaml'):
    """A copy of the shipped parameter file `config` whose section is for the node `node_name`, in `directory`."""
    import yaml
    document = yaml.safe_load((CONFIG / config).read_text())
    path = Path(directory) / f'{node_name}.yaml'
    path.write_text(yaml.safe_dump({node_name: document['pm_dynamics']}))
    return path


def node_process(domain_id, params_file=CONFIG / 'up_spr_spu.yaml', ros_args=(), executable='pm_dynamics_node',
                 env=None):
    """<executable> --ros-args --params-file <params_file> <ros_args...>, as a separate process (the installed
    console script of that name)."""
    command = [installed_executable(executable), '--ros-args']
    if params_file is not None:
        command += ['--params-file', params_file]
    return Process(command + list(ros_args), domain_id, env)


class Client:
    """A test node in this process, in its own rclpy context: publishers, recorders, spinning with deadlines."""

    def __init__(self, domain_id, name=None):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor

        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(args=[], context=self.context, domain_id=domain_id)   # not sys.argv: no ROS arguments
        self.node = rclpy.create_node(name or f'test_client_{os.getpid()}_{domain_id}', context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)

    def record(self, msg_type, topic, qos=10):
        """Subscribe and keep every message (with its receipt time, monotonic) in the returned list."""
        received = []
        self.node.create_subscription(msg_type, topic, lambda msg: received.append((time.monotonic(), msg)), qos)
        return received

    def spin_until(self, condition, timeout, what='the condition'):
        deadline = time.monotonic() + timeout
        while not condition():
            if time.monotonic() > deadline:
                raise AssertionError(f'timed out after {timeout} s waiting for {what}')
            self.executor.spin_once(timeout_sec=0.01)

    def spin_for(self, seconds):
        deadline = time.monotonic() + seconds
        while time.monotonic() < deadline:
            self.executor.spin_once(timeout_sec=0.01)

    def call(self, service, request, timeout=15.0, resend_after=None):
        """The response of `service` (a client made on self.node) to `request`, once the service is ready. A request
        can be lost while discovery completes (the client has matched the server's reader, not yet the reverse):
        an idempotent one may be sent again every ``resend_after`` s."""
        self.spin_until(service.service_is_ready, timeout, f'the {service.srv_name} service')
        deadline = time.monotonic() + timeout
        while True:
            future = service.call_async(request)
            wait = min(resend_after or timeout, max(deadline - time.monotonic(), 0.1))
            try:
                self.spin_until(future.done, wait, f'the {service.srv_name} response')
                return future.result()
            except AssertionError:
                if resend_after is None or time.monotonic() >= deadline:
                    raise

    def publish_when_matched(self, publisher, msg, timeout=15.0):
        """Wait for a subscriber (discovery takes a moment), then publish."""
        self.spin_until(lambda: publisher.get_subscription_count() > 0, timeout,
                        f'a subscriber on {publisher.topic_name}')
        publisher.publish(msg)

    def now_ns(self):
        return self.node.get_clock().now().nanoseconds

    def close(self):
        self.executor.shutdown()
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.context)

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def efforts_array(messages):
    """(stamps ns (N,), lengths, velocities, efforts (N, n)) of recorded JointState messages."""
    from pm_dynamics.ros.conversions import time_ns

    msgs = [m for _, m in messages]
    return (np.array([time_ns(m.header.stamp) for m in msgs], dtype=np.int64),
            np.array([m.position for m in msgs]), np.array([m.velocity for m in msgs]),
            np.array([m.effort for m in msgs]))


def diagnostic_values(message):
    """{key: value} of the first status of a DiagnosticArray."""
    return {kv.key: kv.value for kv in message.status[0].values}


def thread_scheduling(pid):
    """[(thread id, name, policy (os.SCHED_*), real-time priority, nice)] of every thread of process `pid` (Linux)."""
    threads = []
    for task in sorted(Path(f'/proc/{pid}/task').iterdir(), key=lambda path: int(path.name)):
        tid = int(task.name)
        try:
            threads.append((tid, (task / 'comm').read_text().strip(), os.sched_getscheduler(tid),
                            os.sched_getparam(tid).sched_priority, os.getpriority(os.PRIO_PROCESS, tid)))
        except (FileNotFoundError, ProcessLookupError):      # a thread that just ended
            pass
    return threads


def check_tick_scheduling(pid, scheduling, output, priority=50):
    """That the node `pid`, whose diagnostics say `scheduling` ('tick thread scheduling') and whose log is `output`,
    runs as its thread_priority `priority` asks (pm_dynamics.ros.scheduling): under SCHED_FIFO at it its spinning
    thread (the process's first) and the EventsExecutor's timers thread, and no other; the intake thread normally
    scheduled at nice +10. Where the OS refused SCHED_FIFO, the node said so and no thread has it."""
    from pm_dynamics.ros.scheduling import INTAKE_NICE_INCREMENT
    threads = thread_scheduling(pid)
    fifo = [t for t in threads if t[2] == os.SCHED_FIFO]
    nice = threads[0][4]
    assert [t for t in threads if t[4] == min(19, nice + INTAKE_NICE_INCREMENT) and t[2] == os.SCHED_OTHER], \
        f'no intake thread normally scheduled at nice +{INTAKE_NICE_INCREMENT}: {threads}'
    if priority == 0:
        assert scheduling == 'normal (thread_priority 0)' and not fifo, (scheduling, threads)
    elif scheduling == f'SCHED_FIFO {priority}':
        assert [(t[0], t[3]) for t in fifo[:1]] == [(pid, priority)] and len(fifo) == 2, threads
        assert all(t[3] == priority for t in fifo), threads
    else:
        assert scheduling.startswith(f'normal (SCHED_FIFO {priority} refused: ') and not fifo, (scheduling, threads)
        assert 'thread_priority: the OS refused SCHED_FIFO' in output and 'rtprio' in output, output
