# ActFormer-DDS in two stages on Debian 12.
#   build:   the [build] packages of scripts/debian-packages.txt, then the
#            project's binaries (no tests, benchmarks or fuzzers).
#   runtime: the binaries in /opt/actformer/bin, the Debian packages that hold
#            the libraries they link (found with ldd and dpkg -S in the build
#            stage), and the [runtime] packages. No compiler, no headers.
# BASE is debian:bookworm where a registry is reachable; scripts/compose
# imports a debootstrap'd Debian 12 as actformer-base:bookworm where not.
#
#   docker build --network host -f docker/Dockerfile -t actformer-dds .

ARG BASE=debian:bookworm

FROM ${BASE} AS build
COPY scripts/install-deps scripts/debian-packages.txt /src/scripts/
RUN /src/scripts/install-deps build && rm -rf /var/lib/apt/lists/*
COPY . /src
ARG TARGETS="actformer_launch actformer_world actformer_agent_bin actformer_ego_bin actformer_vehicle_bin actformer_records actformer_render_frame actformer_link_check"
ARG BINARIES="actformer_launch actformer_world actformer_agent actformer_ego actformer_vehicle actformer_records actformer_render_frame actformer_link_check"
RUN cmake -S /src -B /build -DCMAKE_BUILD_TYPE=Release -DACTFORMER_BUILD_TESTS=OFF -DACTFORMER_BUILD_BENCH=OFF \
      -DCMAKE_UNITY_BUILD=ON -DCMAKE_UNITY_BUILD_BATCH_SIZE=16 >/dev/null \
 && cmake --build /build -j"$(nproc)" --target ${TARGETS} \
 && mkdir -p /opt/actformer/bin \
 && for b in ${BINARIES}; do cp "$(find /build -type f -name "$b" -perm -u+x | head -n 1)" /opt/actformer/bin/; done \
 && /src/docker/runtime-packages /opt/actformer/bin/* > /opt/actformer/runtime-packages.txt

FROM ${BASE} AS runtime
COPY scripts/install-deps scripts/debian-packages.txt /opt/actformer/scripts/
COPY --from=build /opt/actformer/runtime-packages.txt /opt/actformer/
RUN apt-get update -qq \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends $(cat /opt/actformer/runtime-packages.txt) \
 && /opt/actformer/scripts/install-deps runtime \
 && rm -rf /var/lib/apt/lists/*
COPY --from=build /opt/actformer/bin /opt/actformer/bin
ENV PATH=/opt/actformer/bin:$PATH
WORKDIR /results
CMD ["actformer_launch", "--help"]
