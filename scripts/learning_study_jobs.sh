#!/bin/bash
# The learning study's bodies, one line each: a label, then the genome file. The 20-module
# comparison's bests (generative, then direct) in run order, then the farthest-pick lineages'
# last picks (seeds 1 to 12, 8 generations of 20 s).
for k in $(seq 0 11); do
  for enc in grn direct; do
    f=study/gvd/$enc-20/run-$k/best.ron
    [ -f $f ] && echo "$enc-20/run-$k $f"
  done
done
for s in $(seq 1 12); do
  f=$(ls lineages/seed-$s/gen7-robot*.ron 2>/dev/null | head -1)
  [ -n "$f" ] && echo "farthest/seed-$s $f"
done
