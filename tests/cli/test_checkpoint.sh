#!/usr/bin/env bash
# test_checkpoint.sh - `propcond dem --checkpoint-every N` and `--resume RUN.h5`
# (docs/reliability.md): a run killed with SIGKILL (at a known point right after a
# checkpoint, and at an arbitrary moment of a run that checkpoints all the time) or
# stopped with SIGINT resumes to records, snapshots and breakage tables
# bit-identical (h5dump %.17g) to the uninterrupted run; the checkpoint is removed
# once the run is complete; bad resumes get exit 2 and a message.
# $1 = build dir, $2 = source dir.
set -u
B=$1
S=$2
P="$B/propcond"
T=$(mktemp -d "${TMPDIR:-/tmp}/pc-ckpt.XXXXXX")
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 "$p" 2>/dev/null; done
  rm -rf "$T"
}
trap cleanup EXIT
pass=0
fail=0
ok() {
  printf "[%ss] " "$SECONDS"
  pass=$((pass + 1))
  echo "PASS $*"
}
bad() {
  printf "[%ss] " "$SECONDS"
  fail=$((fail + 1))
  echo "FAIL $*"
}
cp "$S/configs/tiny-dem.yaml" "$T/"
cd "$T" || exit 1
# every value of the datasets under PATH at full precision (no file names, no timings)
dump() { h5dump -m %.17g -d "$2" "$1" 2>&1 | grep -v '^HDF5 '; }
same() { # same A B PATH...: the datasets agree bit for bit
  local a=$1 b=$2 p
  shift 2
  for p in "$@"; do
    if ! cmp -s <(dump "$a" "$p") <(dump "$b" "$p"); then
      echo "   $p differs between $a and $b"
      return 1
    fi
    dump "$a" "$p" | grep -q "DATA {" || { echo "   $p missing"; return 1; }
  done
}
REC=(/run/records /run/snapshots/s00/positions /run/snapshots/s00/velocities /run/psd/s00)

# 0. the reference: uninterrupted runs
"$P" dem tiny-dem.yaml -o a.h5 -q --set "wall.friction=0.3" || bad "reference run failed"
BRK=(--set breakage.enabled=true --set breakage.sigma0=20MPa --set breakage.strength=weibull
  --set breakage.d_ref=0.6mm --set loading.target_stress=6MPa --set breakage.fines=remove
  --set breakage.min_diameter=0.3mm --set "records.snapshot_stresses=[5 MPa]")
frm=yes # a build without the FRM module (-DPC_FRM=OFF) skips the breakable case
"$P" --version | grep -q "frm: no" && frm=no
[ $frm = yes ] && { "$P" dem tiny-dem.yaml -o ab.h5 -q "${BRK[@]}" || bad "breakable reference run failed"; }

# 1. SIGKILL right after the 4th checkpoint (loading step 1500), then --resume
PROPCOND_TEST_KILL_AFTER_CHECKPOINT=loading:4 "$P" dem tiny-dem.yaml -o k.h5 -q --set "wall.friction=0.3" \
  --checkpoint-every 500 2>k1.err
rc=$?
h5dump -H k.h5.partial >/dev/null 2>&1 && h5dump -H k.h5.ckpt >/dev/null 2>&1 && readable=yes || readable=no
# info points the way: on the missing store, and on the checkpoint itself
if "$P" info k.h5 2>&1 | grep -q "k.h5.ckpt exists: continue the run with propcond dem --resume k.h5" &&
  "$P" info k.h5.ckpt | grep -q "^checkpoint: loading step 1500, .*propcond dem --resume k.h5"; then
  ok "info on the killed run and on its checkpoint names the resume command"
else
  bad "info after the kill: $("$P" info k.h5 2>&1 | tr '\n' '|') $("$P" info k.h5.ckpt | head -3 | tr '\n' '|')"
fi
"$P" dem --resume k.h5 >k2.out 2>k2.err
rc2=$?
if [ $rc -eq 137 ] && [ $readable = yes ] && [ $rc2 -eq 0 ] && grep -q "resumed from k.h5.ckpt at loading step 1500" k2.out &&
  [ ! -e k.h5.ckpt ] && same a.h5 k.h5 "${REC[@]}"; then
  ok "kill -9 after checkpoint 4: k.h5.partial and k.h5.ckpt read by h5dump; resumed at step 1500, records/snapshot/psd identical, checkpoint removed"
