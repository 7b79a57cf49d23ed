"""The node's per-tick messages serialized once and refilled in place (cdr.py's conventions): sensor_msgs/JointState
(~/efforts) and std_msgs/Float64MultiArray (effort_command_topic).

rclpy converts a Python message to C field by field on every publish (~70 us for a JointState of 3 joints, a third
of a 1 kHz tick); Publisher.publish takes the serialized bytes too. Every tick's message has the same layout (the
joints' names and count do not change), so it is written once and each tick only its stamp and its float64 arrays
are rewritten in place: the stamp by struct.pack_into, the arrays through numpy views of the message's bytes (which the
solver can write into directly: kernels.SamplePath.solve_into):

    JointState: Header {Time stamp {int32 sec, uint32 nanosec}, string frame_id}, string[] name,
                float64[] position, float64[] velocity, float64[] effort
    Float64MultiArray: MultiArrayLayout {MultiArrayDimension[] dim {string label, uint32 size, uint32 stride},
                       uint32 data_offset}, float64[] data
"""

import numpy as np

from .cdr import STAMP_OFFSET, Writer, pack_stamp


class SerializedJointState:
    """A JointState of the joints `names` (header.frame_id `frame_id`): its position, velocity and effort arrays are
    `position`, `velocity`, `effort`, float64 (n,) views of the message's bytes (write into them), its stamp set by
    `serialized`."""

    def __init__(self, names, frame_id=''):
        writer = Writer()
        writer.stamp()
        writer.string(frame_id)
        writer.pack('<I', 4, len(names))
        for name in names:
            writer.string(name)
        self.offsets = [writer.float64s(len(names)) for _ in range(3)]    # position, velocity, effort
        self.data, self.padding = writer.data, writer.padding
        self.position, self.velocity, self.effort = (np.frombuffer(self.data, '<f8', len(names), offset)
                                                     for offset in self.offsets)

    def serialized(self, stamp_ns):
        """The serialized message (bytes) stamped `stamp_ns` (int ns), with the arrays' current values."""
        pack_stamp(self.data, STAMP_OFFSET, stamp_ns)
        return bytes(self.data)

    def fill(self, stamp_ns, position, velocity, effort):
        """The serialized message stamped `stamp_ns` with these values (sequences of floats, one per joint)."""
        self.position[:], self.velocity[:], self.effort[:] = position, velocity, effort
        return self.serialized(stamp_ns)


class SerializedFloat64Array:
    """A Float64MultiArray of `count` values: one dimension (`label`, size = stride = count), data_offset 0; its data
    `values`, a float64 (count,) view of the message's bytes."""

    def __init__(self, count, label):
        writer = Writer()
        writer.pack('<I', 4, 1)
        writer.string(label)
        for value in (count, count, 0):              # size, stride, then the layout's data_offset
            writer.pack('<I', 4, value)
        self.offset = writer.float64s(count)
        self.data, self.padding = writer.data, writer.padding
        self.values = np.frombuffer(self.data, '<f8', count, self.offset)

    def fill(self, values):
        """The serialized message (bytes) with `values` (a sequence of `count` floats) as its data."""
        self.values[:] = values
        return bytes(self.data)
