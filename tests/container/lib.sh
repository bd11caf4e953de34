# shellcheck shell=bash
# Shared by tests/container/test-image.sh and test-compose.sh: podman settings, HTTP helpers and
# the check report (one "ok:" or "FAIL:" line per check).
export CONTAINERS_CONF="${CONTAINERS_CONF:-$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/containers.conf}"

ok() { echo "ok: $*"; }
fail() {
  echo "FAIL: $*" >&2
  exit 1
}
# A field of a JSON document on stdin: json_field '["record"]["outcome"]'.
json_field() { python3 -c "import json, sys; print(json.load(sys.stdin)$1)"; }

# Microseconds since the epoch (bash's clock, no subprocess).
now_us() { echo "${EPOCHREALTIME/./}"; }
# Seconds between two now_us values, two decimals.
seconds_between() { printf '%d.%02d\n' $((($2 - $1) / 1000000)) $((($2 - $1) % 1000000 / 10000)); }

# Waits for GET $1/readyz to answer 200, at most $2 seconds; prints the seconds it took.
wait_ready() {
  local base=$1 limit=$2 start
  start=$(now_us)
  until [ "$(curl -s -o /dev/null -w '%{http_code}' "$base/readyz")" = 200 ]; do
    (($(now_us) - start < limit * 1000000)) || return 1
    sleep 0.05
  done
  seconds_between "$start" "$(now_us)"
}

# Posts the JSON $2 to $1 (a collection URL); prints the new job's path (its Location).
post_job() {
  local location
  location=$(curl -s -o /dev/null -w '%header{location}' --json "$2" "$1") || return 1
  [ -n "$location" ] || return 1
  echo "$location"
}

# Waits until the job at URL $1 is in state $2 (or any final state when $2 is "final"), at most
# $3 seconds; prints the job's status document.
wait_state() {
  local url=$1 want=$2 limit=$3 doc state start=$SECONDS
  while :; do
    doc=$(curl -s "$url")
    state=$(json_field '["state"]' <<<"$doc")
    if [ "$state" = "$want" ] ||
      { [ "$want" = final ] && [[ $state =~ ^(succeeded|failed|cancelled)$ ]]; }; then
      echo "$doc"
      return 0
    fi
    ((SECONDS - start < limit)) || { echo "state $state after ${limit} s" >&2; return 1; }
    sleep 0.2
  done
}
