# nao-coop environment: source me (". setup.bash") from bash after "make setup".
# Activates the venv and the colcon overlay, with the variables that the ROS 2
# wheels need (docs/ros2-from-pypi.md, fix 2), and keeps DDS on this machine
# unless you open it (docs/reliability.md, "Who may command the arms").
_nao_coop_root="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ ! -f "$_nao_coop_root/.venv/bin/activate" ]; then
    echo "nao-coop: no .venv in $_nao_coop_root; run 'make setup' first" >&2
    return 1 2>/dev/null || exit 1
fi
# shellcheck disable=SC1091
. "$_nao_coop_root/.venv/bin/activate"
# The wheels install share/ and lib/ under the venv root: make them a prefix.
case ":${AMENT_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export AMENT_PREFIX_PATH="$VIRTUAL_ENV${AMENT_PREFIX_PATH:+:$AMENT_PREFIX_PATH}";; esac
case ":${CMAKE_PREFIX_PATH:-}:" in *":$VIRTUAL_ENV:"*) ;; *)
    export CMAKE_PREFIX_PATH="$VIRTUAL_ENV${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}";; esac
# The cmeel wheels' prefix (example-robot-data among them) registers its packages in an ament
# index: a robot's package://example-robot-data/... meshes then resolve as in a ROS install
# (RViz, ament_index), last so that it never shadows a package of the workspace or the venv.
for _nao_coop_cmeel in "$VIRTUAL_ENV"/lib/python3*/site-packages/cmeel.prefix; do
    if [ -d "$_nao_coop_cmeel/share/ament_index" ]; then
        case ":${AMENT_PREFIX_PATH:-}:" in *":$_nao_coop_cmeel:"*) ;; *)
            export AMENT_PREFIX_PATH="${AMENT_PREFIX_PATH:+$AMENT_PREFIX_PATH:}$_nao_coop_cmeel";; esac
    fi
done
unset _nao_coop_cmeel
if [ -f "$_nao_coop_root/ros2_ws/install/setup.bash" ]; then
    # shellcheck disable=SC1091
    . "$_nao_coop_root/ros2_ws/install/setup.bash"
fi
export NAO_COOP_ROOT="$_nao_coop_root"
# DDS reachable from this machine only (Fast DDS 2.14 reads FASTRTPS_DEFAULT_PROFILES_FILE).
# A profile of your own wins, also under Fast DDS 3's name; NAO_COOP_DDS_PROFILE=none: no profile.
_nao_coop_profile="$_nao_coop_root/config/fastdds_localhost.xml"
if [ -z "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ] || [ "$FASTRTPS_DEFAULT_PROFILES_FILE" = "$_nao_coop_profile" ]; then
    if [ -n "${FASTDDS_DEFAULT_PROFILES_FILE:-}" ]; then
        export FASTRTPS_DEFAULT_PROFILES_FILE="$FASTDDS_DEFAULT_PROFILES_FILE"
    elif [ "${NAO_COOP_DDS_PROFILE:-}" = none ]; then
        unset FASTRTPS_DEFAULT_PROFILES_FILE  # (set but empty, Fast DDS would log an error)
    else
        export FASTRTPS_DEFAULT_PROFILES_FILE="$_nao_coop_profile"
    fi
fi
# Under a profile the profile decides: LOCALHOST would make rmw_fastrtps add a UDPv4 transport of
# its own, bound to every interface. Without one, discovery stays on this host unless set.
if [ -n "${FASTRTPS_DEFAULT_PROFILES_FILE:-}" ]; then
    export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-SYSTEM_DEFAULT}"
    if [ "$FASTRTPS_DEFAULT_PROFILES_FILE" = "$_nao_coop_profile" ] && { [ "$ROS_AUTOMATIC_DISCOVERY_RANGE" = LOCALHOST ] \
            || [ "${ROS_LOCALHOST_ONLY:-}" = 1 ]; }; then
        echo "nao-coop: LOCALHOST discovery (set in your environment) adds a transport on every interface;" \
             "unset it to keep DDS on loopback only (docs/reliability.md)" >&2
    fi
else
    export ROS_AUTOMATIC_DISCOVERY_RANGE="${ROS_AUTOMATIC_DISCOVERY_RANGE:-LOCALHOST}"
fi
export NAO_COOP_CONFIG="${NAO_COOP_CONFIG:-$_nao_coop_root/config}"
case ":$PATH:" in *":$_nao_coop_root/bin:"*) ;; *) export PATH="$_nao_coop_root/bin:$PATH";; esac
unset _nao_coop_root _nao_coop_profile
