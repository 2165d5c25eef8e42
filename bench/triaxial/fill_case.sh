#!/usr/bin/env bash
# Fills a case template's @DATA@ (the data file's name, beside the case), @XLO@ ... @ZHI@ (its
# box) and @STRAIN@ from a LAMMPS data file: fill_case.sh TEMPLATE DATA STRAIN > CASE
set -euo pipefail
box() { awk -v a="$1" -v k="$2" '$3 == a "lo" && $4 == a "hi" {print $k}' "$3"; }
sed -e "s|@DATA@|$(basename "$2")|" -e "s|@STRAIN@|$3|" \
    -e "s|@XLO@|$(box x 1 "$2")|" -e "s|@XHI@|$(box x 2 "$2")|" \
    -e "s|@YLO@|$(box y 1 "$2")|" -e "s|@YHI@|$(box y 2 "$2")|" \
    -e "s|@ZLO@|$(box z 1 "$2")|" -e "s|@ZHI@|$(box z 2 "$2")|" "$1"
