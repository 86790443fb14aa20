# The recorder's parameters (nodes/recorder.py), in generate_parameter_library's format;
# `__include` takes shared ones from nao_coop_kinematics/nodes/shared.yaml.
recorder:
  output:
    type: string
    default_value: ""
    description: "bag directory (default: bags/<name>_<time>)"
    read_only: true
  name:
    type: string
    default_value: run
    description: "bag name prefix when output is not given"
    read_only: true
  # no default_value: the node gives its SUITE_TYPES' topics
  topics:
    type: string_array
    description: "topics to record (relative names follow the namespace); default: the suite's topics"
    read_only: true
  # what a kill -9 loses is at most this plus a batch: 0.05 s keeps it under 0.1 s
  # (bench/bench_recorder.py: 84-86 ms lost, against up to 404 ms at 0.5 s, for 5 % more CPU)
  flush_period:
    type: double
    default_value: 0.05
    description: "chunk flush period [s]"
    read_only: true
    validation:
      bounds<>: [0.01, 10.0]
  __include:
    - niceness
    - realtime_priority
    - executor
    # at most 0.1 s: a reader's depth (1000) holds a batch at 5 kHz twice over
    - batch_period: {default_value: 0.05, validation: {bounds<>: [0.0, 0.1]}}
