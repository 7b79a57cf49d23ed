"""The per-tick messages serialized by hand (pm_dynamics.ros.efforts_cdr) against rclpy's serialize_message of the same
message object: byte for byte, except the padding (rclpy leaves there whatever its buffer held; ours is zeros), and
read back by rclpy's deserializer. Names of every length modulo 4 and 8 (every alignment of what follows them),
several joint counts, stamps negative, zero, huge."""

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from sensor_msgs.msg import JointState
from std_msgs.msg import Float64MultiArray, MultiArrayDimension

from pm_dynamics.ros.conversions import time_ns
from pm_dynamics.ros.efforts_cdr import SerializedFloat64Array, SerializedJointState

rng = np.random.default_rng(11)
NAMES = {'none': [], '1 joint': ['a'], '3 joints': ['l1', 'l2', 'l3'], '6 joints': [f'leg{i}' for i in range(1, 7)],
         'odd lengths': ['abc', 'd', 'efghijk', 'lm', 'nopqr'], 'utf-8': ['bein_ä', 'x'],
         'long': ['a' * 37, 'b' * 64]}
STAMPS = [0, 1, 999_999_999, 1_712_345_678_901_234_567, -1, -1_500_000_000, -(2 ** 31) * 10 ** 9,
          (2 ** 31 - 1) * 10 ** 9 + 999_999_999]
FRAMES = ['', 'b', 'base', 'base_lin']


def stamped(msg, stamp_ns):
    msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(stamp_ns, 1_000_000_000)
    return msg


def same_but_padding(ours, padding, theirs, empty=False):
    """Our bytes equal rclpy's everywhere but at our padding, which is zeros and shorter than 8 bytes each. `empty`:
    the message has an empty float64[], after which rclpy's bytes go on (its length is computed as if the array were
    aligned: garbage bytes that its deserializer never reads)."""
    assert len(ours) == len(theirs) or empty and len(ours) < len(theirs) <= len(ours) + 8 * 3
    theirs = theirs[:len(ours)]
    free = np.ones(len(ours), dtype=bool)
    for offset, size in padding:
        assert 0 < size < 8 and ours[offset:offset + size] == bytes(size)
        free[offset:offset + size] = False
    mine, rclpy = np.frombuffer(ours, np.uint8), np.frombuffer(theirs, np.uint8)
    differ = np.flatnonzero((mine != rclpy) & free)
    assert differ.size == 0, f'bytes {differ.tolist()} differ: ours {ours.hex()} rclpy {theirs.hex()}'


@pytest.mark.parametrize('frame_id', FRAMES)
@pytest.mark.parametrize('joints', NAMES)
def test_joint_state_bytes_are_rclpys(joints, frame_id):
    names = NAMES[joints]
    serialized = SerializedJointState(names, frame_id)
    for stamp_ns in STAMPS:               # one template refilled: what every tick does
        values = [rng.normal(scale=10.0 ** rng.integers(-3, 6), size=len(names)).tolist() for _ in range(3)]
        ours = serialized.fill(stamp_ns, *values)
        msg = stamped(JointState(name=names, position=values[0], velocity=values[1], effort=values[2]), stamp_ns)
        msg.header.frame_id = frame_id
        same_but_padding(ours, serialized.padding, serialize_message(msg), empty=not names)
        back = deserialize_message(ours, JointState)
        assert time_ns(back.header.stamp) == stamp_ns and back.header.frame_id == frame_id and back.name == names
        assert [list(back.position), list(back.velocity), list(back.effort)] == values


def test_special_values_are_carried_bit_for_bit():
    """(The tick refuses non-finite values before it packs them; the encoding itself is not what refuses them.)"""
    serialized = SerializedJointState(['a', 'bc'])
    values = [[-0.0, 5e-324], [1.7976931348623157e308, -2.2250738585072014e-308], [np.inf, -np.inf]]
    back = deserialize_message(serialized.fill(3, *values), JointState)
    assert [list(back.position), list(back.velocity), list(back.effort)] == values
    assert np.signbit(back.position[0])


def test_a_stamp_beyond_int32_seconds_is_refused():
    serialized = SerializedJointState(['a'])
    with pytest.raises(Exception):
        serialized.fill(2 ** 31 * 10 ** 9, [0.0], [0.0], [0.0])
    with pytest.raises(Exception):
        serialized.fill(-(2 ** 31) * 10 ** 9 - 1, [0.0], [0.0], [0.0])


@pytest.mark.parametrize('label', ['actuators', '', 'ab', 'abc', 'abcd'])
@pytest.mark.parametrize('count', [0, 1, 3, 6, 7])
def test_command_bytes_are_rclpys(count, label):
    serialized = SerializedFloat64Array(count, label)
    for _ in range(3):
        values = rng.normal(scale=1e3, size=count).tolist()
        ours = serialized.fill(values)
        msg = Float64MultiArray(data=values)
        msg.layout.dim = [MultiArrayDimension(label=label, size=count, stride=count)]
        same_but_padding(ours, serialized.padding, serialize_message(msg), empty=not count)
        back = deserialize_message(ours, Float64MultiArray)
        assert list(back.data) == values and back.layout.data_offset == 0
        assert [(d.label, d.size, d.stride) for d in back.layout.dim] == [(label, count, count)]


@pytest.mark.parametrize('joints', ['3 joints', 'odd lengths', 'utf-8'])
def test_values_written_into_the_arrays_views_are_what_serialized_sends(joints):
    """The tick's straight path: the kernel writes into `position`, `velocity`, `effort` (views of the message's
    bytes), then `serialized` stamps the message; the bytes read back as those values."""
    names = NAMES[joints]
    serialized = SerializedJointState(names, 'base')
    for stamp_ns in STAMPS[:4]:
        values = [rng.normal(size=len(names)) for _ in range(3)]
        for view, value in zip((serialized.position, serialized.velocity, serialized.effort), values):
            view[:] = value                      # as a C function writes into a buffer
        back = deserialize_message(serialized.serialized(stamp_ns), JointState)
        assert time_ns(back.header.stamp) == stamp_ns and back.name == names
        assert [list(back.position), list(back.velocity), list(back.effort)] == [v.tolist() for v in values]
    with pytest.raises(BufferError):
        serialized.data.extend(b'\0')            # the views hold the message's layout in place
