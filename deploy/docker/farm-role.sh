#!/bin/sh
# farm-role: the entrypoint of the farm co-simulation image. The first argument picks the role;
# the rest are the role's own options (its --help lists them):
#
#   plant ARGS...            farm_plant ARGS...
#   agent ARGS...            turbine_agent ARGS...
#   farm-controller ARGS...  farm_controller ARGS...
#   recorder SCENARIO ARGS...  farmsim run SCENARIO ARGS...: records and conducts a run whose
#                            other processes run elsewhere (--transport dds --external
#                            plant,farm_controller,agents --network peers --peers ...)
#   farmsim ARGS...          any farmsim command (e.g. farmsim run SCENARIO --transport inproc)
#   help                     this text
#
# Added for containers:
#   agent --turbine-id-from-ordinal   the turbine id is the ordinal at the end of the host name
#                            plus one (Kubernetes StatefulSet pod farm-agent-0 runs turbine 1).
#   Before starting, it waits (up to FARM_PEER_WAIT_S seconds, default 300) until every host of
#   --peers resolves: containers of a run start in any order, and a service resolves its peers
#   once, when it starts.
#   FARM_AFTER_RUN=idle       after the service ends, stay (idle, healthy if it exited 0) instead
#                            of exiting, so that an orchestrator that restarts ended containers
#                            (a StatefulSet) does not start it again for a run that is over. The
#                            exit code is kept in $FARM_STATE_DIR/farm-service.exit (default
#                            /tmp), which farm-healthcheck reads.
# Environment read by the services: FARM_DDS_VENDOR, FARM_DDS_DOMAIN, FARM_RUN_ID.
set -eu

usage() {
  sed -n '2,25s/^# \{0,1\}//p' "$0"
}

fail() {
  echo "farm-role: $*" >&2
  exit 2
}

role=${1:-help}
[ $# -gt 0 ] && shift
case "$role" in
  plant) exe=farm_plant ;;
  agent | turbine-agent | turbine_agent) exe=turbine_agent ;;
  farm-controller | farm_controller) exe=farm_controller ;;
  recorder)
    exe=farmsim
    set -- run "$@"
    ;;
  farmsim) exe=farmsim ;;
  help | -h | --help)
    usage
    exit 0
    ;;
  *) fail "unknown role '$role' (plant, agent, farm-controller, recorder, farmsim, help)" ;;
esac

# --turbine-id-from-ordinal -> --turbine-id N; note the peers.
peers=""
want_peers=0
for a in "$@"; do
  shift
  if [ "$want_peers" = 1 ]; then
    peers=$a
    want_peers=0
  fi
  case "$a" in
    --turbine-id-from-ordinal)
      [ "$exe" = turbine_agent ] || fail "--turbine-id-from-ordinal is an agent option"
      # HOSTNAME: set in the environment by Docker and Kubernetes (not by sh).
      # shellcheck disable=SC3028
      host=${HOSTNAME:-$(cat /proc/sys/kernel/hostname)}
      ordinal=${host##*-}
      case "$ordinal" in
        '' | *[!0-9]*) fail "--turbine-id-from-ordinal: host name '$host' does not end in -N" ;;
      esac
      set -- "$@" --turbine-id "$((ordinal + 1))"
      continue
      ;;
    --peers) want_peers=1 ;;
    --peers=*) peers=${a#--peers=} ;;
  esac
  set -- "$@" "$a"
done

if [ -n "$peers" ]; then
  wait_s=${FARM_PEER_WAIT_S:-300}
  # Seconds slept, shared by every peer (not `date +%s` differences: whole seconds of the clock
  # let the wait end up to a second early).
  waited=0
  old_ifs=$IFS
  IFS=,
  for peer in $peers; do
    IFS=$old_ifs
    until getent ahostsv4 "$peer" >/dev/null 2>&1; do
      if [ "$waited" -ge "$wait_s" ]; then
        echo "farm-role: peer $peer does not resolve after ${wait_s} s; starting anyway" >&2
        break
      fi
      sleep 1
      waited=$((waited + 1))
    done
  done
  IFS=$old_ifs
fi

if [ "${FARM_AFTER_RUN:-exit}" != idle ]; then
  exec "$exe" "$@"
fi

# Idle after the run: the service is a child; SIGTERM/SIGINT are passed on to it.
state=${FARM_STATE_DIR:-/tmp}/farm-service.exit
rm -f "$state"
"$exe" "$@" &
child=$!
trap 'kill -TERM "$child" 2>/dev/null || true' TERM INT
code=0
wait "$child" || code=$?
while kill -0 "$child" 2>/dev/null; do
  code=0
  wait "$child" || code=$?
done
echo "$code" >"$state"
echo "farm-role: $exe exited with $code; idle until stopped (FARM_AFTER_RUN=idle)" >&2
trap 'exit "$code"' TERM INT
while :; do
  sleep 3600 &
  wait $! || true
done
