# scale: 21 connected vehicles of the `scale` scenario, the ego and 20
# agents, all replicas of one agent service.
version: "2.4"

x-scenario: &scenario
  environment:
    ACTFORMER_SCENARIO: scale
    ACTFORMER_CARS: "21"

services:
  world: *scenario
  ego: *scenario
  conductor: *scenario
  agent:
    <<: *scenario
    scale: 20
