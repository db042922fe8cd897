#!/usr/bin/env bash
# Fails, naming file:line, where README.md or a user doc shows what a user must not see: numbered
# development sessions or rounds, other builds or machine load, "this change", dated runs or
# paths into ../shared; or where README.md is longer than 150 lines (details belong in docs/).
# Usage: speak_to_users_test.sh SOURCE_ROOT
set -euo pipefail
root=${1:?usage: speak_to_users_test.sh SOURCE_ROOT}
cd "$root"
shopt -s nullglob
docs=(README.md docs/*.md pipelines/*/README.md data_manifests/README.md)
forbidden='\b(session|round)s? [0-9]+|other (agents|builds|jobs)|load average|machine load'
forbidden+='|\b(before )?this change\b|\b20[0-9]{2}-[01][0-9]-[0-3][0-9]\b|\.\./shared|/work/shared'
hits=$(grep -nHiE "$forbidden" "${docs[@]}" || true)
if [[ -n "$hits" ]]; then
  echo "Docs.SpeakToUsers: these lines speak of development, not to users:"
  echo "$hits"
  exit 1
fi
readme_lines=$(wc -l < README.md)
if ((readme_lines > 150)); then
  echo "Docs.SpeakToUsers: README.md has $readme_lines lines, at most 150: move details to docs/"
  exit 1
fi
echo "Docs.SpeakToUsers: ${#docs[@]} files speak to users"
