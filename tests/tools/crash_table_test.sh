#!/usr/bin/env bash
# tools/crash_table.py on a hand-written agent table whose every share is known: the crash
# kinds (a wreck, the same way, crossing), the groups and the spawn cadence.
set -u
tool="$1"
passed=0; failed=0
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
ok() { echo "ok: $*"; passed=$((passed + 1)); }
bad() { echo "FAIL: $*"; failed=$((failed + 1)); }
h="episode,seed,agent,spawn_step,spawn_x,spawn_y,spawn_lane,route,end_step,event,x,y,heading,speed,end_road,end_lane,partner,partner_distance"
{
  echo "$h"
  # 0 and 1 run into each other going the same way at step 40; 2 drives into 0's wreck at
  # step 50; 3 and 4 cross at step 60 (headings 90 deg apart); 5 arrives; 6 still drives.
  echo "0,0,0,0,0,0,0,a_in a_left b_out,40,crash_vehicle,0,0,0.00,1,a_in,a_in.0,1,4.0"
  echo "0,0,1,0,0,0,0,a_in a_left b_out,40,crash_vehicle,0,0,0.10,1,a_in,a_in.0,0,4.0"
  echo "0,0,2,20,0,0,0,a_in a_right c_out,50,crash_vehicle,0,0,0.00,1,a_in,a_in.0,0,4.5"
  echo "0,0,3,0,0,0,0,b_in b_left c_out,60,crash_vehicle,0,0,1.57,1,b_left,b_left.0,4,3.0"
  echo "0,0,4,0,0,0,0,c_in c_left a_out,60,crash_vehicle,0,0,0.00,1,c_left,c_left.0,3,3.0"
  echo "0,0,5,30,0,0,0,a_in a_left b_out,90,success,0,0,0.00,1,b_out,b_out.0,-1,-1"
  echo "1,1,0,0,0,0,0,a_in a_left b_out,-1,none,0,0,0.00,1,a_in,a_in.0,-1,-1"
  echo "1,1,1,0,0,0,0,b_in b_left c_out,70,out_of_road,0,0,0.00,1,b_left,b_left.0,-1,-1"
} > "$dir/a.csv"
out=$(/usr/bin/python3 "$tool" "$dir/a.csv")
grep -qF "2 episodes, 4.0 agents per episode" <<< "$out" && ok "agents per episode" || bad "agents: $out"
grep -qF "| a_in > a_left > b_out | 4 | 25.0 | 50.0 | 0.0 | 0.0 | 25.0 | 0.0 / 100.0 / 0.0 |" <<< "$out" \
  && ok "a route's shares, same-way crashes" || bad "route a_left: $out"
grep -qF "| a_in > a_right > c_out | 1 | 0.0 | 100.0 | 0.0 | 0.0 | 0.0 | 100.0 / 0.0 / 0.0 |" <<< "$out" \
  && ok "a crash into a wreck" || bad "route a_right: $out"
grep -qF "| all | 8 | 12.5 | 62.5 | 0.0 | 12.5 | 12.5 | 20.0 / 40.0 / 40.0 |" <<< "$out" \
  && ok "all agents, crossing crashes" || bad "all: $out"
# a_in: 5 agents over 2 episodes, respawns at 20 and 30 in episode 0 (one gap of 10 steps).
grep -qF "| a_in | 2.5 | 1.0 | 10.0 |" <<< "$out" && ok "spawn cadence" || bad "cadence: $out"
out=$(/usr/bin/python3 "$tool" "$dir/a.csv" --by end_road)
grep -qF "| b_left | 2 | 0.0 | 50.0 | 0.0 | 50.0 | 0.0 | 0.0 / 0.0 / 100.0 |" <<< "$out" \
  && ok "--by end_road" || bad "end_road: $out"
# With the contact columns (crash_done false): 0 and 1 touched a car and drove on; 0
# arrived, 1 left the road. Gzipped.
{
  echo "$h,car_contact_steps,first_contact_step"
  echo "0,0,0,0,0,0,0,a_in a_left b_out,90,success,0,0,0.00,1,b_out,b_out.0,-1,-1,3,20"
  echo "0,0,1,0,0,0,0,a_in a_left b_out,70,out_of_road,0,0,0.00,1,a_left,a_left.0,-1,-1,1,20"
  echo "0,0,2,0,0,0,0,b_in b_left c_out,80,success,0,0,0.00,1,c_out,c_out.0,-1,-1,0,-1"
  echo "0,0,3,0,0,0,0,b_in b_left c_out,-1,none,0,0,0.00,1,b_in,b_in.0,-1,-1,0,-1"
} | gzip > "$dir/c.csv.gz"
out=$(/usr/bin/python3 "$tool" "$dir/c.csv.gz")
grep -qF "2 agents (50.0 %) touched a car; of them 50.0 % arrived, 0.0 % crashed, 50.0 % left the road, 0.0 % did not end; 2.0 contact steps each" <<< "$out" \
  && ok "contacts, gzipped" || bad "contacts: $out"
grep -qF "touched a car" <<< "$(/usr/bin/python3 "$tool" "$dir/a.csv")" && bad "contacts line without the columns" \
  || ok "no contacts line without the columns"
echo "x,y" > "$dir/bad.csv"
/usr/bin/python3 "$tool" "$dir/bad.csv" > /dev/null 2> "$dir/err"; rc=$?
[ $rc -ne 0 ] && grep -q "crash_table: error: .* is not a" "$dir/err" && ok "another table refused" \
  || bad "bad table: rc $rc, $(cat "$dir/err")"
/usr/bin/python3 "$tool" "$dir/missing.csv" > /dev/null 2> "$dir/err"; rc=$?
[ $rc -ne 0 ] && grep -q "crash_table: error" "$dir/err" && ok "a missing file refused" \
  || bad "missing: rc $rc, $(cat "$dir/err")"
echo "$passed passed, $failed failed"; [ $failed -eq 0 ]
