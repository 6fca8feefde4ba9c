"""Robotics tooling interop: missions as ROS 2 topics (MCAP bags, live Foxglove) and C_t
calibrated back from a bag."""
