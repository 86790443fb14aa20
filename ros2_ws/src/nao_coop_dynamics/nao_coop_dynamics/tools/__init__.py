"""Operating the suite without ros2cli (the PyPI set-up): ``nao-coop run``, ``set-scheme``
and ``watch``. ROS side: these talk to the running graph."""
