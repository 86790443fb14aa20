"""The nodes' protocols without ROS: state machines driven by events, with time passed in
(the driver's command sequencing and start, the controller's reference buffer and edge reports).
The nodes convert messages and call these; a compiled twin must pass the same tables of cases."""
