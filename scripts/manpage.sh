#!/usr/bin/env bash
# Writes the delmesh(1) man page from the --help texts of a built binary:
# the program's own, then one section per subcommand listed in it, so that a
# new command or option reaches the page without editing this script.
#   scripts/manpage.sh DELMESH OUTPUT     OUTPUT ending in .gz: gzip -9n (Debian)
# Run by the build (cmake/packaging.cmake).
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 DELMESH OUTPUT" >&2; exit 2; }
delmesh=$1
output=$2

# CLI11's layout: a description line, "Usage: ...", headings such as
# "Options:", entries "  NAMES<spaces>TEXT" with TEXT from column 31 (on the
# next line, indented, when NAMES is longer), then free text (the footer).
to_roff() {
  awk '
    function esc(s) {
      gsub(/\\/, "\\e", s); gsub(/-/, "\\-", s)
      if (s ~ /^[.'\'']/) s = "\\&" s
      return s
    }
    function out(s) { if (!(s == ".PP" && last == ".PP")) print s; last = s }
    function flush() {
      # A name of exactly 27 characters is followed by one space only.
      if (single && text == "" && substr(names, 28, 1) == " ") {
        text = substr(names, 29); names = substr(names, 1, 27)
      }
      if (names != "") { out(".TP"); out("\\fB" esc(names) "\\fR"); out(esc(text)) }
      names = ""; text = ""; single = 0
    }
    /^Usage: / { flush(); out(".PP"); out("Usage: \\fB" esc(substr($0, 8)) "\\fR"); next }
    /^[A-Z][A-Za-z ]*:$/ { flush(); out(".PP"); out("\\fB" esc($0) "\\fR"); in_list = 1; next }
    /^$/ { flush(); in_list = 0; out(".PP"); next }
    in_list && /^   / { sub(/^ +/, ""); text = (text == "" ? $0 : text " " $0); next }
    in_list && /^  [^ ]/ {
      flush(); sub(/^  /, "")
      if (match($0, /   */)) {
        names = substr($0, 1, RSTART - 1); text = substr($0, RSTART + RLENGTH)
      } else {
        names = $0; text = ""; single = 1
      }
      next
    }
    # Free text keeps its paragraphs: the help wraps lines by hand, and a
    # line that starts with a capital starts a new item.
    /^[A-Z]/ { flush(); in_list = 0; out(".PP"); out(esc($0)); next }
    { flush(); in_list = 0; out(esc($0)) }
    END { flush() }
  '
}

top=$("$delmesh" --help)
version=$("$delmesh" --version)
summary=$(printf '%s\n' "$top" | head -n 1 | sed 's/^delmesh: //')
commands=$(printf '%s\n' "$top" | awk '/^Subcommands:$/ { on = 1; next } on && /^  [^ ]/ { print $1 } on && /^$/ { exit }')
[ -n "$commands" ] || { echo "$0: no subcommands found in '$delmesh --help'" >&2; exit 1; }
declare -A help
for c in $commands; do help[$c]=$("$delmesh" "$c" --help); done
# SOURCE_DATE_EPOCH (reproducible builds) when set, else today.
date=$(date -u -d "@${SOURCE_DATE_EPOCH:-$(date +%s)}" +%Y-%m-%d)

page() {
  echo ".TH DELMESH 1 \"$date\" \"$version\" \"User Commands\""
  echo ".nh"
  echo ".ad l"
  echo ".SH NAME"
  echo "delmesh \\- ${summary//-/\\-}"
  echo ".SH SYNOPSIS"
  printf '%s\n' "\\fBdelmesh\\fR [\\fIOPTIONS\\fR] \\fICOMMAND\\fR ..."
  for c in $commands; do
    local usage
    usage=$(printf '%s\n' "${help[$c]}" | sed -n "s/^Usage: delmesh $c//p")
    echo ".br"
    printf '%s\n' "\\fBdelmesh $c\\fR${usage//-/\\-}"
  done
  echo ".SH DESCRIPTION"
  printf '%s\n' "$top" | grep -v '^Usage: ' | to_roff
  echo ".SH COMMANDS"
  for c in $commands; do
    echo ".SS \"delmesh $c\""
    printf '%s\n' "${help[$c]}" | to_roff
  done
  echo ".SH COPYRIGHT"
  echo "Copyright 2026 the delmesh authors. MIT licence: see share/doc/delmesh/copyright under the"
  echo "installation prefix (/usr for the Debian package), or LICENSE in the source tree."
}

tmp="$output.tmp"
if [[ "$output" == *.gz ]]; then
  page | gzip -9n > "$tmp"
else
  page > "$tmp"
fi
mv "$tmp" "$output"
