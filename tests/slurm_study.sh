#!/usr/bin/env bash
# A study on a real (single-node) Slurm: start the cluster, submit the mistuning study as a
# job array `sbatch --array=0-3 --wait`, merge the four shards, and compare with the
# unsharded run byte for byte. Fails loudly (non-zero exit), never skips.
#   tests/slurm_study.sh        (needs slurm-wlm and munge; run by .ci/run)
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"
cargo build --release --quiet
bin="$root/target/release/rheodyn"
work="$(mktemp -d /tmp/rheodyn-slurm-study.XXXXXX)"
export RHEODYN_SLURM_DIR="$work/cluster"
cleanup() { "$root/scripts/slurm-cluster.sh" stop || true; }
trap cleanup EXIT
eval "$("$root/scripts/slurm-cluster.sh" start)"
export SLURM_CONF

study="$root/cases/studies/mistuning.toml"
cd "$work"
echo "slurm_study: sbatch --array=0-3 --wait (study $study)"
sbatch --array=0-3 --wait --export="ALL,STUDY=$study,PARTS=$work/parts,RHEODYN=$bin" \
  --output="$work/slurm-%A_%a.out" "$root/scripts/sweep.sbatch"
for i in 0 1 2 3; do
  f="$work/parts/part-$i.csv"
  [ -s "$f" ] || { echo "slurm_study: FAILED: no table from array task $i" >&2; cat "$work"/slurm-*.out >&2; exit 1; }
  # every row of task i is a point with index mod 4 = i: the shard came from Slurm's variables
  awk -F, -v i="$i" 'NR > 1 && $1 % 4 != i { bad = 1 } END { exit bad }' "$f" ||
    { echo "slurm_study: FAILED: part-$i.csv holds points of another shard" >&2; exit 1; }
  echo "slurm_study: task $i: $(($(wc -l <"$f") - 1)) rows"
done
cat "$work"/slurm-*.out
"$bin" merge "$work/merged.csv" "$work"/parts/part-{0,1,2,3}.csv
"$bin" sweep "$study" --quiet -o "$work/unsharded.csv"
if cmp "$work/merged.csv" "$work/unsharded.csv"; then
  echo "slurm_study: OK: 4 Slurm array tasks merged = unsharded run, byte for byte ($(($(wc -l <"$work/merged.csv") - 1)) points)"
else
  echo "slurm_study: FAILED: merged shards differ from the unsharded run" >&2
  exit 1
fi
