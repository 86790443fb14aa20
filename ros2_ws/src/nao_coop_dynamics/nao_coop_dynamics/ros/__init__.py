"""The dynamics package's own ROS helpers: the control path's messages straight into and from
their CDR bytes."""
