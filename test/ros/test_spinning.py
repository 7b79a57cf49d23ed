"""The one spin loop (pm_dynamics.ros.spinning), with a stand-in executor: it stops when done() says so, tears the
node down, and has frozen what was made before it (so that a full garbage collection never scans it during ticks)."""

import gc

import pytest

from pm_dynamics.ros import spinning


class Executor:
    """Records the garbage collector's frozen count at each spin step."""

    steps = []

    def __init__(self):
        self.shut = False

    def add_node(self, node):
        self.node = node

    def spin_until_future_complete(self, future, timeout_sec):
        Executor.steps.append(gc.get_freeze_count())

    def shutdown(self):
        self.shut = True


class Node:
    destroyed = False

    def destroy_node(self):
        self.destroyed = True


@pytest.fixture
def stand_ins(monkeypatch):
    monkeypatch.setattr(spinning, 'EventsExecutor', Executor)
    monkeypatch.setattr(spinning.rclpy, 'ok', lambda: True)
    monkeypatch.setattr(spinning.rclpy, 'try_shutdown', lambda: None)
    Executor.steps = []
    gc.unfreeze()
    yield
    gc.unfreeze()


def test_spin_freezes_what_was_made_before_it_and_stops_when_done(stand_ins):
    assert gc.get_freeze_count() == 0
    node = Node()
    spinning.spin(node, done=lambda: len(Executor.steps) == 3)
    assert len(Executor.steps) == 3 and min(Executor.steps) > 0
    assert node.destroyed
