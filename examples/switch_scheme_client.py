"""Switch the actuation scheme of a running suite from Python (rclpy), as a lab's script would.

Run the suite first: ``make demo`` prints the ROS domain it runs on ("ROS_DOMAIN_ID=NN"); give it
here, or export it. Then: python examples/switch_scheme_client.py [--domain NN] 41
"""

import argparse
import os
import sys

parser = argparse.ArgumentParser(description="switch the running suite's actuation scheme")
parser.add_argument("scheme", nargs="?", default="41", help="a mask, a Table 2 number or joint names (default 41)")
parser.add_argument("--domain", type=int, help="the suite's ROS_DOMAIN_ID (make demo prints it; default: the env's)")
args = parser.parse_args()
if args.domain is not None:
    if not 0 <= args.domain <= 232:
        parser.error(f"--domain must be a ROS domain, 0 to 232, got {args.domain}")
    os.environ["ROS_DOMAIN_ID"] = str(args.domain)  # before rclpy starts: DDS reads it once

import rclpy  # noqa: E402
from rclpy.node import Node  # noqa: E402

from nao_coop_msgs.srv import SetScheme  # noqa: E402

rclpy.init()
node = Node("switch_scheme_client")
client = node.create_client(SetScheme, "scheme_manager/set_scheme")
if not client.wait_for_service(timeout_sec=10.0):
    print(f"no scheme manager on ROS domain {os.environ.get('ROS_DOMAIN_ID', '0')} (make demo prints its domain)")
    sys.exit(1)

request = SetScheme.Request(
    scheme=args.scheme,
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
