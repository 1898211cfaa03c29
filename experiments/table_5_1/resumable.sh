# Sourced by the Table 5.1 training scripts: one resumable training run and its evaluation.
#   train_and_eval RLNAV SCENARIO ALGO SEED LIMIT OUT EVAL
# A run whose summary.json says threshold_reached or episode_limit is done; any other (stopped by
# its 60-minute slice, a signal or the end of a session) continues from OUT/checkpoint.rlckpt with
# --resume; without a checkpoint it starts again (deterministic: the same run). A finished run's
# final agent is evaluated on navigation's 10 unseen starts into EVAL (once).
# A copied binary (e.g. /tmp/train-bin/rlnav, so that rebuilding the tree does not change a running
# training) finds the built-in scenarios and shipped models of this checkout; without them the
# evaluation below failed silently ("unknown scenario 'navigation'").
export RLNAV_SCENARIO_DIR=${RLNAV_SCENARIO_DIR:-$PWD/scenarios}
export RLNAV_MODEL_DIR=${RLNAV_MODEL_DIR:-$PWD/models}
train_and_eval() {
  local rlnav=$1 scenario=$2 algo=$3 seed=$4 limit=$5 out=$6 eval=$7
  local done_re='"outcome": "(threshold_reached|episode_limit)"'
  local args=(train "$scenario" --algo "$algo" --seed "$seed" --threads 1 --checkpoint-every 25
    --max-episodes "$limit" --max-minutes 60 --quiet --out "$out")
  if grep -qE "$done_re" "$out/summary.json" 2>/dev/null; then
    echo "== $out: done"
  elif [ -f "$out/checkpoint.rlckpt" ]; then
    echo "== $out: resuming"
    "$rlnav" "${args[@]}" --resume "$out/checkpoint.rlckpt" >>"$out.stdout" 2>>"$out.stderr"
  else
    echo "== $out: training"
    rm -rf "$out"
    "$rlnav" "${args[@]}" >"$out.stdout" 2>"$out.stderr"
  fi
  if grep -qE "$done_re" "$out/summary.json" 2>/dev/null && [ ! -f "$eval/metrics.json" ]; then
    local policy
    policy=$(ls "$out"/*_"$algo".policy | head -1)
    "$rlnav" eval navigation --policy "$policy" --force --out "$eval" >/dev/null 2>"$eval.stderr" ||
      echo "== $eval: evaluation failed (see $eval.stderr)"
  fi
}
