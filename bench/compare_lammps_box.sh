#!/usr/bin/env bash
# Runs LAMMPS SPH and pierflow's benchmark on the same fully periodic box of N^3 fluid particles
# (bench_dam_break --box N; bench/lammps/box.in) back to back, at 1 and 2 cores (LAMMPS on 1 and
# 2 MPI ranks, pierflow on 1 and 2 threads), and prints for each code its particle-steps per
# second, its 2-core speed-up and the time per step the second core costs it (the 2-core step
# time less half the 1-core one), with pierflow / LAMMPS. A small box shows how each code's
# speed-up depends on what the cores exchange every step, next to how much work it has to share.
#
# usage: bench/compare_lammps_box.sh LAMMPS_BIN [N=22] [STEPS=1000] [ROUNDS=1]
#   LAMMPS_BIN: the lmp_sph binary the peer case's build.sh made (its SPH package); mpirun must
#               be on the PATH. PIERFLOW_BUILD_DIR (default build) must hold bench/.
# Each round runs LAMMPS then pierflow; the medians over rounds are printed last.
set -euo pipefail
cd "$(dirname "$0")/.."
# shellcheck source=bench/median.sh
source bench/median.sh
lmp=${1:?usage: bench/compare_lammps_box.sh LAMMPS_BIN [N] [STEPS] [ROUNDS]}
n=${2:-22}
steps=${3:-1000}
rounds=${4:-1}
bench=${PIERFLOW_BUILD_DIR:-build}/bench/bench_dam_break
input=$PWD/bench/lammps/box.in
[ -x "$bench" ] || { echo "no $bench: build pierflow first (cmake --build build)"; exit 2; }
[ -x "$lmp" ] || { echo "no LAMMPS binary $lmp"; exit 2; }

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
log=$work/rounds
# the loop time of a LAMMPS log, in seconds
loop_s() { awk '/^Loop time/ {print $4}' "$1"; }
for ((r = 1; r <= rounds; ++r)); do
  (cd "$work" && OMP_NUM_THREADS=1 "$lmp" -in "$input" -var n "$n" -var nsteps "$steps" \
    -log np1 -screen none)
  (cd "$work" && OMP_NUM_THREADS=1 mpirun --allow-run-as-root -np 2 --bind-to core "$lmp" \
    -in "$input" -var n "$n" -var nsteps "$steps" -log np2 -screen none)
  echo "lammps 1 $(loop_s "$work/np1")" | tee -a "$log"
  echo "lammps 2 $(loop_s "$work/np2")" | tee -a "$log"
  for t in 1 2; do
    # the loop time from the particle-steps per second, which the benchmark prints to 4 digits
    rate=$(OMP_NUM_THREADS=$t OMP_PROC_BIND=close "$bench" --box "$n" --steps "$steps" \
      --threads "$t" --effects artificial-viscosity |
      sed -n "s/^threads $t: \([0-9.e+]*\) particle-steps.*/\1/p")
    awk -v t="$t" -v r="$rate" -v n="$n" -v s="$steps" \
      'BEGIN { printf "pierflow %d %.4f\n", t, n * n * n * s / r }' | tee -a "$log"
  done
done

particles=$((n * n * n))
echo
echo "periodic box of $particles particles, medians over $rounds round(s) of $steps steps:"
for code in lammps pierflow; do
  t1=$(grep "^$code 1 " "$log" | awk '{print $3}' | median)
  t2=$(grep "^$code 2 " "$log" | awk '{print $3}' | median)
  awk -v c="$code" -v t1="$t1" -v t2="$t2" -v n="$particles" -v s="$steps" 'BEGIN {
    printf "%-8s 1 core %.3e, 2 cores %.3e particle-steps/s; speed-up %.3f; the second core costs %.0f us a step\n",
           c, n * s / t1, n * s / t2, t1 / t2, 1e6 * (t2 - t1 / 2) / s }'
done
for t in 1 2; do
  l=$(grep "^lammps $t " "$log" | awk '{print $3}' | median)
  p=$(grep "^pierflow $t " "$log" | awk '{print $3}' | median)
  awk -v t="$t" -v l="$l" -v p="$p" 'BEGIN { printf "%d core(s): pierflow / LAMMPS = %.2f\n", t, l / p }'
done