else
  bad "kill-after-checkpoint: rc $rc, readable $readable, resume rc $rc2: $(tr '\n' '|' <k2.err) $(tr '\n' '|' <k2.out)"
fi

# 1a. SIGKILL inside the pack preparation (after its 3rd checkpoint, preparation step 15000,
#     in the settling), then --resume: the preparation goes on where it was
PROPCOND_TEST_KILL_AFTER_CHECKPOINT=preparation:3 "$P" dem tiny-dem.yaml -o kp.h5 -q --set "wall.friction=0.3" \
  --checkpoint-every 5000 2>/dev/null
rc=$?
"$P" info kp.h5.ckpt | grep -q "^checkpoint: preparation step 15000 (every 5000 steps)" || bad "info on a preparation checkpoint"
"$P" dem --resume kp.h5 >kp2.out 2>kp2.err
rc2=$?
if [ $rc -eq 137 ] && [ $rc2 -eq 0 ] && grep -q "resumed from kp.h5.ckpt at preparation step 15000" kp2.out &&
  same a.h5 kp.h5 "${REC[@]}"; then
  ok "kill -9 inside the preparation (step 15000): resumed there, records/snapshot/psd identical"
else
  bad "kill in preparation: rc $rc, resume rc $rc2: $(tr '\n' '|' <kp2.err) $(tr '\n' '|' <kp2.out)"
fi

# 1b. a resumed run killed again, resumed again: it keeps checkpointing at the first run's
#     interval (--set overrides come back from the checkpoint too)
PROPCOND_TEST_KILL_AFTER_CHECKPOINT=loading:3 "$P" dem tiny-dem.yaml -o c.h5 -q --set "wall.friction=0.3" \
  --checkpoint-every 400 2>/dev/null
rc=$?
PROPCOND_TEST_KILL_AFTER_CHECKPOINT=loading:3 "$P" dem --resume c.h5 -q 2>/dev/null
rc2=$?
"$P" dem --resume c.h5 >c3.out 2>c3.err
rc3=$?
if [ $rc -eq 137 ] && [ $rc2 -eq 137 ] && [ $rc3 -eq 0 ] && grep -q "at loading step 2000" c3.out &&
  same a.h5 c.h5 "${REC[@]}"; then
  ok "killed, resumed, killed again, resumed at step 2000: identical"
else
  bad "chain: rc $rc/$rc2/$rc3: $(tr '\n' '|' <c3.err)"
fi

# 2. the same with breakage (Weibull draws, fines removed): killed after checkpoint 10 (step 13500)
if [ $frm = yes ]; then
PROPCOND_TEST_KILL_AFTER_CHECKPOINT=loading:10 "$P" dem tiny-dem.yaml -o kb.h5 -q "${BRK[@]}" --checkpoint-every 1500 2>kb1.err
rc=$?
"$P" dem --resume kb.h5.partial >kb2.out 2>kb2.err
rc2=$?
fi
if [ $frm = no ]; then
  echo "(breakable case skipped: built without FRM)"
elif [ $rc -eq 137 ] && [ $rc2 -eq 0 ] && grep -q "at loading step 13500" kb2.out &&
  same ab.h5 kb.h5 /run/records /run/breakage/events /run/breakage/series /run/breakage/holds /run/psd/s00; then
  ok "breakable, kill -9 after checkpoint 10: records and breakage tables identical ($("$P" info kb.h5 | grep -m1 '@events'))"
else
  bad "breakable kill: rc $rc, resume rc $rc2: $(tr '\n' '|' <kb2.err)"
fi

# 3. SIGKILL at an arbitrary moment of a run that checkpoints every 200 steps (most of
#    its time is spent writing checkpoints, so the kill usually lands inside one):
#    the resume uses the last complete checkpoint.
vel=0.02
for attempt in 1 2 3; do
  "$P" dem tiny-dem.yaml -o r.h5 -q --set "loading.velocity=$vel m/s" --checkpoint-every 200 2>/dev/null &
  pid=$!
  pids+=("$pid")
  for _ in $(seq 1 600); do
    [ -e r.h5.ckpt ] && break
    kill -0 $pid 2>/dev/null || break
    sleep 0.05
  done
  sleep 0.$((RANDOM % 5 + 3))
  kill -9 $pid 2>/dev/null
  wait $pid 2>/dev/null
  rc=$?
  inside=no
  [ -e r.h5.ckpt.partial ] && inside=yes
  [ $rc -eq 137 ] && break
  rm -f r.h5 r.h5.ckpt r.h5.partial # finished before the kill: again, slower
  vel=$(awk -v v=$vel 'BEGIN { print v / 4 }')
