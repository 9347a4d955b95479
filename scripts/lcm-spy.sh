#!/usr/bin/env bash
# Starts lcm-spy with ropecage's message types on the classpath, so every
# ROPECAGE_* channel is decoded. (Debian's lcm-spy wrapper passes -Xincgc,
# which Java 17 rejects; this calls the class directly.)
#   scripts/lcm-spy.sh [--lcm-url=udpm://239.255.76.67:7667?ttl=0]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$ROOT/build}"
JAR="$BUILD_DIR/lcm_types/ropecage_types.jar"
[ -f "$JAR" ] || { echo "lcm-spy.sh: $JAR not found: build first (scripts/build.sh)"; exit 2; }
URL="${LCM_DEFAULT_URL:-udpm://239.255.76.67:7667?ttl=0}"
args=("$@")
[ ${#args[@]} -gt 0 ] || args=("--lcm-url=$URL")
exec java -Djava.net.preferIPv4Stack=true \
  -cp "/usr/share/java/lcm.jar:/usr/share/java/jchart2d.jar:$JAR" lcm.spy.Spy "${args[@]}"
