# Sourced by the node checker tests: expect CODE WHAT -- COMMAND... runs the
# command with its stdout in $dir/out.json and its stderr in $dir/err.txt,
# and counts it in $passes or $failures by whether it exited CODE. The
# caller sets $dir (a scratch folder) first.
failures=0
passes=0
expect() {
  local want="$1" what="$2"; shift 3
  "$@" >"$dir/out.json" 2>"$dir/err.txt"
  local got=$?
  if [[ $got -ne $want ]]; then
    echo "FAIL: $what: exit $got, wanted $want"; head -c 2000 "$dir/out.json" "$dir/err.txt"; failures=$((failures + 1))
  else
    echo "ok: $what (exit $got)"; passes=$((passes + 1))
  fi
}
