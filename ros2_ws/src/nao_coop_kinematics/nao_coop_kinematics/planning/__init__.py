"""The kinematics node's policies: reference paths, their timeline, goals, crossings and recovery."""
