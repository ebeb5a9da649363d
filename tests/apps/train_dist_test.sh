#!/usr/bin/env bash
# Data-parallel ddvnb-train pose on this machine: scripts/train-dist.sh runs 2 ranks to the end (rank 0 writes the
# run, each rank's log says which it is); a rank killed mid-run makes the other stop with one line, not hang.
set -u
sim=$1
train=$2
root=$3
source "$(dirname "$0")/cli_test_lib.sh"

"$sim" dataset --config "$root/configs/sim/tiny.yaml" --set path.frames=12 --set dataset.sequences_per_case=2 \
  --set dataset.rgb=false --out "$work/data" 2>/dev/null || fail "dataset"
pose=(pose --config "$root/configs/lite/pose.yaml" --set device=cpu --set image_size=64 --set train.batch_size=2
      --data "$work/data")

"$root/scripts/train-dist.sh" 2 "$train" "${pose[@]}" --set train.pairs_per_epoch=8 --set train.epochs=2 \
  --out "$work/run" >"$work/run.out" 2>"$work/run.log" || fail "train-dist.sh 2: $(tail -3 "$work/run.log")"
[ -s "$work/run/pose_net.pt" ] && [ -s "$work/run/checkpoint.pt" ] || fail "rank 0 wrote no net or checkpoint"
for r in 0 1; do grep -q "rank $r of 2 (gloo via 127.0.0.1:" "$work/run.log" || fail "no log line of rank $r"; done
[ "$(grep -c '^pose training: epoch 2' "$work/run.out")" -eq 2 ] || fail "not both ranks finished: $(cat "$work/run.out")"

# Rank 1 killed once both train: rank 0 stops with one line (exit 2) well before its timeout would end a hang.
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
long=("${pose[@]}" --set train.pairs_per_epoch=64 --set train.epochs=1000 --dist-timeout 60)
RANK=1 WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=$port DDVNB_THREADS=1 "$train" "${long[@]}" \
  --out "$work/killed" >/dev/null 2>"$work/rank1.log" &
one=$!
RANK=0 WORLD_SIZE=2 MASTER_ADDR=127.0.0.1 MASTER_PORT=$port DDVNB_THREADS=1 "$train" "${long[@]}" \
  --out "$work/killed" >/dev/null 2>"$work/rank0.err" &
zero=$!
for _ in $(seq 100); do grep -q "pose epoch 2" "$work/rank1.log" 2>/dev/null && break; sleep 0.2; done
grep -q "pose epoch 2" "$work/rank1.log" || fail "rank 1 never trained: $(tail -2 "$work/rank1.log")"
started=$SECONDS
kill -9 "$one"
wait "$zero"
rc=$?
[ $rc -eq 2 ] || fail "rank 0 after rank 1 was killed: exit $rc (want 2)"
[ $((SECONDS - started)) -lt 50 ] || fail "rank 0 took $((SECONDS - started)) s to stop"
grep -v '^I ' "$work/rank0.err" | grep -v '^W ' >"$work/rank0.errors"
[ "$(wc -l <"$work/rank0.errors")" -eq 1 ] && grep -q "distributed: rank 0 of 2" "$work/rank0.errors" ||
  fail "rank 0's error is not one line: $(cat "$work/rank0.errors")"
finish
