#!/bin/sh
# farm-healthcheck: the image's HEALTHCHECK (and the Kubernetes readiness probe). Healthy (exit
# 0) while the container's process has its DDS participant, seen as a UDP socket bound to a port
# of the domain's RTPS port block (7400 + 250 * FARM_DDS_DOMAIN, 250 ports); or, after the run
# with FARM_AFTER_RUN=idle (farm-role), if the service exited 0 ($FARM_STATE_DIR/farm-service.exit,
# default /tmp).
set -eu
state=${FARM_STATE_DIR:-/tmp}/farm-service.exit
if [ -f "$state" ]; then
  code=$(cat "$state")
  if [ "$code" = 0 ]; then
    echo "run completed"
    exit 0
  fi
  echo "the service exited with $code"
  exit 1
fi
domain=${FARM_DDS_DOMAIN:-0}
case "$domain" in
  '' | *[!0-9]*) echo "FARM_DDS_DOMAIN '$domain' is not a domain id"; exit 1 ;;
esac
low=$((7400 + 250 * domain))
high=$((low + 249))
if awk -v low="$low" -v high="$high" '
  function hex(s,    i, n) {
    n = 0
    for (i = 1; i <= length(s); i++)
      n = n * 16 + index("0123456789ABCDEF", toupper(substr(s, i, 1))) - 1
    return n
  }
  NR > 1 { split($2, addr, ":"); port = hex(addr[2]); if (port >= low && port <= high) found = 1 }
  END { exit found ? 0 : 1 }' /proc/net/udp; then
  echo "DDS participant up (domain $domain)"
  exit 0
fi
echo "no DDS participant in domain $domain yet (no UDP port in $low..$high)"
exit 1
