"""Switch the actuation scheme of a running suite from Python (rclpy), as a lab's script would.

Run the suite first (make demo, or the nodes of README.md), then: python examples/switch_scheme_client.py 41
"""

import sys

import rclpy
from rclpy.node import Node

from nao_coop_msgs.srv import SetScheme

rclpy.init()
node = Node("switch_scheme_client")
client = node.create_client(SetScheme, "scheme_manager/set_scheme")
if not client.wait_for_service(timeout_sec=10.0):
    print("no scheme manager on this ROS domain")
    sys.exit(1)

request = SetScheme.Request(
    scheme=sys.argv[1] if len(sys.argv) > 1 else "41",
    strictness=SetScheme.Request.STRICT,  # refuse a pose near a singularity
    activate_asap=True,
)  # switch at the next control cycle
future = client.call_async(request)
rclpy.spin_until_future_complete(node, future, timeout_sec=30.0)
response = future.result()
print(f"ok: {response.ok}; {response.message}; active: {response.active.mask} (no. {response.active.paper_number})")
node.destroy_node()
rclpy.shutdown()
sys.exit(0 if response.ok else 1)
