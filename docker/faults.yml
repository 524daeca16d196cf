# faults: the intersection (5 cars) under transport and process faults.
#   transport (every node's fault transport, on UDP datagrams): 5% of the
#     datagrams dropped, 0.1% corrupted, the rest delayed 10 +- 5 ms
#   process (the conductor's schedule; scripts/compose acts on the
#     containers): agent_2 killed at frame 6 and restarted at frame 10,
#     agent_1 cut off the network at frame 12 and back at frame 15
version: "2.4"

x-scenario: &scenario
  environment:
    ACTFORMER_SCENARIO: intersection
    ACTFORMER_CARS: "5"
    ACTFORMER_FAULTS: drop=0.05,corrupt=0.001,delay_ms=10,jitter_ms=5,seed=7
    ACTFORMER_FAULT_SCHEDULE: kill agent_2@frame=6; restart agent_2@frame=10; partition agent_1@frame=12; heal agent_1@frame=15

services:
  world: *scenario
  ego: *scenario
  conductor: *scenario
  agent:
    <<: *scenario
    scale: 4
