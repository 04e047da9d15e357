"""Belt-speed protocols: a schedule of stages (schedule) and its clock (clock). No ROS here."""
