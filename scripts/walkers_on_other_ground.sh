#!/bin/bash
# Walkers on other ground: each flat best scored on flat, steps, rough and push, one 20 s drop as
# evolve scores it (control --sim --seconds 15: 15 s after the 5 s settle). A JSON line per body and task; run again, it does only what is missing.
out=scores.jsonl
touch $out
for f in study/flat/*/run-*/best.ron study/gvd/*-*/run-*/best.ron; do
  for t in flat steps rough push; do
    key="$f $t"
    grep -qF "\"key\": \"$key\"" $out && continue
    watchmaker control "$f" --sim --seconds 15 --task $t --json \
      | python3 -c "import sys,json; d=json.load(sys.stdin); print(json.dumps({'key': '$key', 'task': d['task'], 'fitness': d['fitness']}))" >> $out
  done
done
