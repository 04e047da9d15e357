# Sourced by every script that may start rclpy: DDS stays on this machine (loopback only).
# ROS_DOMAIN_ID defaults to one derived from the process id, so parallel runs do not meet.
_here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export FASTRTPS_DEFAULT_PROFILES_FILE="$_here/config/fastdds_loopback.xml"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( ($$ % 100) + 100 ))}"
unset _here
