"""Benchmark of pm_dynamics_node (prints figures; not a test).

    OPENBLAS_NUM_THREADS=1 .venv/bin/python bench/bench_node.py [--seconds 6] [--rates 500 1000]
                                                                [--points 1001 10000] [--repeats 3]
                                                                [--stream-rate HZ] [--node-param NAME:=VALUE ...]
                                                                [--params FILE] [--projection]
                                                                [--fastdds-profile FILE]
                                                                [--compare-param NAME:=VALUE]

For each rate, in one run: bare rclpy timers at that rate (their own processes, nothing in the callback but reading
the clock, their thread scheduled as the node's ticks: its thread_priority, pm_dynamics.ros.scheduling), on the
EventsExecutor the node uses and on SingleThreadedExecutor, then the node (its own process, the
paper's example following the paper's 100 Hz trajectory) for the same time. Printed:

- achieved tick rate and period p50/p99: bare timers (their callbacks' clock) and node (its efforts' stamps);
- CPU per tick, from /proc (the node: all its threads) or getrusage (the bare timers);
- the machine's baseline for the compute: the library part of a tick (tick_work: sampling, projection, solve,
  message fill; no ROS) timed in a hot loop and in the callback of a bare timer at that rate: what running after an
  idle wait costs on this machine (cold caches, a descheduled virtual CPU), in the same run;
- compute per tick (sample + solve + message fill + publish) p50/p99, and each part's, from the node's diagnostics
  windows (0.5 s each: median of the windows' p50 and p99; the worst window's p99 in brackets);
- trajectory intake: for a one-point set-point and for trajectories of --points points (the paper's motion, each
  `repeats` times): the node's time from taking the message to its first efforts, and the largest interval between
  consecutive efforts stamps from publishing it to 50 ms after its first efforts, next to the largest interval in the
  0.3 s just before (quiet), measured the same way.

--stream-rate HZ: the node follows a stream instead (the paper's motion as ~/pose, ~/twist and ~/accel at HZ: its
exact rates, which its 3-DOF joints allow), and the intake is not measured. --node-param NAME:=VALUE (repeated):
more parameters of the node, e.g. joint_trajectory_topic:=/jtc/joint_trajectory (its rolling output per stream
sample is then part of the ticks' publish time). --params FILE: the node's parameter file (default the paper's
config/up_spr_spu.yaml), e.g. one with friction and transmissions to time effort_output:=actuator_force or
motor_torque (the efforts the intake's figures wait for are then that quantity).

--fastdds-profile FILE: each rate's node runs four times, alternately without and with FILE as its Fast DDS XML
profile (FASTRTPS_DEFAULT_PROFILES_FILE, the name Fast DDS 2.x reads, in the node's environment only; this process's
peers keep the defaults), each run's figures labelled: the machine's noise is seen between the runs of one kind.

--compare-param NAME:=VALUE: likewise, alternately without and with that parameter of the node (e.g.
thread_priority:=0: the ticks normally scheduled), the bare timers of each run scheduled as its node.

--projection: the cost of projecting a lower-mobility mechanism's input (pm_dynamics.ros.lower_mobility), in three
node runs per rate: the paper's mechanism without independent_coordinates following its 100 Hz quintic trajectory (the
baseline: taken as sent), then as shipped (independent coordinates z, rx, ry: every tick's sample projected, part of
its sampling time) following the same trajectory, and a cubic one (the same points, poses and twists only: a motion
its joints do not allow, followed projected). The intake is not measured.
"""

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / 'test'))

DIAGNOSTICS_PERIOD = 0.5
PARTS = ('sampling', 'solve', 'message fill', 'publish')
EXECUTORS = ('EventsExecutor', 'SingleThreadedExecutor')


