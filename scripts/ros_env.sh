# Sourced by every script that may start rclpy: DDS stays on this machine (loopback only).
# ROS_DOMAIN_ID defaults to one derived from the process id, so parallel runs do not meet.
# If scripts/build_ros.sh has built install/, its interface packages (treadgait_msgs, tf2_msgs)
# become importable; treadgait_ros itself stays the editable working tree of .venv.
_here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
export FASTRTPS_DEFAULT_PROFILES_FILE="$_here/config/fastdds_loopback.xml"
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( ($$ % 100) + 100 ))}"
for _pkg in treadgait_msgs tf2_msgs; do
  [ -f "$_here/install/$_pkg/share/$_pkg/package.sh" ] || continue
  case ":${AMENT_PREFIX_PATH:-}:" in
    *":$_here/.venv:"*) ;;
    *) export AMENT_PREFIX_PATH="$_here/.venv${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}" ;;
  esac
  # colcon's package.sh reads variables that may be unset: let it, also under a caller's set -u
  case $- in *u*) _nounset=1; set +u ;; *) _nounset= ;; esac
  COLCON_CURRENT_PREFIX="$_here/install/$_pkg" . "$_here/install/$_pkg/share/$_pkg/package.sh"
  [ -z "$_nounset" ] || set -u
done
unset _pkg _here _nounset
