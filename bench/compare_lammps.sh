#!/usr/bin/env bash
# Runs the LAMMPS SPH peer and pierflow's benchmark on the same 3-D dam break (101,688
# particles, docs/performance.md) back to back, and prints particle-steps per second of each and
# their ratio at 1 and 2 cores (LAMMPS on 1 and 2 MPI ranks, pierflow on 1 and 2 threads).
#
# usage: bench/compare_lammps.sh PEER_DIR [STEPS=1000] [ROUNDS=1]
#   PEER_DIR: the LAMMPS peer's folder (its run.sh and in.db3d); LAMMPS must be built already
#             (PEER_DIR/build.sh), and PIERFLOW_BUILD_DIR (default build) must hold bench/.
# Each round runs LAMMPS then pierflow; the medians over rounds are printed last.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=bench/median.sh
source bench/median.sh
peer=${1:?usage: bench/compare_lammps.sh PEER_DIR [STEPS] [ROUNDS]}
steps=${2:-1000}
rounds=${3:-1}
bench=${PIERFLOW_BUILD_DIR:-build}/bench/bench_dam_break
[ -x "$bench" ] || { echo "no $bench: build pierflow first (cmake --build build)"; exit 2; }
[ -x "$peer/run.sh" ] || { echo "no $peer/run.sh"; exit 2; }

log=$(mktemp)
trap 'rm -f "$log"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  bash "$peer/run.sh" "$steps" 2.6 1 | tee -a "$log"
  for t in 1 2; do
    OMP_NUM_THREADS=$t OMP_PROC_BIND=close "$bench" --steps "$steps" --threads "$t" \
      --effects artificial-viscosity | grep -E "^threads $t: [0-9.e+]+ particle-steps" |
      sed "s/^/pierflow /" | tee -a "$log"
  done
done

echo
echo "medians over $rounds round(s), $steps steps each:"
for t in 1 2; do
  l=$(grep "^lammps ranks=$t " "$log" | sed 's/.*particle_steps_per_s=//' | median)
  p=$(grep "^pierflow threads $t:" "$log" | awk '{print $4}' | median)
  awk -v t="$t" -v l="$l" -v p="$p" 'BEGIN {
    printf "%d core(s): LAMMPS %.3e, pierflow %.3e particle-steps/s, pierflow / LAMMPS = %.2f\n",
           t, l, p, p / l }'
done
