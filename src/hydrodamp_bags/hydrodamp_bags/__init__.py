"""Bags: the suite's MCAP recordings - read, written, recovered, recorded from and played into ROS."""
