#!/usr/bin/env bash
# The thesis-protocol tripod row's deviations measured one at a time (robots/steve/README.md,
# deviation list entries 10 and 11): the GA's crossover (one child, as thesis.md line 495, or two
# complementary children) crossed with the search space (the protocol with a trainable cycle,
# the protocol at the fixed 360-step cycle, and tripod_free.toml's 18 genes). Each cell is what
# `gaitlab table` does for its trained tripod row: GA, population 10, 20 generations, fitness
# eq. (19), seeds 1-5, the seed of median best fitness walked again. Prints one CSV row per cell.
# Usage: tools/tripod_protocol_study.sh WORK_DIR [GAITLAB]   (about 10 min on 2 cores)
set -euo pipefail
work=${1:?usage: tools/tripod_protocol_study.sh WORK_DIR [GAITLAB]}
gaitlab=${2:-build/gaitlab}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"
spaces=$root/robots/steve/spaces
# The protocol at the fixed cycle: tripod.toml with cycle_steps fixed at its default.
awk '{print} /^name = "cycle_steps"/{fix=1} fix && /^upper/{print "free = false"; fix=0}' \
  "$spaces/tripod.toml" >"$work/tripod_fixed_cycle.toml"
basic=$("$gaitlab" walk --gait basic --json | python3 -c 'import json,sys; print(json.load(sys.stdin)["speed_mps"])')
echo "crossover,space,median_seed,best_fitness,speed_mps,ratio_to_basic,rotation_deg,gyro_deg,slip_ratio"
for crossover in one_child two_children; do
  for space in tripod tripod_fixed_cycle tripod_free; do
    file=$spaces/$space.toml
    [ "$space" = tripod_fixed_cycle ] && file=$work/tripod_fixed_cycle.toml
    for seed in 1 2 3 4 5; do
      out=$work/$crossover-$space/seed$seed
      [ -f "$out/best.toml" ] || "$gaitlab" optimise --gait tripod --optimiser ga --objectives fitness \
        --generations 20 --seed "$seed" --space "$file" --set crossover=$crossover --quiet \
        --out "$out" >/dev/null
    done
    python3 - "$gaitlab" "$work/$crossover-$space" "$crossover" "$space" "$basic" <<'PY'
import csv, json, subprocess, sys
gaitlab, folder, crossover, space, basic = sys.argv[1:]
best = []
for seed in range(1, 6):
    rows = [r for r in csv.DictReader(l for l in open(f"{folder}/seed{seed}/history.csv") if not l.startswith("#"))]
    best.append((float(rows[-1]["best"]), seed))
fit, seed = sorted(best)[2]
w = json.loads(subprocess.run([gaitlab, "walk", "--params", f"{folder}/seed{seed}/best.toml", "--json"],
                              check=True, capture_output=True, text=True).stdout)
print(f"{crossover},{space},{seed},{fit:.2f},{w['speed_mps']:.4f},{w['speed_mps'] / float(basic):.2f},"
      f"{w['rotation_deg']:.1f},{w['gyro_deg']:.1f},{w['slip_ratio']:.3f}")
PY
  done
done
