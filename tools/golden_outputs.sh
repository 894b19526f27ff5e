#!/usr/bin/env bash
# Runs the CLI's main commands on shipped examples into OUT and lists a
# sha256 for every file written, so a refactor can show its outputs are
# byte-identical:  tools/golden_outputs.sh build /tmp/before ;
#                  tools/golden_outputs.sh build /tmp/after ;
#                  diff /tmp/before/MANIFEST /tmp/after/MANIFEST
# Files that carry wall-clock times are listed with their timing fields
# removed (see strip_times below).
set -u
BUILD=${1:?build dir}; OUT=${2:?output dir}
BUILD_ABS=$(cd "$BUILD" && pwd); FT=$BUILD_ABS/flaptrim
ROOT=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$OUT"; mkdir -p "$OUT"; cd "$OUT"
# the examples from one fixed place: case paths are written into outputs
ex=/tmp/flaptrim_golden_examples
rm -rf "$ex" && cp -r "$ROOT/examples" "$ex"
run() { local name=$1; shift; "$FT" "$@" >"$name.stdout" 2>"$name.stderr"; echo "$name rc=$?" >>rc.txt; }
export OMP_NUM_THREADS=1
export PATH="$BUILD_ABS:$PATH"
run info     info "$ex/drosophila.ini"
run keys     keys --markdown
run qs       qs "$ex/drosophila.ini" -o qs
run trim     trim "$ex/drosophila.ini" -o trim
run trim_fwd trim "$ex/drosophila.ini" --set "flight.speed=1 m/s" -o trim_fwd
run trim_turn trim "$ex/drosophila.ini" --set "flight.speed=0.5 m/s" --set "flight.turn_rate=540 deg/s" -o trim_turn
run sweep    sweep "$ex/drosophila.ini" --vary "flight.speed=0:0.5:1 m/s" -o sweep
run envelope envelope "$ex/drosophila.ini" -o envelope
run stab     stability "$ex/drosophila.ini" -o stab
run opt      optimize "$ex/drosophila.ini" --free kinematics.alpha_mid -o opt
run cfd      cfd "$ex/drosophila.ini" --set cfd.nx=16 --set cfd.ny=16 --set cfd.nz=16 --set cfd.box_x=3.5 --set cfd.box_y=3.5 --set cfd.box_z=3.5 --set cfd.max_cycles=1 --set cfd.min_cycles=1 -o cfd
run couple   couple "$ex/external/hover_external.ini" -o couple
run bad      trim "$ex/drosophila.ini" --set flight.speed=abc -o bad
run val      validate --smoke -o val
# timing fields vary run to run: drop lines that name them
strip_times() {
  case "$1" in
    */couple.csv) cut -d, -f1-13,15- "$1" ;;   # column 14: hf_wall_s
    *) grep -v -i -E '_time_s"|_seconds"|wall|elapsed|Generated' "$1" | sed -E 's/[0-9.]+ (s|ms)\b/T \1/g' ;;
  esac
}
find . -type f ! -name MANIFEST ! -name rc.txt | sort | while read -r f; do
  case "$f" in
    *.h5) h="size-$(stat -c %s "$f")" ;;   # HDF5 files carry timing attributes
    *.png|*.xmf) h=$(sha256sum "$f" | cut -c1-16) ;;
    *) h=$(strip_times "$f" | sha256sum | cut -c1-16) ;;
  esac
  echo "$h $f"
done >MANIFEST
cat rc.txt >>MANIFEST
