# intersection: the default scenario as in V2X-Sim, 5 cars: the ego and 4 agents.
version: "2.4"

x-scenario: &scenario
  environment:
    ACTFORMER_SCENARIO: intersection
    ACTFORMER_CARS: "5"

services:
  world: *scenario
  ego: *scenario
  conductor: *scenario
  agent:
    <<: *scenario
    scale: 4
