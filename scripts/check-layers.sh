#!/usr/bin/env bash
# Fails when an #include runs back up the layers of docs/architecture.md
# ("Modules and layers"): between the top-level modules (app → web_api →
# server core → server/mission → planning, sim, render) or in a circle
# between the folders of one module (planning/, sim/, server/). Reads the
# tracked *.cpp and *.hpp; needs git, awk and tsort (coreutils).
set -euo pipefail
cd "$(dirname "$0")/.."

# The folder a path belongs to: server/ splits into app, campaign, mission,
# store and the core; a module's own top-level files are "<module>/.".
folder_of='
function folder(p,   n, a) {
  n = split(p, a, "/")
  if (a[1] !~ /^(planning|sim|server|render|web_api)$/) return ""
  if (a[1] == "server") return (n > 2 && a[2] ~ /^(app|campaign|mission|store)$/) ? "server/" a[2] : "server/core"
  return n > 2 ? a[1] "/" a[2] : a[1] "/."
}'

edges="$(git ls-files '*.cpp' '*.hpp' | while read -r f; do
  { grep -ho '^#include "[^"]*"' "$f" || true; } | sed "s|^#include \"\(.*\)\"|$f \1|"
done | awk "$folder_of"'
{ a = folder($1); b = folder($2); if (a != "" && b != "" && a != b) print a, b }' | sort -u)"

# The top-level order: a module may include only modules of a lower rank.
bad="$(awk '
function rank(f) {
  if (f ~ /^server\/app/) return 5
  if (f ~ /^web_api/) return 4
  if (f ~ /^server\/(core|store|campaign)/) return 3
  if (f ~ /^server\/mission/) return 2
  return 1
}
function module(f) { sub(/\/.*/, "", f); return f }
{ if (module($1) != module($2) && rank($1) <= rank($2) && !($1 ~ /^server/ && $2 ~ /^server/)) print }
' <<<"$edges")"
if [[ -n "$bad" ]]; then
  echo "check-layers: includes that run back up or across the bottom modules:"; echo "$bad"; exit 1
fi
# server/'s parts among themselves: core, store and campaign may not include app; mission may not
# include any of them; campaign (built on mission alone, for the tools) not core or store.
bad="$(grep -E '^server/(mission|store|core|campaign) server/app|^server/mission server/(core|store|campaign)|^server/campaign server/(core|store)' <<<"$edges" || true)"
if [[ -n "$bad" ]]; then echo "check-layers: server/ includes running back up:"; echo "$bad"; exit 1; fi
# No circle between folders anywhere.
if ! tsort <<<"$edges" >/dev/null 2>/tmp/check-layers.$$; then
  echo "check-layers: a circle of includes between folders:"; cat /tmp/check-layers.$$; rm -f /tmp/check-layers.$$; exit 1
fi
rm -f /tmp/check-layers.$$
echo "check-layers: $(wc -l <<<"$edges") folder-to-folder include edges, none running back up, no circle"
