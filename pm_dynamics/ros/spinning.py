"""Running a node until it is stopped: the one place that decides what a clean stop is."""

import rclpy
from rclpy.executors import ExternalShutdownException


def spin(node, done=None):
    """Spin `node` until Ctrl-C / SIGTERM (rclpy shuts the context down) or, if given, until done() is true;
    then destroy it and shut rclpy down. Both ways are a clean stop."""
    try:
        if done is None:
            rclpy.spin(node)
        else:
            while rclpy.ok() and not done():
                rclpy.spin_once(node, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception:
        if rclpy.ok():
            raise
        # The signal shut the context down while a callback was publishing ('context is invalid'): a clean stop.
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
