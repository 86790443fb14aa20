# The replay node's parameters (nodes/replay.py), in generate_parameter_library's format.
replay:
  rate:
    type: double
    default_value: 1.0
    description: "time factor (2.0: twice as fast)"
    read_only: true
    validation:
      bounds<>: [0.001, 1000.0]
  # [""]: rclpy cannot type an empty array
  topics:
    type: string_array
    default_value: [""]
    description: "topics to play (empty: all)"
    read_only: true
  loop:
    type: bool
    default_value: false
    description: "start again at the end"
    read_only: true
  wait_for_subscribers:
    type: int
    default_value: 0
    description: "wait (up to 30 s) until every topic has this many subscribers"
    read_only: true
    validation:
      bounds<>: [0, 100]
