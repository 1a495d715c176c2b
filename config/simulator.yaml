# Parameters of the simulator node (rail_adhesion/ros/nodes/simulator.py).
# Use with: simulator --ros-args --params-file config/simulator.yaml [-p name:=value]
simulator:
  ros__parameters:
    scenario: ""              # scenario YAML (docs/interface.md); "" = the packaged default
                              #   scenario
    pace: max                 # max: as fast as the graph allows without losing a message (paced
                              #   by the consumers' progress); realtime: sensor time follows the
                              #   wall clock scaled by real_time_factor
    real_time_factor: 1.0     # [-] realtime pace only: 2.0 runs twice as fast as real time
    publish_truth: true       # publish /sim/ground_truth (the simulator's truth, for scoring)
    clock_period_s: 0.01      # [s] simulated time between /clock messages; 0 = no /clock
    consumers: [estimator, detector, recorder]  # nodes that must be up before the first sample,
                                                #   whose
                              #   progress paces the max mode; [""] = start at once, no pacing
    lead_s: 0.5               # [s] max pace: how far sensor time may run ahead of the slowest
                              #   consumer; with 1000-deep queues 0.5 s at up to 1 kHz cannot
                              #   overflow
    batch: 25                 # samples published per timer tick at most
    start_timeout_s: 60.0     # [s] give up when the consumers have not appeared by then
    linger_s: 30.0            # [s] after the last sample, wait this long at most for the
                              #   consumers to report that they have finished
