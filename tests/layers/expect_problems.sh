# Sourced by the planted-error tests. expect_problems PATTERN... -- COMMAND...:
# COMMAND must fail, print a line matching each PATTERN (grep, whole line),
# and print no other problem line (a line with ": "). Exits 1 otherwise.
expect_problems() {
  local patterns=() output pattern
  while [[ $1 != -- ]]; do patterns+=("$1"); shift; done
  shift
  if output="$("$@")"; then
    echo "the check passed on planted errors:"; echo "$output"; exit 1
  fi
  echo "$output"
  for pattern in "${patterns[@]}"; do
    grep -q "^$pattern\$" <<<"$output" || { echo "missing: $pattern"; exit 1; }
  done
  [[ "$(grep -c ': ' <<<"$output")" == "${#patterns[@]}" ]] || { echo "other problems than the planted ones"; exit 1; }
}
