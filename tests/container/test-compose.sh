#!/usr/bin/env bash
# Checks docker/compose.yaml with podman-compose on the image tests/container/test-image.sh built
# (localhost/subfdc:latest, the compose file's image): up, the paper's run, down, up again, and
# the run is still there byte for byte (the named volume keeps the jobs); then down, volume
# removed. One "ok:" line per check; the first failed check ends the script with status 1.
# Usage: tests/container/test-compose.sh   (root; after test-image.sh)
#   SUBFDC_TEST_PORT    loopback port the service is published on (18081)
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/container/lib.sh

export SUBFDC_PUBLISH_PORT=${SUBFDC_TEST_PORT:-18081}
base=http://127.0.0.1:$SUBFDC_PUBLISH_PORT
project=subfdc-test-$$
compose=(podman-compose -p "$project" -f docker/compose.yaml)
# podman-compose 1.0.3's down removes the containers and, with -v, the volume, not the network.
trap '"${compose[@]}" down -v >/dev/null 2>&1 || true; podman network rm -f "${project}_default" >/dev/null 2>&1 || true' EXIT

podman image exists localhost/subfdc:latest || fail "no image: run tests/container/test-image.sh first"
"${compose[@]}" up -d --no-build >/dev/null 2>&1 || fail "podman-compose up"
ready=$(wait_ready "$base" 30) || fail "/readyz not 200 within 30 s after up"
ok "podman-compose up: /readyz 200 after ${ready} s"

# What the compose file sets reaches the container: a read-only root with a writable /tmp and
# data volume, and the environment (SUBFDC_WORKERS).
container=$(podman ps -q --filter "label=io.podman.compose.project=$project")
[ -n "$container" ] || fail "no running container of project $project"
! podman exec "$container" touch /var/lib/subfdc/probe 2>/dev/null ||
  fail "the root filesystem is writable (the server user's home, /var/lib/subfdc)"
podman exec "$container" touch /tmp/probe /var/lib/subfdc/data/probe ||
  fail "/tmp or the data volume is not writable"
podman exec "$container" rm /tmp/probe /var/lib/subfdc/data/probe
workers=$(podman logs "$container" 2>&1 | grep -m1 '"event":"listening"' | json_field '["workers"]')
[ "$workers" = 2 ] || fail "the server has $workers workers, the compose file sets 2"
ok "read-only root, writable /tmp and data volume, SUBFDC_WORKERS=2 applied"

run=$(post_job "$base/v1/runs" "$(curl -s "$base/v1/scenarios/paper")") || fail "POST /v1/runs"
stored=$(wait_state "$base$run" succeeded 60) || fail "the paper's run did not succeed"
ok "paper scenario $run succeeded"

start=$(now_us)
"${compose[@]}" down >/dev/null 2>&1 || fail "podman-compose down"
ok "podman-compose down in $(seconds_between "$start" "$(now_us)") s"

"${compose[@]}" up -d --no-build >/dev/null 2>&1 || fail "podman-compose up (again)"
wait_ready "$base" 30 >/dev/null || fail "/readyz not 200 within 30 s after the second up"
[ "$(curl -s "$base$run")" = "$stored" ] || fail "the run differs after down and up"
ok "podman-compose up again: $run still there, byte for byte"
