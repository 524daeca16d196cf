# discovery-server: the intersection (5 cars), discovering through a Fast
# DDS Discovery Server (fastdds-tools, server id 0) at .13 instead of
# unicast initial peers: every node is its client; no multicast.
version: "2.4"

x-scenario: &scenario
  environment:
    ACTFORMER_SCENARIO: intersection
    ACTFORMER_CARS: "5"
    ACTFORMER_DISCOVERY_SERVER: ${ACTFORMER_NET:-10.78.0}.13:11811
  depends_on:
    - discovery

services:
  discovery:
    image: ${ACTFORMER_IMAGE:-actformer-dds:latest}
    init: true
    command: ["fast-discovery-server", "-i", "0", "-l", "${ACTFORMER_NET:-10.78.0}.13", "-p", "11811"]
    networks:
      v2x:
        ipv4_address: ${ACTFORMER_NET:-10.78.0}.13
  world: *scenario
  ego: *scenario
  conductor: *scenario
  agent:
    <<: *scenario
    scale: 4
