#!/bin/sh
# Fixtures of the browser tests (tests/report/CMakeLists.txt): sh make_fixtures.sh PRPS NODE SRC OUT
# A 20 s end-to-end run, the hand-made three-canopy run and an 8-run campaign, each with its
# report.html written by `prps report`.
set -e
prps=$1 node=$2 src=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
# The shipped end-to-end case cut at 20 s (deployment, reefed and full inflation, descent).
sed 's/^end_time_s *=.*/end_time_s = 20.0/' "$src/scenarios/end_to_end.toml" > "$out/e2e_20s.toml"
"$prps" run "$out/e2e_20s.toml" -o "$out/run" --no-wall-time > /dev/null
"$prps" report "$out/run"
"$node" "$src/report/test/make_cluster_run.mjs" "$out/cluster"
"$prps" report "$out/cluster"
"$prps" mc "$src/tests/report/data/campaign.toml" -o "$out/mc" -j 2 --no-plot > /dev/null
"$prps" report "$out/mc" --worst 3
