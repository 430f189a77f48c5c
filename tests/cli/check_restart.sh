#!/usr/bin/env bash
# Runs that are stopped and resumed give the results of the uninterrupted run, bitwise (same
# thread count): stopped after N steps, stopped by SIGTERM, and killed with SIGKILL at random
# moments (then resumed from the last checkpoint). A killed run leaves only complete files.
# Case: the Heinrich subaerial slide at l0 = 0.02 m (fluid, a body and DEM contact from t = 0).
set -u
mpsdem="$1"
case_file="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
failures=0
fail() { echo "FAIL $*"; failures=$((failures+1)); }
# The water settled and the wedge held for 0.05 s only (100 steps), so the stop after 150 steps falls
# in the coupled slide and the signals at random moments in the settling or the slide.
S=(--set numerics.spacing=0.02 --set time.dt= --set time.cfl=0.2 --set time.dt_max=5e-4 --set time.end=0.3
   --set "bodies[0].release_time=0.05" --set time.settle_until=0.05
   --set output.interval=0.05 --set checkpoint.every_steps=40 -q --threads 1)

same_results() {  # $1 $2: run folders
  local ok=0
  for f in bodies/wedge.csv probes/gauge_x1p5.csv probes/gauge_x2p5.csv series.pvd frames/frame_00006.vtp; do
    cmp -s "$1/$f" "$2/$f" || { echo "  $f differs"; ok=1; }
  done
  return $ok
}

"$mpsdem" run "$case_file" --out "$tmp/full" "${S[@]}" || fail "uninterrupted run"

# 1. Stopped after 150 steps, resumed.
"$mpsdem" run "$case_file" --out "$tmp/staged" "${S[@]}" --stop-after 150 2>/dev/null
rc=$?
[ $rc -eq 0 ] || fail "--stop-after exit status $rc"
grep -q '"status": "interrupted"' "$tmp/staged/run.json" || fail "--stop-after: run.json status"
"$mpsdem" resume "$tmp/staged" -q --threads 1 || fail "resume after --stop-after"
if same_results "$tmp/full" "$tmp/staged"; then echo "ok   stop after 150 steps + resume = uninterrupted"; else fail "stop-after + resume differs"; fi

# 2. SIGTERM: checkpoint, exit 128 + 15, resume.
"$mpsdem" run "$case_file" --out "$tmp/term" "${S[@]}" 2>"$tmp/term.err" &
pid=$!
sleep 2
kill -TERM $pid
wait $pid
rc=$?
if [ $rc -eq 143 ] && grep -q "mpsdem resume" "$tmp/term.err"; then
  "$mpsdem" resume "$tmp/term" -q --threads 1 || fail "resume after SIGTERM"
  if same_results "$tmp/full" "$tmp/term"; then echo "ok   SIGTERM + resume = uninterrupted"; else fail "SIGTERM + resume differs"; fi
elif [ $rc -eq 0 ]; then
  echo "skip SIGTERM: the run finished before the signal"
else
  fail "SIGTERM: exit status $rc: $(cat "$tmp/term.err")"
fi

# 3. SIGKILL at random moments: every file left is complete; resume from the last checkpoint.
"$mpsdem" run "$case_file" --out "$tmp/kill" "${S[@]}" &
pid=$!
sleep 1.$((RANDOM % 9))
kill -KILL $pid
wait $pid 2>/dev/null
for f in "$tmp"/kill/frames/*.vtp; do
  [ "$(tail -c 11 "$f")" = "</VTKFile>" ] || [ "$(tail -c 12 "$f" | head -c 11)" = "</VTKFile>" ] || fail "killed run left a partial frame $f"
done
for f in "$tmp"/kill/probes/*.csv "$tmp"/kill/bodies/*.csv; do
  [ -f "$f" ] || continue
  cols="$(grep -v '^#' "$f" | awk -F, '{print NF}' | sort -u | wc -l)"
  [ "$cols" -le 1 ] || fail "killed run left a torn CSV $f"
done
if [ -f "$tmp/kill/checkpoint.bin" ]; then
  "$mpsdem" resume "$tmp/kill" -q --threads 1 || fail "resume after SIGKILL"
  if same_results "$tmp/full" "$tmp/kill"; then echo "ok   SIGKILL + resume = uninterrupted"; else fail "SIGKILL + resume differs"; fi
  [ -z "$(find "$tmp/kill" -name '*.tmp')" ] || fail "temporary files left after resume"
else
  echo "skip SIGKILL resume: killed before the first checkpoint"
fi

# 4. Resume refuses a folder without a checkpoint, and a checkpoint of another case.
mkdir -p "$tmp/empty"
"$mpsdem" resume "$tmp/empty" -q 2>/dev/null && fail "resume of an empty folder succeeded"
cp "$tmp/full/case.toml" "$tmp/other.toml"
sed -i 's/^end = .*/end = 0.25/' "$tmp/staged/case.toml"
msg="$("$mpsdem" resume "$tmp/staged" -q 2>&1)" && fail "resume with an edited case.toml succeeded"
grep -q "another case" <<<"$msg" || fail "resume with an edited case: message '$msg'"
echo "ok   resume refuses a missing checkpoint and an edited case"

[ $failures -eq 0 ] && echo "all restart checks passed" || echo "$failures restart check(s) failed"
[ $failures -eq 0 ]
