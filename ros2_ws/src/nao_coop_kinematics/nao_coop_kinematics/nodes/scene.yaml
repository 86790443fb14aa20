# The scene node's parameters (nodes/scene.py), in generate_parameter_library's format;
# `__include` takes shared ones from shared.yaml (runtime/parameter_schema.py).
scene:
  rate:
    type: double
    default_value: 30.0
    description: "marker publishing rate, steady time [Hz]"
    read_only: true
    validation:
      bounds<>: [0.1, 200.0]
  batch_inputs:
    type: bool
    default_value: true
    description: "take the inputs when publishing, the newest of each; false: at each message"
    read_only: true
  singularity_margin:
    type: double
    default_value: 1.0e-2
    description: "sigma_min of J_s,dep below which the margin is shown as singular"
    read_only: true
    validation:
      bounds<>: [0.0, 1.0]
  __include:
    - robot
    - niceness
    - realtime_priority
    - executor
    - grasp_nao
    - object_mass
    - object_sides
    # the kinematics node publishes it in the suite; on its own (a replayed bag) this one can
    - publish_robot_description: {default_value: false}
