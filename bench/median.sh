# shellcheck shell=bash
# Sourced by the comparison scripts: median prints the median of the numbers on its input, one
# per line.
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
