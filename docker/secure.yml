# secure: the intersection (5 cars) under DDS-Security. scripts/compose
# writes the run's CA, governance, identities and permissions with
# scripts/make-certs into <run folder>/certs (the /results volume) before
# the containers start; each container's process takes its own identity
# from there by its node name (the conductor, world, ego_0, agent_K for the
# id its replica claims). Only authenticated participants join, discovery
# and every payload are encrypted (AES-GCM), each node reads and writes only
# its role's topics, and a peer is known by its certificate's name.
version: "2.4"

x-scenario: &scenario
  environment:
    ACTFORMER_SCENARIO: intersection
    ACTFORMER_CARS: "5"
    ACTFORMER_SECURITY: /results/certs

services:
  world: *scenario
  ego: *scenario
  conductor: *scenario
  agent:
    <<: *scenario
    scale: 4
