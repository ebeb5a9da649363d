#!/usr/bin/env bash
# Data-parallel training on this machine: N ranks of the command, as torchrun launches them.
#   scripts/train-dist.sh N build/train/ddvnb-train pose --config configs/lite/pose.yaml --data DIR --out OUT
# Each rank gets RANK, WORLD_SIZE=N, LOCAL_RANK, MASTER_ADDR=127.0.0.1 and MASTER_PORT ($MASTER_PORT, or a free
# port), and DDVNB_THREADS: the cores split between the ranks ($DDVNB_THREADS each if set). train.batch_size is
# each rank's; rank 0 writes OUT. When a rank fails the others are stopped, and the script exits with its status.
# On a cluster, launch one process a device with the same variables (docs/performance.md shows a Slurm script).
set -euo pipefail
if [ $# -lt 2 ] || ! [[ "$1" =~ ^[1-9][0-9]*$ ]]; then
  echo "usage: $0 N COMMAND [ARGS...]  (N ranks of COMMAND on this machine)" >&2
  exit 2
fi
ranks=$1
shift
port=${MASTER_PORT:-$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')}
threads=${DDVNB_THREADS:-$(( $(nproc) / ranks > 0 ? $(nproc) / ranks : 1 ))}
pids=()
for ((rank = 0; rank < ranks; rank++)); do
  RANK=$rank WORLD_SIZE=$ranks LOCAL_RANK=$rank MASTER_ADDR=127.0.0.1 MASTER_PORT=$port DDVNB_THREADS=$threads \
    "$@" &
  pids+=($!)
done
status=0
for ((left = ranks; left > 0; left--)); do
  if ! wait -n; then
    status=$?
    kill "${pids[@]}" 2>/dev/null || true
    break
  fi
done
wait 2>/dev/null || true
exit $status