def bare_timer(rate_hz, seconds, executor_name, priority):
    """Child mode: an rclpy timer at rate_hz doing nothing but reading the clock, its thread scheduled as the node's
    ticks are with thread_priority `priority` (pm_dynamics.ros.scheduling); prints its statistics."""
    import rclpy
    from pm_dynamics.ros.scheduling import use_fifo
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.experimental import EventsExecutor
    from rclpy.task import Future
    rclpy.init()
    scheduling, _ = use_fifo(priority)
    node = rclpy.create_node('bench_bare_timer')
    stamps = []
    node.create_timer(1.0 / rate_hz, lambda: stamps.append(node.get_clock().now().nanoseconds))
    executor = EventsExecutor() if executor_name == 'EventsExecutor' else SingleThreadedExecutor()
    executor.add_node(node)
    never = Future()
    while len(stamps) < 5:
        executor.spin_once(timeout_sec=0.1)
    before, first = resource.getrusage(resource.RUSAGE_SELF), len(stamps)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:       # as pm_dynamics.ros.spinning spins
        executor.spin_until_future_complete(never, timeout_sec=0.1)
    after = resource.getrusage(resource.RUSAGE_SELF)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()
    result = period_statistics(np.array(stamps[first:]))
    result['cpu_per_tick_us'] = cpu / (len(stamps) - first) * 1e6
    result['scheduling'] = scheduling
    print(json.dumps(result))


def tick_work(kind='quintic', projected=True):
    """The library part of a tick of the shipped paper config, without ROS: work(k), the k-th tick's. The node's
    SamplePath samples the paper's 100 Hz `kind` trajectory at k ms (modulo 9 s), projects it if `projected`, and the
    kernel solves it into the efforts message, which is then stamped (as the tick does for effort_output force)."""
    from pm_dynamics import Manipulator
    from pm_dynamics.motion import paper_example
    from pm_dynamics.motion.trajectory import Trajectory
    from pm_dynamics.ros.efforts_cdr import SerializedJointState
    from pm_dynamics.tolerances import DEFAULT_PROJECTION_TOLERANCE
    from ros_helpers import CONFIG
    manipulator = Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml')
    times = np.arange(1001) / 100.0
    m = paper_example.motion(times)
    trajectory = Trajectory(times, m.position, m.quaternion, m.twist, m.accel if kind == 'quintic' else None)
    path = manipulator.sample_path(DEFAULT_PROJECTION_TOLERANCE if projected else None)
    message = SerializedJointState(list(manipulator.names))

    def work(k):
        path.sample(trajectory, (k % 9000) * 1e-3, projected)
        path.solve_into(message.position, message.velocity, message.effort)
        message.serialized(k)
    return work


def work_timer(rate_hz, seconds, priority):
    """Child mode: the machine's baseline for the node's compute. The same tick_work, timed (perf_counter) in the
    callback of a bare rclpy timer at rate_hz (EventsExecutor, the node's; scheduled as bare_timer) and in a hot
    loop; prints both."""
    import rclpy
    from pm_dynamics.ros.scheduling import use_fifo
    from rclpy.experimental import EventsExecutor
    from rclpy.task import Future
    work, durations = tick_work(), []

    def callback():
        began = time.perf_counter()
        work(len(durations))
        durations.append(time.perf_counter() - began)
    rclpy.init()
    use_fifo(priority)
    node = rclpy.create_node('bench_work_timer')
    node.create_timer(1.0 / rate_hz, callback)
    executor, never = EventsExecutor(), Future()
    executor.add_node(node)
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        executor.spin_until_future_complete(never, timeout_sec=0.1)
    executor.shutdown()
    node.destroy_node()
    rclpy.shutdown()
    timed = np.array(durations[20:]) * 1e6
    hot = []
    for k in range(2000):
        began = time.perf_counter()
        work(k)
        hot.append(time.perf_counter() - began)
    print(json.dumps({'timer_p50': float(np.percentile(timed, 50)), 'timer_p99': float(np.percentile(timed, 99)),
                      'hot_p50': float(np.percentile(hot, 50) * 1e6), 'hot_p99': float(np.percentile(hot, 99) * 1e6)}))


def period_statistics(stamps_ns):
    periods = np.diff(stamps_ns) * 1e-6
    return {'rate': (len(stamps_ns) - 1) / ((stamps_ns[-1] - stamps_ns[0]) * 1e-9),
            'period_p50': float(np.percentile(periods, 50)), 'period_p99': float(np.percentile(periods, 99))}


