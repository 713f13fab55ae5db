#!/bin/bash
# Minimum over REPS runs of eikonal_block's set-up/solve CPU and wall times (one line).
# usage: bench/eikonal/min_time.sh BUILD/bench/eikonal/eikonal_block N THREADS REPS [--scheme plain ...]
bin=$1; n=$2; th=$3; reps=$4; shift 4
for i in $(seq $reps); do nice $bin $n --threads $th "$@"; done | /usr/bin/python3 -c "
import json,sys
txt=sys.stdin.read(); dec=json.JSONDecoder(); i=0; js=[]
while i < len(txt):
    while i < len(txt) and txt[i].isspace(): i+=1
    if i>=len(txt): break
    j,i=dec.raw_decode(txt,i); js.append(j)
m=lambda k: min(j[k] for j in js)
print('$(basename $bin) n=$n th=$th reps=$reps setup_cpu %.3f solve_cpu %.3f setup_wall %.3f solve_wall %.3f rounds %d upd/node %.3f gt24 %.5f'%(m('setup_cpu'),m('solve_cpu'),m('setup_wall'),m('solve_wall'),js[0]['rounds'],js[0]['updates_per_node'],js[0]['bands'][3]['max_rel']))
"
