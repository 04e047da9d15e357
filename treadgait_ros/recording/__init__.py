"""rosbag2 MCAP bags: message definitions (typedefs), a crash-tolerant writer and reader. No ROS here."""
