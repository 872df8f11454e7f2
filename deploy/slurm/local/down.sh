#!/usr/bin/env bash
# Stops the daemons up.sh STATE started, by the pids in their pid files (never by name: other
# Slurm or munge daemons on the machine are left alone), and removes STATE.
set -uo pipefail
state=${1:?usage: down.sh STATE_DIR}
[[ -d "$state" ]] || exit 0
for pidfile in "$state/slurmd.pid" "$state/slurmctld.pid" "$state/munge/munged.pid"; do
  [[ -s "$pidfile" ]] || continue
  pid=$(cat "$pidfile")
  kill "$pid" 2>/dev/null || continue
  for _ in $(seq 50); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -9 "$pid" 2>/dev/null || true
done
rm -rf "$state"
