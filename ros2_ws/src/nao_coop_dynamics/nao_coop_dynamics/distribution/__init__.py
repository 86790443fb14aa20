"""The k-motor torque distribution: the Python reference and its compiled twin."""
