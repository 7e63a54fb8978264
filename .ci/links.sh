#!/usr/bin/env bash
# Every relative link and image in README.md and docs/*.md must name a file that exists, and
# every #anchor a heading of that file (GitHub's slugs: lower case, punctuation dropped,
# spaces to hyphens). Prints each broken link; exit status 1 if there is one.
set -uo pipefail
cd "${1:-.}"
slug() { tr 'A-Z' 'a-z' | sed -e 's/[^a-z0-9 _-]//g' -e 's/ /-/g'; }
status=0; count=0
for md in README.md docs/*.md; do
  dir=$(dirname "$md")
  # Links outside code spans and fenced blocks: drop fences, then inline code.
  links=$(awk '/^```/{f=!f; next} !f' "$md" | sed 's/`[^`]*`//g' | grep -o '\](\([^)]*\))' | sed 's/^](//; s/)$//')
  while IFS= read -r link; do
    [ -z "$link" ] && continue
    case "$link" in http://*|https://*|mailto:*) continue;; esac
    count=$((count + 1))
    path=${link%%#*}; anchor=; [[ "$link" == *"#"* ]] && anchor=${link#*#}
    target=$md; [ -n "$path" ] && target="$dir/$path"
    if [ ! -e "$target" ]; then echo "$md: $link: no such file"; status=1; continue; fi
    if [ -n "$anchor" ]; then
      if ! grep '^#' "$target" | sed 's/^#* *//' | slug | grep -qx -- "$anchor"; then
        echo "$md: $link: no heading #$anchor in $target"; status=1
      fi
    fi
  done <<< "$links"
done
echo "checked $count links"
exit $status
