# nao-coop environment: source me (". setup.bash") from bash after "make setup".
# Activates the venv and the colcon overlay, with the variables that the ROS 2
# wheels need (shared/notes/ros2-from-pypi.md, fix 2).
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
if [ -f "$_nao_coop_root/ros2_ws/install/setup.bash" ]; then
    # shellcheck disable=SC1091
    . "$_nao_coop_root/ros2_ws/install/setup.bash"
fi
export NAO_COOP_ROOT="$_nao_coop_root"
export NAO_COOP_CONFIG="${NAO_COOP_CONFIG:-$_nao_coop_root/config}"
case ":$PATH:" in *":$_nao_coop_root/bin:"*) ;; *) export PATH="$_nao_coop_root/bin:$PATH";; esac
unset _nao_coop_root
