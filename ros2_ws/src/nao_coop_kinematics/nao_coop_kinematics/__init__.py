"""nao-coop kinematics: the NAO dual-arm closed chain, its model and its analysis.

The numerical modules are pure (arrays in, arrays out, no I/O); files are read by
:mod:`nao_coop_kinematics.model.config_io`.
"""
