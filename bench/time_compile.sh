#!/bin/bash
# A compiler launcher that logs each compilation's wall time, to see where a
# build's time goes:
#
#   TIME_COMPILE_LOG=/tmp/times.log cmake -S . -B /tmp/b \
#       -DCMAKE_CXX_COMPILER_LAUNCHER=$PWD/bench/time_compile.sh
#   cmake --build /tmp/b -j2
#   sort -rn /tmp/times.log | head          # the slowest files
#   awk '{s += $1} END {print s}' /tmp/times.log   # compile CPU in total
#
# Each line: seconds, then the object file (-o).
log=${TIME_COMPILE_LOG:-/tmp/pistonopt-compile-times.log}
start=$(date +%s.%N)
"$@"
status=$?
end=$(date +%s.%N)
out=""
for ((i = 1; i <= $#; i++)); do
  if [[ "${!i}" == "-o" ]]; then
    j=$((i + 1))
    out="${!j}"
  fi
done
echo "$(echo "$end - $start" | bc) $out" >> "$log"
exit $status
