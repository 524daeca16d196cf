# Sourced by scripts/compose and the compose CI test: a Docker engine, the
# base image and the project image. Root or a docker group member.
#
#   docker_engine_up       use the engine `docker info` reaches, or start
#                          dockerd (--iptables=false, no docker0) with its data root in
#                          $ACTFORMER_CACHE/engine (kept: build cache and base
#                          image make the next run warm); docker_engine_down
#                          stops it again, only if this shell started it
#   docker_base_image      prints the image to build FROM: debian:bookworm
#                          if present or pullable, else actformer-base:bookworm,
#                          imported from a debootstrap'd Debian 12 (minbase)
#                          cached as $ACTFORMER_CACHE/debian-bookworm-minbase.tar
#   docker_build_image TAG builds docker/Dockerfile, showing its steps
#   docker_can_run_containers  true when the engine runs a container (a
#                          throwaway image of this host's /usr/bin/true)

ACTFORMER_CACHE="${ACTFORMER_CACHE:-/var/cache/actformer-dds}"
_started_engine=""

# Debian's docker.io client matches the engine it ships; prefer it over
# another client earlier on PATH.
docker() {
  if [[ -x /usr/bin/docker ]]; then /usr/bin/docker "$@"; else command docker "$@"; fi
}

docker_engine_up() {
  if docker info >/dev/null 2>&1; then return 0; fi
  local dir="$ACTFORMER_CACHE/engine"
  export DOCKER_HOST="unix://$dir/docker.sock"
  if docker info >/dev/null 2>&1; then
    echo "docker: using the engine at $DOCKER_HOST"
    return 0
  fi
  if ! command -v dockerd >/dev/null 2>&1; then
    echo "docker: no engine reachable and no dockerd (Debian package docker.io, see scripts/debian-packages.txt)" >&2
    return 1
  fi
  if [[ $(id -u) -ne 0 ]]; then
    echo "docker: no engine reachable; starting one needs root" >&2
    return 1
  fi
  mkdir -p "$dir"
  rm -f "$dir/docker.sock" "$dir/dockerd.pid"
  # --bridge=none: no default docker0 bridge (and its address) on the host;
  # the scenarios bring their own compose network, builds use the host network.
  dockerd --iptables=false --ip-masq=false --bridge=none --data-root "$dir/data" --exec-root "$dir/exec" \
    --host "$DOCKER_HOST" --pidfile "$dir/dockerd.pid" >"$dir/dockerd.log" 2>&1 &
  _started_engine=$!
  for _ in $(seq 1 60); do
    if docker info >/dev/null 2>&1; then
      echo "docker: started an engine at $DOCKER_HOST (log $dir/dockerd.log)"
      return 0
    fi
    if ! kill -0 "$_started_engine" 2>/dev/null; then break; fi
    sleep 0.5
  done
  echo "docker: dockerd did not come up; see $dir/dockerd.log:" >&2
  tail -n 5 "$dir/dockerd.log" >&2
  _started_engine=""
  return 1
}

docker_engine_down() {
  [[ -n "$_started_engine" ]] || return 0
  kill "$_started_engine" 2>/dev/null || true
  for _ in $(seq 1 40); do
    kill -0 "$_started_engine" 2>/dev/null || break
    sleep 0.5
  done
  kill -9 "$_started_engine" 2>/dev/null || true
  _started_engine=""
  echo "docker: engine stopped"
}

_debootstrap_tar() {
  local tar="$1" root
  root="$(mktemp -d /tmp/actformer-bookworm.XXXXXX)"
  echo "docker: no registry reachable; debootstrap of Debian 12 (minbase) into $root" >&2
  if ! debootstrap --variant=minbase bookworm "$root" http://deb.debian.org/debian >"$root.log" 2>&1; then
    echo "docker: debootstrap failed; see $root.log" >&2
    rm -rf "$root"
    return 1
  fi
  cat >"$root/etc/apt/sources.list" <<'SOURCES'
deb http://deb.debian.org/debian bookworm main
deb http://deb.debian.org/debian bookworm-updates main
deb http://deb.debian.org/debian-security bookworm-security main
SOURCES
  rm -f "$root"/var/cache/apt/archives/*.deb
  mkdir -p "$(dirname "$tar")"
  tar -C "$root" -cf "$tar.tmp" . && mv "$tar.tmp" "$tar"
  rm -rf "$root" "$root.log"
}

docker_base_image() {
  if docker image inspect debian:bookworm >/dev/null 2>&1 || timeout 60 docker pull -q debian:bookworm >/dev/null 2>&1; then
    echo debian:bookworm
    return 0
  fi
  if ! docker image inspect actformer-base:bookworm >/dev/null 2>&1; then
    local tar="$ACTFORMER_CACHE/debian-bookworm-minbase.tar"
    [[ -s "$tar" ]] || _debootstrap_tar "$tar" || return 1
    docker import "$tar" actformer-base:bookworm >/dev/null || return 1
  fi
  echo actformer-base:bookworm
}

docker_build_image() {
  local tag="$1" base log
  base="$(docker_base_image)" || return 1
  log="$(mktemp /tmp/actformer-image-build.XXXXXX.log)"
  echo "docker: building $tag from $base (log $log)"
  DOCKER_BUILDKIT=1 docker build --network host --progress plain --build-arg BASE="$base" \
    -f "$ACTFORMER_ROOT/docker/Dockerfile" -t "$tag" "$ACTFORMER_ROOT" >"$log" 2>&1 &
  local build=$!
  # The build's steps and the compiler's progress, not every line.
  tail -n +1 -f --pid="$build" "$log" |
    grep --line-buffered -E '^#[0-9]+ \[[a-z]+ +[0-9]+/[0-9]+\]|\[ *[0-9]+%\] (Built|Linking)|^#[0-9]+ (CACHED|DONE [0-9.]+s)|ERROR' || true
  if ! wait "$build"; then
    echo "docker: building $tag failed; see $log" >&2
    tail -n 15 "$log" >&2
    return 1
  fi
  rm -f "$log"
}

docker_can_run_containers() {
  local root libs
  root="$(mktemp -d /tmp/actformer-probe.XXXXXX)"
  libs="$(ldd /usr/bin/true | awk '$2 == "=>" { print $3 } $1 ~ /^\// { print $1 }')"
  tar -cf "$root/probe.tar" -h /usr/bin/true $libs 2>/dev/null
  local ok=1
  if docker import "$root/probe.tar" actformer-probe:latest >/dev/null 2>&1 &&
      docker run --rm --network none actformer-probe:latest /usr/bin/true >/dev/null 2>&1; then
    ok=0
  fi
  docker rmi actformer-probe:latest >/dev/null 2>&1 || true
  rm -rf "$root"
  return "$ok"
}
