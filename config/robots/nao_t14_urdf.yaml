# NAO T14's arms from a URDF: the project's own `nao-coop urdf` of the paper's model
# (config/nao_t14.yaml), made when read. Its census equals the paper model's (docs/robots.md).
# Joint values are NAO's angles; the right arm is first, as in the paper's masks.
name: nao_t14_urdf
description: NAO T14's arms, from the URDF of the paper's model
licence: the project's own (made from the paper's tables and NAO's published link data)
source:
  urdf: generated:nao_t14
  base: torso
  tips: [r_wrist, l_wrist]
grasp:
  object: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
  second: initial
object:
  mass: 0.2
  com: [0.0, 0.0, 0.0]
  inertia: [2.0e-4, 0.0, 0.0, 2.0e-4, 0.0, 2.0e-4]
length_scale: 0.1
