#!/usr/bin/env bash
# Each crafted numerical fault (tests/cli/fault_cases, "# expect: <kind>") must stop the run with
# exit status 3 and a message naming the fault, and leave run.json (status "failed", the fault),
# a last VTK frame and checkpoint_at_fault.bin for inspection.
set -u
mpsdem="$1"
dir="$(cd "$(dirname "$0")" && pwd)/fault_cases"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
for case in "$dir"/*.toml; do
  name="$(basename "$case" .toml)"
  expect="$(sed -n 's/^# expect: //p' "$case")"
  out="$tmp/$name"
  msg="$("$mpsdem" run "$case" --out "$out" -q --threads 1 2>&1 >/dev/null)"
  rc=$?
  problems=()
  [ $rc -eq 3 ] || problems+=("exit status $rc, expected 3")
  grep -qF -- "$expect" <<<"$msg" || problems+=("message lacks '$expect'")
  grep -q '"status": "failed"' "$out/run.json" 2>/dev/null || problems+=("run.json status")
  [ -s "$out/checkpoint_at_fault.bin" ] || problems+=("no checkpoint_at_fault.bin")
  last="$(ls "$out"/frames/*.vtp 2>/dev/null | tail -1)"
  { [ -n "$last" ] && grep -q "$(basename "$last")" "$out/series.pvd"; } || problems+=("no last frame in series.pvd")
  if [ ${#problems[@]} -gt 0 ]; then
    echo "FAIL $name: ${problems[*]}: $msg"; failures=$((failures+1))
  else
    echo "ok   $name: $msg"
  fi
done
# With numerics.remove_escaped_fluid the same escape is not a fault: the particles are removed,
# counted in run.json, and the run completes.
out="$tmp/removed"
if "$mpsdem" run "$dir/left_domain.toml" --out "$out" -q --threads 1 --set numerics.remove_escaped_fluid=true \
    --set time.end=0.15 --set output.interval=0.05 >/dev/null 2>&1 && grep -q '"fluid_removed": [1-9]' "$out/run.json"; then
  echo "ok   remove_escaped_fluid: $(grep -o '"fluid_removed": [0-9]*' "$out/run.json")"
else
  echo "FAIL remove_escaped_fluid: $(tail -3 "$out/run.json" 2>/dev/null)"; failures=$((failures+1))
fi
[ $failures -eq 0 ]
