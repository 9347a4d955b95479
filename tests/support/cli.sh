# Shell harness for the command-line tests (sourced by tests/rc_plan_cli.sh,
# datasets/tools/rc_dataset_cli.sh, ...). The caller sets CASE (the test's
# name) and runs in its own work directory.
#   fail MESSAGE...                 prints the message and both captured streams, exits 1
#   check CODE STREAM TEXT -- CMD   runs CMD with stdout/stderr captured in stdout.txt/stderr.txt,
#                                   asserts the exit code is exactly CODE and STREAM (stdout|stderr)
#                                   contains TEXT (a fixed string)

fail() {
  echo "FAIL [$CASE]: $*" >&2
  for f in stdout.txt stderr.txt; do
    [ -f "$f" ] && { echo "---- $f" >&2; cat "$f" >&2; }
  done
  exit 1
}

check() {
  local code=$1 stream=$2 text=$3
  shift 3
  [ "$1" = "--" ] && shift
  echo "+ $* (expect exit $code, $stream contains '$text')"
  "$@" >stdout.txt 2>stderr.txt
  local rc=$?
  [ "$rc" -eq "$code" ] || fail "exit code $rc, expected $code: $*"
  grep -qF -- "$text" "$stream.txt" || fail "$stream does not contain '$text': $*"
}