def run_bare_timer(rate_hz, seconds, domain, executor_name, priority):
    """A bare timer child (executor_name: one of EXECUTORS, or 'work': work_timer) at the node's thread_priority;
    its printed figures."""
    from ros_helpers import ros_environment
    mode = ['--work-timer', str(rate_hz), str(seconds), str(priority)] if executor_name == 'work' else [
        '--bare-timer', str(rate_hz), str(seconds), executor_name, str(priority)]
    out = subprocess.run([sys.executable, __file__] + mode, capture_output=True, text=True,
                         env=ros_environment(domain), check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def process_cpu_seconds(pid):
    """User + system CPU time of a process, all its threads (/proc/<pid>/stat)."""
    fields = Path(f'/proc/{pid}/stat').read_text().rsplit(')', 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf('SC_CLK_TCK')


def largest_interval_ms(stamps_ns):
    return float(np.diff(stamps_ns).max()) * 1e-6 if len(stamps_ns) > 1 else float('nan')


class Recorder:
    """The node's efforts as this process receives them, kept serialized (a raw subscription, so that recording them
    costs this process little beside the node) and decoded when looked at."""

    def __init__(self, client, topic):
        from rclpy.qos import QoSProfile
        from sensor_msgs.msg import JointState
        self.client, self.raw, self.decoded = client, [], []
        client.node.create_subscription(JointState, topic, lambda data: self.raw.append(data),
                                        QoSProfile(depth=100_000), raw=True)

    def __len__(self):
        return len(self.raw)

    def _decode(self):
        from rclpy.serialization import deserialize_message
        from sensor_msgs.msg import JointState
        from pm_dynamics.ros.conversions import time_ns
        for data in self.raw[len(self.decoded):]:
            msg = deserialize_message(data, JointState)
            self.decoded.append((time_ns(msg.header.stamp), tuple(msg.effort)))

    def stamps(self, since=0):
        self._decode()
        return np.array([stamp for stamp, _ in self.decoded[since:]], dtype=np.int64)

    def forces(self, since=0):
        self._decode()
        return np.array([forces for _, forces in self.decoded[since:]])

    def first_reflecting(self, since, expected_forces):
        """Stamp of the first efforts from index `since` on whose forces are expected_forces(stamps) (to 1 mN: each
        message's efforts differ from the last one's by newtons)."""
        stamps, forces = self.stamps(since), self.forces(since)
        ok = np.all(np.abs(forces - expected_forces(stamps)) < 1e-3, axis=1)
        assert ok.any(), 'no efforts follow the new trajectory'
        return int(stamps[np.argmax(ok)])


def light_client(domain):
    """A test client spinning on the EventsExecutor (less CPU taken from the node on a small machine)."""
    from rclpy.experimental import EventsExecutor
    from ros_helpers import Client
    client = Client(domain)
    client.executor.shutdown()
    client.executor = EventsExecutor(context=client.context)
    client.executor.add_node(client.node)
    return client


def paper_forces(manipulator, stamps, start_ns, end=10.0):
    """The efforts (the node's effort_output: manipulator.efforts_of) of solve() of the paper's analytic motion
    (periodic) at the stamps, for a trajectory of it from its start to `end` s (outside: the first or last pose at
    rest)."""
    from pm_dynamics.motion import paper_example
    t = (stamps - start_ns) * 1e-9
    motion = paper_example.motion(np.clip(t, 0.0, end))
    moving = ((t >= 0.0) & (t <= end))[:, None]
    return manipulator.efforts_of(manipulator.solve(motion.position, motion.quaternion, motion.twist * moving,
                                                    motion.accel * moving))


def trajectory(manipulator, points, k, now_ns):
    """The k-th message of `points` points and expected_forces(stamps) of its efforts: a set-point (points = 1) at
    a pose of the paper's motion, or its motion in `points` points (100 Hz up to 1 001 points, the paper's; 1 kHz
    beyond), started 1 .. 3 s ago (so that the efforts of each message differ from those of the one before)."""
    from pm_dynamics.motion import paper_example
    from pm_dynamics.ros.conversions import trajectory_message
    from pm_dynamics.ros.demo_publisher import paper_trajectory_message
    if points == 1:
        motion = paper_example.motion(np.array([1.0 + 0.37 * k]))
        forces = manipulator.efforts_of(manipulator.solve(motion.position[0], motion.quaternion[0], motion.twist[0],
                                                          motion.accel[0]))
        msg = trajectory_message([0.0], motion.position, motion.quaternion, motion.twist, motion.accel)
        return msg, lambda stamps: np.tile(forces, (len(stamps), 1))
    stamp, rate = now_ns - int((1.0 + 0.37 * k) * 1e9), 100.0 if points <= 1001 else 1000.0
    msg = paper_trajectory_message(rate_hz=rate, stamp_ns=stamp, end=(points - 1) / rate)
    return msg, lambda stamps: paper_forces(manipulator, stamps, stamp, (points - 1) / rate)


def intake(session, msg, expected_forces):
    """Publish msg (serialized beforehand); returns (node-side take -> first efforts ms, largest interval between
    efforts stamps from publishing to 50 ms after its first efforts, the same over the 0.3 s before)."""
    from rclpy.serialization import serialize_message
    from ros_helpers import diagnostic_values
    client, recorder, publisher, diagnostics = session
    data = serialize_message(msg)
    client.spin_for(0.5)
    accepted = int(diagnostic_values(diagnostics[-1][1])['accepted trajectories'])
    since, published = len(recorder), client.now_ns()
    publisher.publish(data)
    # This process only records while the node takes the message in (it would take CPU from it otherwise).
    client.spin_until(lambda: int(diagnostic_values(diagnostics[-1][1])['accepted trajectories']) > accepted, 60.0,
                      'the node to take the trajectory in')
    client.spin_for(0.1)
    node_side = float(diagnostic_values(diagnostics[-1][1])['trajectory arrival to first efforts (ms)'])
    taken = recorder.first_reflecting(since, expected_forces)
    stamps = recorder.stamps()
    around = stamps[(stamps >= published) & (stamps <= taken + 50_000_000)]
    quiet = stamps[(stamps >= published - 300_000_000) & (stamps < published)]
    return node_side, largest_interval_ms(np.concatenate([[published], around])), largest_interval_ms(quiet)


def stream_paper_motion(client, rate_hz):
    """A timer of `client` publishing the paper's (periodic) motion at its clock's time as ~/pose, ~/twist, ~/accel."""
    from geometry_msgs.msg import AccelStamped, PoseStamped, TwistStamped
    from pm_dynamics.motion import paper_example
    from pm_dynamics.ros.conversions import stamp
    publishers = [client.node.create_publisher(kind, f'/pm_dynamics/{name}', 10) for kind, name in
                  ((TwistStamped, 'twist'), (AccelStamped, 'accel'), (PoseStamped, 'pose'))]
    messages = TwistStamped(), AccelStamped(), PoseStamped()
    for msg in messages:
        msg.header.frame_id = 'base'

    def publish():
        now = client.now_ns()
        m = paper_example.motion(np.array([now * 1e-9 % paper_example.DURATION]))
        for msg, values in zip(messages[:2], (m.twist[0], m.accel[0])):
            part = msg.twist if isinstance(msg, TwistStamped) else msg.accel
            (part.linear.x, part.linear.y, part.linear.z, part.angular.x, part.angular.y,
             part.angular.z) = values.tolist()
        pose = messages[2].pose
        pose.position.x, pose.position.y, pose.position.z = m.position[0].tolist()
        o = pose.orientation
        o.x, o.y, o.z, o.w = m.quaternion[0].tolist()
        for msg in messages:
            msg.header.stamp = stamp(now)
        for publisher, msg in zip(publishers, messages):
            publisher.publish(msg)
    client.spin_until(lambda: all(p.get_subscription_count() for p in publishers), 15.0, 'the stream subscriptions')
    client.node.create_timer(1.0 / rate_hz, publish)


def bench_manipulator(params_file, node_params):
    """(the Manipulator of the node's file with `efforts_of`: the function of a SolveResult giving the node's
    efforts, the node's effort_output)."""
    from pm_dynamics import Manipulator
    from pm_dynamics.ros.tick import efforts_of
    manipulator = Manipulator.from_yaml(params_file)
    output = node_setting(manipulator, node_params, 'effort_output')
    manipulator.efforts_of = efforts_of(output)
    return manipulator, output


def node_setting(manipulator, node_params, name):
    """The node's setting `name` with the parameter file `manipulator` was read from and these NAME:=VALUE rules:
    the last rule for it (its value read as YAML, as rcl reads -p values), else the file's (or its default)."""
    import yaml
    value = manipulator.configuration.settings[name]
    for param in node_params:
        key, _, text = param.partition(':=')
        value = yaml.safe_load(text) if key == name else value
    return value


def paper_message(kind, stamp_ns):
    """The paper's 100 Hz trajectory: 'quintic' (poses, twists, accelerations) or 'cubic' (poses and twists)."""
    from pm_dynamics.ros.demo_publisher import paper_trajectory_message
    msg = paper_trajectory_message(stamp_ns=stamp_ns)
    if kind == 'cubic':
        for point in msg.points:
            point.accelerations = []
    return msg


def params_without_independent_coordinates(directory):
    """The shipped paper's parameter file without independent_coordinates (its input then taken as sent)."""
    import yaml
    from ros_helpers import CONFIG
    document = yaml.safe_load((CONFIG / 'up_spr_spu.yaml').read_text())
    del document['pm_dynamics']['ros__parameters']['independent_coordinates']
    path = Path(directory) / 'up_spr_spu_full_motion.yaml'
    path.write_text(yaml.safe_dump(document))
    return path


def run_node(rate_hz, seconds, domain, point_counts, repeats, stream_rate=None, node_params=(), params_file=None,
             kind='quintic', node_env=None):
    from diagnostic_msgs.msg import DiagnosticArray
    from trajectory_msgs.msg import MultiDOFJointTrajectory

    from ros_helpers import CONFIG, diagnostic_values, node_process

    args = ['-p', f'rate_hz:={float(rate_hz)}', '-p', f'diagnostics_period:={DIAGNOSTICS_PERIOD}']
    for param in node_params:
        args += ['-p', param]
    params_file = params_file or CONFIG / 'up_spr_spu.yaml'
    manipulator, _ = bench_manipulator(params_file, node_params)
    with (node_process(domain, params_file=params_file, ros_args=args, env=node_env) as node,
          light_client(domain) as client):
        recorder = Recorder(client, '/pm_dynamics/efforts')
        diagnostics = client.record(DiagnosticArray, '/diagnostics')
        publisher = client.node.create_publisher(MultiDOFJointTrajectory, '/pm_dynamics/trajectory', 10)
        start = client.now_ns()
        if stream_rate:
            stream_paper_motion(client, stream_rate)
        else:
            client.publish_when_matched(publisher, paper_message(kind, start))
        client.spin_until(lambda: len(recorder), 10.0, 'efforts')
        client.spin_for(0.5)
        cpu, since, seen = process_cpu_seconds(node.process.pid), len(recorder), len(diagnostics)
        client.spin_for(seconds)
        cpu = process_cpu_seconds(node.process.pid) - cpu
        steady = recorder.stamps(since)
        ticks = period_statistics(steady)
        ticks['cpu_per_tick_us'] = cpu / steady.size * 1e6
        windows = [diagnostic_values(m) for _, m in diagnostics[seen + 1:]]
        compute = {}
        for name in ('compute',) + PARTS:
            p50 = [float(w[f'{name} time p50 (ms)']) for w in windows]
            p99 = [float(w[f'{name} time p99 (ms)']) for w in windows]
            compute[name] = (statistics.median(p50), statistics.median(p99), max(p99))
        failed = windows[-1]['failed ticks']
        ticks['scheduling'] = windows[-1]['tick thread scheduling']

        session = (client, recorder, publisher, diagnostics)
        arrivals = {}
        for points in [] if stream_rate else [1] + list(point_counts):
            for k in range(repeats):
                msg, expected = trajectory(manipulator, points, k, client.now_ns())
                arrivals.setdefault(points, []).append(intake(session, msg, expected))
        assert node.stop() == 0, node.output()
    return ticks, compute, failed, arrivals


def main():
    parser = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    parser.add_argument('--seconds', type=float, default=6.0, help='steady-state measurement per run (s)')
    parser.add_argument('--rates', type=float, nargs='+', default=[500.0, 1000.0])
    parser.add_argument('--points', type=int, nargs='+', default=[1001, 10_000], help='trajectory sizes taken in')
    parser.add_argument('--repeats', type=int, default=3, help='messages of each size')
    parser.add_argument('--stream-rate', type=float, help='follow a pose stream at this rate (Hz) instead')
    parser.add_argument('--node-param', action='append', default=[], metavar='NAME:=VALUE',
                        help='a parameter of the node (repeated)')
    parser.add_argument('--params', type=Path, help='the node\'s parameter file (default config/up_spr_spu.yaml)')
    parser.add_argument('--projection', action='store_true',
                        help='measure the projection of a lower-mobility mechanism\'s input instead (docstring)')
    parser.add_argument('--fastdds-profile', type=Path, metavar='FILE',
                        help='run each rate\'s node also with this Fast DDS XML profile (docstring)')
    parser.add_argument('--compare-param', metavar='NAME:=VALUE',
                        help='run each rate\'s node also with this parameter (docstring)')
    parser.add_argument('--bare-timer', nargs=4, metavar=('RATE', 'SECONDS', 'EXECUTOR', 'PRIORITY'),
                        help=argparse.SUPPRESS)
    parser.add_argument('--work-timer', nargs=3, metavar=('RATE', 'SECONDS', 'PRIORITY'), help=argparse.SUPPRESS)
    options = parser.parse_args()
    if options.bare_timer:
        rate, seconds, executor, priority = options.bare_timer
        return bare_timer(float(rate), float(seconds), executor, int(priority))
    if options.work_timer:
        rate, seconds, priority = options.work_timer
        return work_timer(float(rate), float(seconds), int(priority))

    if options.projection:
        return projection_runs(options)
    from ros_helpers import CONFIG, unique_domain_id
    params_file = options.params or CONFIG / 'up_spr_spu.yaml'
    manipulator, output = bench_manipulator(params_file, options.node_param)
    following = (f'a {options.stream_rate:g} Hz stream of the paper\'s motion (~/pose, ~/twist, ~/accel)'
                 if options.stream_rate else 'the paper\'s 100 Hz trajectory')
    print(f'pm_dynamics_node benchmark: {params_file.name}, solver backend {manipulator.backend}, efforts {output}, '
          f'following {following}; {os.cpu_count()} CPUs; {options.seconds:g} s per run'
          + (f'; node parameters {" ".join(options.node_param)}' if options.node_param else ''))
    for rate in options.rates:
        domain = unique_domain_id()
        for label, node_env, node_params in variants(options):
            priority = node_setting(manipulator, node_params, 'thread_priority')
            bare = {name: run_bare_timer(rate, options.seconds, domain, name, priority)
                    for name in EXECUTORS + ('work',)}
            run = run_node(rate, options.seconds, domain, options.points, options.repeats, options.stream_rate,
                           node_params, params_file, node_env=node_env)
            print_node_run(rate, label, bare, *run)
    return 0


def variants(options):
    """(label, the node's environment, its parameters) of each node run at one rate: the one run asked for, or with
    --fastdds-profile / --compare-param four alternating runs, without and with it."""
    if options.fastdds_profile:
        profile = options.fastdds_profile.resolve()
        return [(' (node without a Fast DDS profile)', None, options.node_param),
                (f' (node with Fast DDS profile {profile.name})', {'FASTRTPS_DEFAULT_PROFILES_FILE': str(profile)},
                 options.node_param)] * 2
    if options.compare_param:
        return [(' (as given)', None, options.node_param),
                (f' (with {options.compare_param})', None, options.node_param + [options.compare_param])] * 2
    return [('', None, options.node_param)]


def print_node_run(rate, label, bare, ticks, compute, failed, arrivals):
    """The figures of one node run at `rate` beside the bare timers'."""
    events = bare['EventsExecutor']
    print(f'\nrate_hz {rate:g}{label}; ticks {ticks["scheduling"]} (bare timers: {events["scheduling"]})')
    print(f'  achieved tick rate   bare timer: {events["rate"]:.1f} Hz (EventsExecutor), '
          f'{bare["SingleThreadedExecutor"]["rate"]:.1f} Hz (SingleThreadedExecutor); node {ticks["rate"]:.1f} Hz '
          f'({100 * ticks["rate"] / events["rate"]:.1f} % of the EventsExecutor timer)')
    print(f'  tick period p50/p99  bare timer (EventsExecutor) {events["period_p50"]:.3f}/'
          f'{events["period_p99"]:.3f} ms; node {ticks["period_p50"]:.3f}/{ticks["period_p99"]:.3f} ms')
    print(f'  CPU per tick         bare timer: {events["cpu_per_tick_us"]:.0f} us (EventsExecutor), '
          f'{bare["SingleThreadedExecutor"]["cpu_per_tick_us"]:.0f} us (SingleThreadedExecutor); '
          f'node {ticks["cpu_per_tick_us"]:.0f} us (all threads)')
    p50, p99, worst = compute['compute']
    print(f'  compute per tick     p50 {p50 * 1e3:6.1f} us  p99 {p99 * 1e3:6.1f} us (worst window '
          f'{worst * 1e3:.1f}); failed ticks {failed}')
    for name in PARTS:
        part50, part99, _ = compute[name]
        print(f'    {name:18s} p50 {part50 * 1e3:6.1f} us  p99 {part99 * 1e3:6.1f} us  '
              f'({100 * part50 / p50:.0f} % of the compute p50)')
    work = bare['work']
    print(f'  machine baseline     the tick\'s library work of the paper config (sampling + projection + solve + '
          f'message fill, no ROS): {work["hot_p50"]:.1f} / {work["hot_p99"]:.1f} us p50/p99 in a hot loop, '
          f'{work["timer_p50"]:.1f} / {work["timer_p99"]:.1f} us in a bare {rate:g} Hz timer\'s callback (woken '
          'from an idle wait)')
    if arrivals:
        print('  trajectory intake    take -> first efforts (node) median (max); largest interval between efforts '
              'from publishing to 50 ms after its first efforts, max over messages (quiet: in the 0.3 s before)')
    for points, values in arrivals.items():
        node_side, gap, quiet = zip(*values)
        label = 'set-point' if points == 1 else f'{points} points'
        print(f'    {label:18s} {statistics.median(node_side):7.1f} ms ({max(node_side):7.1f}); '
              f'largest interval {max(gap):6.2f} ms (quiet {max(quiet):6.2f} ms)')


def tick_calls_in_process(kind, projected, ticks=4000):
    """The tick's own calls in this process, without ROS (us per tick, median of 5 rounds): tick_work of the paper's
    `kind` trajectory along its first 4 s at 1 kHz."""
    work, rounds = tick_work(kind, projected), []
    for _ in range(5):
        began = time.perf_counter()
        for k in range(ticks):
            work(k)
        rounds.append((time.perf_counter() - began) / ticks * 1e6)
    return statistics.median(rounds)


def projection_runs(options):
    """--projection: per rate, the node without projection (baseline), then projecting a quintic and a cubic."""
    import tempfile

    from pm_dynamics import Manipulator
    from ros_helpers import CONFIG, unique_domain_id
    backend = Manipulator.from_yaml(CONFIG / 'up_spr_spu.yaml').backend
    print(f'pm_dynamics_node benchmark, projection: paper example (UP+SPR+SPU), solver backend {backend}, the paper\'s '
          f'100 Hz trajectory; {os.cpu_count()} CPUs; {options.seconds:g} s per run (compute parts: median over the '
          f'{DIAGNOSTICS_PERIOD:g} s diagnostics windows of their p50 / p99)')
    alone = {(kind, projected): tick_calls_in_process(kind, projected)
             for kind, projected in (('quintic', False), ('quintic', True), ('cubic', True))}
    print(f'  in this process, without ROS, the tick\'s SamplePath: sample (+ projection) + solve + fill per tick: '
          f'quintic {alone["quintic", False]:.1f} us, projected {alone["quintic", True]:.1f} us; cubic projected '
          f'{alone["cubic", True]:.1f} us')
    with tempfile.TemporaryDirectory() as directory:
        full_motion = params_without_independent_coordinates(directory)
        runs = [('no projection, quintic', full_motion, 'quintic'), ('projected, quintic', None, 'quintic'),
                ('projected, cubic', None, 'cubic')]
        for rate in options.rates:
            print(f'\nrate_hz {rate:g}\n  {"run":24s} {"rate Hz":>8s} {"CPU/tick":>9s} {"compute p50/p99":>16s} '
                  f'{"sampling p50/p99":>17s} {"solve p50/p99":>14s}  failed ticks')
            baseline = None
            for label, params_file, kind in runs:
                ticks, compute, failed, _ = run_node(rate, options.seconds, unique_domain_id(), [], 0,
                                                     node_params=options.node_param, params_file=params_file,
                                                     kind=kind)
                (c50, c99, _), (s50, s99, _), (v50, v99, _) = (compute[name] for name in ('compute', 'sampling',
                                                                                           'solve'))
                # (sampling + solve against the baseline's is the projection's cost.)
                baseline = baseline or (c50, s50 + v50)
                print(f'  {label:24s} {ticks["rate"]:8.1f} {ticks["cpu_per_tick_us"]:6.0f} us {c50 * 1e3:7.1f}/'
                      f'{c99 * 1e3:5.1f} us {s50 * 1e3:8.1f}/{s99 * 1e3:5.1f} us {v50 * 1e3:6.1f}/{v99 * 1e3:5.1f} us'
                      f'  {failed}' + ('' if label.startswith('no') else
                                       f'   (vs no projection: sampling + solve p50 '
                                       f'{(s50 + v50 - baseline[1]) * 1e3:+.1f} us, compute p50 '
                                       f'{(c50 - baseline[0]) * 1e3:+.1f} us)'))
    return 0


if __name__ == '__main__':
    sys.exit(main())
