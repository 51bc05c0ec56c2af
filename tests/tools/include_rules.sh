#!/usr/bin/env bash
# Checks the module include rules of DESIGN §2:
#   core/   includes nothing of ui/, evolve/, learn/, app/, ImGui or Vulkan;
#   evolve/ and learn/ never include each other, nor session/, ui/ or app/;
#   session/ (the layer that plugs learn into evolve) includes core, assets,
#   evolve and learn, never ui/, app/, ImGui, GLFW or Vulkan;
#   only ui/ (and app/, which wires ui in) include ImGui or Vulkan headers.
# Prints every violation as file:line and exits 1 if there is any.
set -u
root=${1:-.}
cd "$root" || exit 2
status=0

check() {  # check DIR REGEX WHY
  local dir=$1 regex=$2 why=$3
  [ -d "$dir" ] || return 0
  local hits
  hits=$(grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.inl' \
         "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($regex)" "$dir")
  if [ -n "$hits" ]; then
    echo "include rule broken: $why"
    echo "$hits"
    status=1
  fi
}

gfx='imgui|vulkan/|GLFW/|backends/imgui'
check core "ui/|evolve/|learn/|app/|$gfx" "core/ must not include ui, evolve, learn, app, ImGui or Vulkan"
check core "session/" "core/ must not include session"
check evolve "learn/|session/|ui/|app/|$gfx" "evolve/ must not include learn, session, ui, app, ImGui or Vulkan"
check learn "evolve/|session/|ui/|app/|$gfx" "learn/ must not include evolve, session, ui, app, ImGui or Vulkan"
check session "ui/|app/|$gfx" "session/ must not include ui, app, ImGui, GLFW or Vulkan"
check assets "ui/|evolve/|learn/|session/|app/|$gfx" "assets/ code must build on core alone"

# The checker must itself catch a violation: run it on planted files.
selftest() {  # selftest FILE INCLUDE WHAT
  local tmp
  tmp=$(mktemp -d)
  mkdir -p "$tmp/$(dirname "$1")"
  printf '#include "%s"\n' "$2" > "$tmp/$1"
  if KINEVO_INCLUDE_RULES_SELFTEST=1 bash "$0" "$tmp" > /dev/null; then
    echo "include_rules.sh self-test failed: a planted $3 include was not reported"
    status=1
  fi
  rm -rf "$tmp"
}
if [ -z "${KINEVO_INCLUDE_RULES_SELFTEST:-}" ]; then
  selftest core/bad.cpp learn/mogen/mogen.h "core -> learn"
  # The session layer sits below ui/.
  selftest session/evolution/bad.cpp ui/panels/menu_bar.h "session -> ui"
fi

[ $status -eq 0 ] && echo "include rules: ok"
exit $status
