"""The ROS 2 side of pm_dynamics: the only modules that import rclpy and ROS messages.

node.py is the pm_dynamics_node executable, demo_publisher.py the paper's demo trajectory publisher;
conversions.py turns messages into numpy arrays and back, parameters.py declares and checks the node's parameters.
"""
