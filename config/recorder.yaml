# Parameters of the recorder node (rail_adhesion/ros/nodes/recorder.py).
recorder:
  ros__parameters:
    output: ""                # rosbag2 directory to create (required); refused if it holds a bag
    scenario: ""              # scenario YAML stored in the bag (with its vehicle file), so that a
                              #   replay has the track database; "" = none
    topics:                   # topics to record (their types are fixed by the pipeline)
      - /wheelset/imu
      - /bogie/imu
      - /suspension/deflection
      - /train/position
      - /train/fix
      - /sim/ground_truth
      - /vehicle/axle_load
      - /adhesion/creep_forces
      - /estimator/identification  # the on-line suspension identification (one per block)
      - /adhesion/state
      - /adhesion/events
      - /diagnostics            # every node's health and fault counters
    producers: [simulator, estimator, detector]  # the bag is complete (and closed) once each of
                              #   these has finished and every message it announced has arrived;
                              #   [""] = record until SIGINT/SIGTERM
    end_idle_s: 10.0          # [s] once every producer has finished, close the bag when nothing has
                              #   arrived for this long even if announced messages are missing (lost
                              #   in transport: at real-time pace a consumer that falls more than
                              #   the queue depth behind loses messages), logging the shortfall per
                              #   topic; 0 = wait for every announced message
    chunk_size: 262144        # [bytes] MCAP chunk size; a chunk is the most a crash can lose
    compression: zstd         # zstd | lz4 | none