done
"$P" dem tiny-dem.yaml -o ra.h5 -q --set "loading.velocity=$vel m/s"
"$P" dem --resume r.h5 >r2.out 2>r2.err
rc2=$?
if [ $rc -eq 137 ] && [ $rc2 -eq 0 ] && same ra.h5 r.h5 /run/records; then
  ok "kill -9 at a random moment (velocity $vel m/s; inside a checkpoint write: $inside): $(grep -o 'resumed.*' r2.out), records identical"
else
  bad "random kill: rc $rc, resume rc $rc2: $(tr '\n' '|' <r2.err)"
fi

# 4. SIGINT with checkpoints: stops with a checkpoint at that step and says how to resume
"$P" dem tiny-dem.yaml -o i.h5 --set "loading.velocity=0.002 m/s" --checkpoint-every 100000 >/dev/null 2>i1.err &
pid=$!
pids+=("$pid")
for _ in $(seq 1 600); do # the checkpoint at the start of loading, then a moment more
  [ -e i.h5.ckpt ] && break
  kill -0 $pid 2>/dev/null || break
  sleep 0.05
done
sleep 0.3
# a resume (or the same run) started while the run still goes on is refused and leaves the
# running store alone (libhdf5 would truncate it before noticing the other process's lock)
size0=$(stat -c %s i.h5.partial 2>/dev/null)
"$P" dem --resume i.h5 >/dev/null 2>i0.err
rc0=$?
size1=$(stat -c %s i.h5.partial 2>/dev/null)
if [ $rc0 -eq 1 ] && grep -q "i.h5.partial is open in another process" i0.err && [ "${size1:-0}" -ge "${size0:-1}" ] &&
  [ "${size1:-0}" -gt 0 ]; then
  ok "resume while the run goes on: exit 1, 'open in another process', its store untouched ($size0 -> $size1 bytes)"
else
  bad "concurrent resume: rc $rc0, size $size0 -> $size1: $(tr '\n' '|' <i0.err)"
fi
kill -INT $pid 2>/dev/null
wait $pid
rc=$?
"$P" dem tiny-dem.yaml -o ia.h5 -q --set "loading.velocity=0.002 m/s"
"$P" dem --resume i.h5 >i2.out 2>i2.err
rc2=$?
if [ $rc -eq 1 ] && grep -q "propcond dem --resume i.h5" i1.err && [ $rc2 -eq 0 ] && same ia.h5 i.h5 /run/records; then
  ok "SIGINT: exit 1 with the resume command; $(grep -o 'resumed.*' i2.out), records identical"
else
  bad "sigint: rc $rc, resume rc $rc2: $(tail -2 i1.err | tr '\n' '|') $(tr '\n' '|' <i2.err)"
fi

# 5. refusals: exit 2 with the reason
expect2() { # expect2 NAME PATTERN ARGS...
  local name=$1 pat=$2
  shift 2
  "$P" "$@" >/dev/null 2>e.err
  local rc=$?
  if [ $rc -eq 2 ] && grep -q -- "$pat" e.err; then ok "$name: exit 2, '$pat'"; else bad "$name: rc $rc: $(tr '\n' '|' <e.err)"; fi
}
expect2 "resume without a checkpoint" "no checkpoint nothing.h5.ckpt" dem --resume nothing.h5
expect2 "resume of a complete run" "the run is complete" dem --resume a.h5
expect2 "resume with a config" "takes no CONFIG" dem tiny-dem.yaml --resume a.h5
expect2 "negative interval" "allowed range is N >= 1" dem tiny-dem.yaml -o n.h5 --checkpoint-every -5
cp a.h5 f.h5.ckpt
expect2 "a store that is not a checkpoint" "not a DEM checkpoint" dem --resume f.h5
head -c 3000 /dev/urandom >g.h5.ckpt
expect2 "garbage as a checkpoint" "g.h5.ckpt" dem --resume g.h5
[ ! -e n.h5 ] && [ ! -e f.h5 ] && [ ! -e g.h5 ] && ok "refused resumes wrote nothing" || bad "a refused resume wrote a store"

echo "checkpoint: $pass passed, $fail failed"
[ $fail -eq 0 ]
