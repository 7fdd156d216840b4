#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Renders the gallery: every sample model (samples/*.frep), every built-in part that is not also a
# sample file (the list comes from `frep parts --json`, so new parts join by themselves), and the
# paper's figures reproduced, into docs/gallery/NAME.png at 400x300, plus docs/gallery/README.md,
# a table of them all. Usage: scripts/gallery.sh [path/to/frep] [output folder]
# (defaults: build/cli/frep, docs/gallery). Prints the time and size of each picture.
set -euo pipefail
cd "$(dirname "$0")/.."
frep="${1:-build/cli/frep}"
out="${2:-docs/gallery}"
[ -x "$frep" ] || { echo "gallery: no frep program at '$frep' (build target frep_cli)" >&2; exit 1; }
mkdir -p "$out"

index="$out/README.md.tmp"
{
  echo "# Gallery"
  echo
  echo "Made by \`scripts/gallery.sh\` with \`frep render\` (400x300, iso view, default parameters)."
  echo
  echo "| picture | name | what it is |"
  echo "| --- | --- | --- |"
} >"$index"

failures=0
# render NAME CAPTION ARGS...: draws one picture, adds its row to the index.
render() {
  local name="$1" caption="$2"
  shift 2
  local start end
  start=$(date +%s.%N)
  if ! "$frep" render "$@" -o "$out/$name.png" >/dev/null; then
    echo "gallery: $name failed" >&2
    failures=$((failures + 1))
    return
  fi
  end=$(date +%s.%N)
  local bytes
  bytes=$(stat -c %s "$out/$name.png")
  printf 'gallery: %-28s %6.2f s %4d KB\n' "$name.png" "$(awk "BEGIN { print $end - $start }")" \
    $(((bytes + 1023) / 1024))
  [ "$bytes" -le 102400 ] || echo "gallery: warning: $name.png is over 100 KB" >&2
  echo "| ![$name]($name.png) | \`$name\` | $caption |" >>"$index"
}

# The sample files, captioned by their first comment line up to its first colon.
declare -A sampled=()
for f in samples/*.frep; do
  name=$(basename "$f" .frep)
  sampled[$name]=1
  caption=$(sed -n '1s/^# *//p' "$f" | sed 's/:.*//')
  render "$name" "$caption (\`$f\`)" "$f"
done

# The built-in parts, as `frep parts --json` lists them now.
while IFS=$'\t' read -r name caption; do
  [ -n "$name" ] || continue
  [ -z "${sampled[$name]:-}" ] || continue
  render "$name" "$caption" "$name"
done < <("$frep" parts --json | python3 -c '
import json, sys
for p in json.load(sys.stdin)["builtin"]:
    print(p["name"] + "\t" + p["description"].replace("|", "/"))
')

# The paper's figures. Fig. 3-4: the rivet with a sharp joint (fillet 0.01 mm) meshed without
# crease recovery, seen from below, before and after the boundary smoothing of eq. 7-8.
rivet=(samples/rivet.frep -p fillet=0.01 -p shaft_h=3 --no-sharp --mesh-normals --edges
  --resolution 0.2 '--view=-60,-35' --zoom 1.6)
render fig3_rivet_joint "paper fig. 3: the rivet's shaft-head intersection curve as polygonised" \
  "${rivet[@]}"
render fig4_rivet_joint_smoothed \
  "paper fig. 4: the same curve after boundary smoothing (eq. 7-8)" "${rivet[@]}" --smooth
# Fig. 16: the corkscrew from the front, where the seashell's turns show.
render fig16_corkscrew_front "paper fig. 16: the corkscrew from the front" \
  samples/corkscrew.frep --view front
render fig13_bearing_top "paper fig. 13: the ball bearing along its axis, 15 balls between the races" \
  samples/ball_bearing.frep --view top --edges

mv "$index" "$out/README.md"
if [ "$failures" -gt 0 ]; then
  echo "gallery: $failures pictures failed" >&2
  exit 1
fi
