#!/usr/bin/env bash
# labels_test.sh on a made-up source tree and build: it fails, naming the test, on a test that
# starts Python but is labelled unit; skips, saying so, that test's folder when its binary was
# not built; and exits 77 (ctest: skipped) when no test binary was. Usage: labels_selftest.sh
set -euo pipefail
check=$(dirname "$0")/labels_test.sh
tree=$(mktemp -d)
trap 'rm -rf "$tree"' EXIT

# Folder alpha: a test that runs Python, labelled unit (wrong); folder beta: a plain unit test.
mkdir -p "$tree/src/tests/alpha" "$tree/src/tests/beta" "$tree/build/tests"
printf 'TEST(Alpha, RunsPython) {\n  RunPython("x.py");\n}\n' >"$tree/src/tests/alpha/a_test.cc"
printf 'TEST(Beta, Adds) {\n  EXPECT_EQ(1 + 1, 2);\n}\n' >"$tree/src/tests/beta/b_test.cc"
cat >"$tree/build/CTestTestfile.cmake" <<'TESTS'
add_test(Alpha.RunsPython "/bin/true")
set_tests_properties(Alpha.RunsPython PROPERTIES LABELS "unit")
add_test(Beta.Adds "/bin/true")
set_tests_properties(Beta.Adds PROPERTIES LABELS "unit")
add_test(python_reader.check "/bin/true")
set_tests_properties(python_reader.check PROPERTIES LABELS "system")
TESTS
built() {
  for folder in "$@"; do install -m 755 /dev/null "$tree/build/tests/${folder}_tests"; done
}
fail() { echo "labels_selftest: $*" >&2; exit 1; }

status=0
output=$("$check" "$tree/src" "$tree/build" 2>&1) || status=$?
[[ $status -eq 77 ]] || fail "no binary built: exit $status, not 77: $output"

built alpha beta
status=0
output=$("$check" "$tree/src" "$tree/build" 2>&1) || status=$?
[[ $status -eq 1 ]] || fail "a wrong label passed (exit $status): $output"
grep -qF "Alpha.RunsPython starts Python, Chromium or Slurm but is not labelled system" \
  <<<"$output" || fail "the wrong label is not named: $output"

rm "$tree/build/tests/alpha_tests"
output=$("$check" "$tree/src" "$tree/build" 2>&1) || fail "an unbuilt folder failed: $output"
grep -qF "skips tests/alpha: $tree/build/tests/alpha_tests is not built" <<<"$output" ||
  fail "the skipped folder is not named: $output"
echo "labels_selftest: ok"
