#!/usr/bin/env bash
# scripts/golden_outputs.sh [TREE] OUTDIR: the CLI outputs a refactor must not change (every
# --help and 28 commands, reproduce --json included), from TREE (default: this checkout), each
# with its exit code, in a fresh cache. Used for the line cuts of issue 17 item 7.
# Compare two runs with: diff -r OUT_A OUT_B  (only "wrote <dir>" lines may differ; none here)
set -u
if [ $# -ge 2 ]; then TREE=$(cd "$1" && pwd); OUT=$2; else TREE=$(cd "$(dirname "$0")/.." && pwd); OUT=$1; fi
if [ -e "$OUT" ] && [ -n "$(ls -A "$OUT")" ]; then
  echo "golden_outputs.sh: OUTDIR $OUT is not empty: give a new or empty folder" >&2; exit 2
fi
mkdir -p "$OUT"; OUT=$(cd "$OUT" && pwd)
export PYTHONPATH=$TREE QCAR_SYM_CACHE_DIR=$(mktemp -d /tmp/golden_cache.XXXX) PYTHONHASHSEED=0 OPENBLAS_NUM_THREADS=1 MPLBACKEND=Agg
cd "$OUT"
i=0
while IFS= read -r cmd; do
  [ -z "$cmd" ] && continue
  i=$((i+1)); f=$(printf "%03d" $i)
  echo "$cmd" > $f.cmd
  eval "python -m qcar_sym $cmd" > $f.out 2> $f.err; echo "rc $?" >> $f.out
done <<'CMDS'
--help
reproduce --help
report --help
models --help
analyse --help
optimise --help
simulate --help
sweep --help
check --help
book --help
cache --help
report
report --m1 250
models
models --json
models half
analyse
analyse --json
analyse --model half --json
analyse --model full --json
analyse --model quarter-seat
analyse --model bounce-pitch --json
analyse --json --param m1=200
analyse --m1 -3
simulate --json --road bump
simulate --json --ct 0 --road iso8608:C --duration 2
simulate --model half --json --road bump
simulate --json --controller skyhook --road bump
simulate --json --controller lqr --road iso8608:C --duration 2
simulate --json --controller fuzzy --road bump
optimise --method sqp --json
optimise --model quarter --method sqp --json
optimise --model half --method sqp --json
optimise --method ga --json
sweep --vary cs=500:3000 --designs 3 --road iso8608:C --controller passive --duration 2
sweep --vary cs=500:3000 --designs 2 --road iso8608:C --controller fuzzy --duration 2 --json
check --help
reproduce --json --out rep
CMDS
cp rep/reproduction.md reproduction.md 2>/dev/null
rm -rf rep "$QCAR_SYM_CACHE_DIR"
echo "golden: $i commands into $OUT"
