#!/usr/bin/env bash
# Builds docker/Dockerfile with podman (docker format, so HEALTHCHECK is kept) and checks the
# image running: /readyz, the paper's scenario run, runs with SUNDIALS's integrators, a plot,
# the server's user, the healthcheck, SIGTERM while a campaign runs (stopped after the grace
# time, exit 0), and a new container on the same volume that finds the finished run again, byte
# for byte, and the campaign cancelled.
# One "ok:" line per check; the first failed check ends the script with status 1.
# docs/container.md has a measured run.
# Usage: tests/container/test-image.sh [--no-build]   (root; scripts/install-deps.sh --container)
#   SUBFDC_CTEST_ARGS   the build stage's ctest arguments (unset: the Dockerfile's smoke test,
#                       the contract tests; "-R ." every test); when set, every target is built
#   SUBFDC_TEST_PORT    loopback port the container is published on (18080)
#   SUBFDC_TEST_IMAGE   the image checked (localhost/subfdc:latest; what the build tags)
#   SUBFDC_BUILD_LOG    where the build's output goes (a temporary file, shown on failure)
set -euo pipefail
cd "$(dirname "$0")/../.."
source tests/container/lib.sh

image=${SUBFDC_TEST_IMAGE:-localhost/subfdc:latest}
port=${SUBFDC_TEST_PORT:-18080}
base=http://127.0.0.1:$port
name=subfdc-test-$$
volume=subfdc-test-data-$$
grace_s=10  # the server's default --shutdown-grace-s
tmp=$(mktemp -d)
log=${SUBFDC_BUILD_LOG:-$tmp/build.log}
trap 'podman rm -f -t 0 "$name" >/dev/null 2>&1 || true; podman volume rm -f "$volume" >/dev/null 2>&1 || true; rm -rf "$tmp"' EXIT

if [ "${1:-}" != --no-build ]; then
  bash tests/container/make-base-images.sh
  build_args=()
  if [ -n "${SUBFDC_CTEST_ARGS+set}" ]; then
    build_args=(--build-arg SUBFDC_BUILD_TARGETS=all --build-arg "SUBFDC_CTEST_ARGS=$SUBFDC_CTEST_ARGS")
  fi
  start=$(now_us)
  nice -n 10 podman build --format docker -f docker/Dockerfile -t "$image" "${build_args[@]}" . \
    >"$log" 2>&1 ||
    { tail -n 40 "$log"; fail "image build"; }
  ok "image built in $(seconds_between "$start" "$(now_us)") s"
fi
size=$(podman image inspect --format '{{.Size}}' "$image")
ok "image size $((size / 1000000)) MB"
podman image inspect --format '{{json .Config.Healthcheck}}' "$image" | grep -q -- --healthcheck ||
  fail "the image has no HEALTHCHECK (built without --format docker?)"

run_container() {
  podman run -d --name "$name" -p "127.0.0.1:$port:8080" -v "$volume:/var/lib/subfdc/data" \
    "$image" >/dev/null
}
run_container
ready=$(wait_ready "$base" 30) || { podman logs "$name" | tail -n 20; fail "/readyz not 200 within 30 s"; }
ok "/readyz 200 after ${ready} s"

uid=$(podman exec "$name" awk '/^Uid:/ {print $2}' /proc/1/status)
[ "$uid" != 0 ] || fail "the server runs as root"
ok "the server runs as uid $uid ($(podman exec "$name" id -un))"

paper=$(curl -s "$base/v1/scenarios/paper")
run=$(post_job "$base/v1/runs" "$paper") || fail "POST /v1/runs with the paper's scenario"
status=$(wait_state "$base$run" succeeded 60) || fail "the paper's run did not succeed"
# The paper's scenario has no fault: its record must say the detector got that right.
[ "$(json_field '["summary"]["record"]["correct"]' <<<"$status")" = True ] ||
  fail "the paper's run is misclassified: $(json_field '["summary"]["record"]' <<<"$status")"
ok "paper scenario $run: $(json_field '["summary"]["record"]["outcome"]' <<<"$status")"

# The SUNDIALS integrators (CVODE: adams, bdf; ARKODE: rk23, rk45) with the runtime stage's
# libraries.
for method in adams bdf rk23 rk45; do
  other=$(post_job "$base/v1/runs" "{\"scenario\": {\"integrator\": {\"method\": \"$method\"}}}") ||
    fail "POST /v1/runs with the $method integrator"
  wait_state "$base$other" succeeded 120 >/dev/null || fail "the run with the $method integrator did not succeed"
done
ok "runs with the adams, bdf, rk23 and rk45 integrators succeeded"

answer=$(curl -s -o "$tmp/plot.png" -w '%{http_code} %{content_type}' "$base$run/plots/trajectory.png")
[ "$answer" = "200 image/png" ] || fail "trajectory.png: $answer"
[ "$(head -c 8 "$tmp/plot.png" | od -An -tx1 | tr -d ' ')" = 89504e470d0a1a0a ] ||
  fail "trajectory.png has no PNG signature"
ok "trajectory.png: 200 image/png, PNG signature, $(stat -c %s "$tmp/plot.png") bytes"

podman healthcheck run "$name" >/dev/null || fail "podman healthcheck run"
ok "podman healthcheck run: healthy"

# A campaign that outlasts the grace time. At the default step a campaign's run takes well under
# a millisecond here (the paper's 2,201-run sweep ran in 0.23 s), so this one, the same sweep,
# integrates each run in 625 steps per 0.125 s sample (max_step_s 0.2 ms): 551 such runs at
# 0.5 ms took 10 s here.
campaign=$(post_job "$base/v1/campaigns" \
  '{"base": {"scenario": {"integrator": {"max_step_s": 0.0002}}}, "sweep": {}}') ||
  fail "POST /v1/campaigns"
wait_state "$base$campaign" running 30 >/dev/null || fail "the campaign did not start"
sleep 1
stored=$(curl -s "$base$run")
start=$(now_us)
podman stop -t $((grace_s + 20)) "$name" >/dev/null
elapsed_us=$(($(now_us) - start))
stop_s=$(seconds_between "$start" "$((start + elapsed_us))")
code=$(podman inspect --format '{{.State.ExitCode}}' "$name")
[ "$code" = 0 ] || fail "exit code $code after SIGTERM"
# The running jobs get the whole grace time, then are cancelled: not sooner, not much later.
((elapsed_us >= grace_s * 1000000)) || fail "SIGTERM stopped in $stop_s s, before the grace ${grace_s} s"
((elapsed_us < (grace_s + 5) * 1000000)) || fail "SIGTERM took $stop_s s (grace ${grace_s} s)"
ok "SIGTERM during the campaign: stopped in $stop_s s, exit code 0"

podman rm "$name" >/dev/null
run_container
wait_ready "$base" 30 >/dev/null || fail "the new container on the same volume is not ready"
[ "$(curl -s "$base$run")" = "$stored" ] || fail "the run differs after the restart"
state=$(curl -s "$base$campaign" | json_field '["state"]')
[ "$state" = cancelled ] || fail "the campaign is $state after the restart, not cancelled"
ok "new container on the same volume: $run byte for byte, $campaign $state"
