# The hosts of every compose scenario: the world, the ego, the conductor and
# the agents, each a container of its own on the network `v2x`, speaking
# the UDP transport with unicast discovery (no multicast). A scenario file
# beside this one (intersection.yml, scale.yml, ...) says how many agents
# and which settings; scripts/compose runs one:
#
#   ACTFORMER_RESULTS=$PWD/runs/x docker-compose -f docker/compose.yml -f docker/intersection.yml up
#
# Every container runs `actformer_launch`, which derives its process's
# command line exactly as the localhost launcher does from the ACTFORMER_*
# settings below; the run folder is the volume mounted at /results.
#   world      --only world       10.78.0.10 (ACTFORMER_NET, a /24)
#   ego        --only ego         10.78.0.11
#   conductor  --attach           10.78.0.12  progress, then summary.json
#   agent      --only agent_auto  .128 and up: each replica claims the next free id
version: "2.4"

x-node: &node
  image: ${ACTFORMER_IMAGE:-actformer-dds:latest}
  init: true
  volumes:
    - ${ACTFORMER_RESULTS:?set ACTFORMER_RESULTS to the host folder for the run}:/results
  environment:
    ACTFORMER_TRANSPORT: udp
    ACTFORMER_DOMAIN: ${ACTFORMER_DOMAIN:-0}
    ACTFORMER_PEERS: ${ACTFORMER_NET:-10.78.0}.10,${ACTFORMER_NET:-10.78.0}.11
    ACTFORMER_OUT: /results
    ACTFORMER_MODES: ${ACTFORMER_MODE:-active}
    ACTFORMER_FRAMES: ${ACTFORMER_FRAMES:-20}
    ACTFORMER_SCENARIO: intersection

services:
  world:
    <<: *node
    command: ["actformer_launch", "--only", "world"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.10
  ego:
    <<: *node
    command: ["actformer_launch", "--only", "ego"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.11
  conductor:
    <<: *node
    command: ["actformer_launch", "--attach"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.12
  agent:
    <<: *node
    command: ["actformer_launch", "--only", "agent_auto"]
    networks:
      - v2x

networks:
  v2x:
    ipam:
      config:
        - subnet: ${ACTFORMER_NET:-10.78.0}.0/24
          ip_range: ${ACTFORMER_NET:-10.78.0}.128/25
