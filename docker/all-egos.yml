# all-egos: 3 vehicles of the intersection, every one an ego and an agent
# at once (actformer_vehicle: one render and backbone pass a frame for both
# roles), each a container of its own. The vehicles ask one another, so
# each has a fixed address every participant discovers by unicast
# (ACTFORMER_PEERS); the one-ego services `ego` and `agent` are not used.
#   world      --only world        .10
#   conductor  --attach            .12  waits for every ego's stats
#   vehicle_K  --only vehicle_K    .20 + K
version: "2.4"

x-scenario: &scenario
  image: ${ACTFORMER_IMAGE:-actformer-dds:latest}
  init: true
  volumes:
    - ${ACTFORMER_RESULTS:?set ACTFORMER_RESULTS to the host folder for the run}:/results
  environment: &environment
    ACTFORMER_TRANSPORT: udp
    ACTFORMER_DOMAIN: ${ACTFORMER_DOMAIN:-0}
    ACTFORMER_PEERS: ${ACTFORMER_NET:-10.78.0}.10,${ACTFORMER_NET:-10.78.0}.12,${ACTFORMER_NET:-10.78.0}.20,${ACTFORMER_NET:-10.78.0}.21,${ACTFORMER_NET:-10.78.0}.22
    ACTFORMER_OUT: /results
    ACTFORMER_MODES: ${ACTFORMER_MODE:-active}
    ACTFORMER_FRAMES: ${ACTFORMER_FRAMES:-20}
    ACTFORMER_SCENARIO: intersection
    ACTFORMER_CARS: "3"
    ACTFORMER_EGOS: all

services:
  world:
    <<: *scenario
  conductor:
    <<: *scenario
  ego:
    <<: *scenario
    scale: 0
  agent:
    <<: *scenario
    scale: 0
  vehicle_0:
    <<: *scenario
    command: ["actformer_launch", "--only", "vehicle_0"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.20
  vehicle_1:
    <<: *scenario
    command: ["actformer_launch", "--only", "vehicle_1"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.21
  vehicle_2:
    <<: *scenario
    command: ["actformer_launch", "--only", "vehicle_2"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.22
