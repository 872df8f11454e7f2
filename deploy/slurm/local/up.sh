#!/usr/bin/env bash
# Brings up a single-node Slurm cluster whose config, state, logs and pid files all live in
# STATE (a folder this script creates): installs Debian's slurm-wlm and munge when they are
# missing (as root), starts munged unless one already answers, then slurmctld and slurmd, and
# waits until the node is idle. Every Slurm command then needs SLURM_CONF=STATE/slurm.conf.
# down.sh STATE stops exactly the daemons this started, by their pid files.
#
#   deploy/slurm/local/up.sh /tmp/slurm && export SLURM_CONF=/tmp/slurm/slurm.conf
set -euo pipefail
state=${1:?usage: up.sh STATE_DIR}
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$state/spool" "$state/state"
state=$(cd "$state" && pwd)

if ! command -v slurmctld >/dev/null 2>&1 || ! command -v munged >/dev/null 2>&1; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "up.sh: slurm-wlm and munge are not installed; install them as root" >&2
    exit 1
  fi
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

# munge: authentication between the Slurm commands and daemons.
if ! munge -n 2>/dev/null | unmunge >/dev/null 2>&1; then
  mkdir -p /run/munge /var/log/munge /var/lib/munge
  chown munge:munge /run/munge /var/log/munge /var/lib/munge
  if [[ ! -s /etc/munge/munge.key ]]; then
    mungekey --create --keyfile /etc/munge/munge.key 2>/dev/null \
      || dd if=/dev/urandom of=/etc/munge/munge.key bs=1024 count=1 status=none
    chown munge:munge /etc/munge/munge.key
    chmod 400 /etc/munge/munge.key
  fi
  # munged runs as munge and writes its pid file itself, into a folder it owns.
  mkdir -p "$state/munge"
  chown munge:munge "$state/munge"
  chmod 755 "$state"
  su -s /bin/sh munge -c "munged --pid-file=$state/munge/munged.pid"
  for _ in $(seq 50); do
    munge -n 2>/dev/null | unmunge >/dev/null 2>&1 && break
    sleep 0.1
  done
fi

host=$(hostname -s)
sed -e "s|@HOST@|$host|g" -e "s|@CPUS@|$(nproc)|g" -e "s|@STATE@|$state|g" \
  "$here/slurm.conf.in" >"$state/slurm.conf"
export SLURM_CONF=$state/slurm.conf

slurmctld
for _ in $(seq 100); do
  scontrol ping 2>/dev/null | grep -q UP && break
  sleep 0.1
done
slurmd
for _ in $(seq 200); do
  if sinfo -h -o %T 2>/dev/null | grep -q '^idle'; then
    echo "Slurm is up: export SLURM_CONF=$SLURM_CONF"
    exit 0
  fi
  sleep 0.1
done
echo "up.sh: the node did not become idle; see $state/slurmctld.log and $state/slurmd.log" >&2
sinfo >&2 || true
exit 1
