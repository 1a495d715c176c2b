# Parameters of the replay node (rail_adhesion/ros/nodes/replay.py).
replay:
  ros__parameters:
    bag: ""                   # rosbag2 directory or .mcap file to replay (required)
    rate: 0.0                 # [-] 0: as fast as the graph allows without losing a message (paced
                              #   by the consumers' progress); > 0: the recorded timing scaled by
                              #   this factor (1.0 = as recorded, 2.0 = twice as fast)
    topics:                   # recorded topics to publish (those missing in the bag are skipped)
      - /wheelset/imu
      - /bogie/imu
      - /suspension/deflection
      - /train/position
      - /train/fix
      - /sim/ground_truth
    start_offset_s: 0.0       # [s] skip this much of the bag from its first message
    clock_period_s: 0.01      # [s] recorded time between /clock messages; 0 = no /clock
    consumers: [estimator, detector, recorder]  # nodes that must be up before the first message,
                                                #   whose
                              #   progress paces rate 0; [""] = start at once, no pacing
    lead_s: 0.5               # [s] rate 0: how far ahead of the slowest consumer
    batch: 100                # messages published per timer tick at most
    start_timeout_s: 60.0     # [s] give up when the consumers have not appeared by then
    linger_s: 30.0            # [s] after the last message, wait this long at most for consumers
