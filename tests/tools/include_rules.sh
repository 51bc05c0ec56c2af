#!/usr/bin/env bash
# Checks the module include rules of DESIGN §2:
#   core/   includes nothing of ui/, evolve/, learn/, app/, ImGui or Vulkan;
#   evolve/ and learn/ never include each other, nor session/, ui/ or app/;
#   session/ (the layer that plugs learn into evolve) includes core, assets,
#   evolve and learn, never ui/, app/, ImGui, GLFW or Vulkan;
#   only ui/ (and app/, which wires ui in) include ImGui or Vulkan headers;
#   the headless editor (kinevo_editor: ui/edit, ui/pose, ui/input, ui/learn, ui/evolve, ui/mogen, ui/view, ui/pad, ui/direct and the
#   files listed in $editor_files) and its tests include no ImGui, GLFW,
#   Vulkan, OpenImageIO or X11 header and no window-side ui header;
#   panels and the editor's frame name no GLFW (keys go through
#   ui/backend/key_input.h);
#   core/runtime/ (the runtime animation path, part of core) includes only
#   core's base, math, skeleton, clip and curve besides itself, and
#   core/runtime/simd.h is the only file anywhere that names SIMD intrinsics;
#   core/blend/ uses only gait_fit.h of core/direct (the solver reads blend
#   spaces) and no file IO.
# Prints every violation as file:line and exits 1 if there is any.
set -u
root=${1:-.}
cd "$root" || exit 2
status=0

check() {  # check DIR|FILE... REGEX WHY: the paths' #includes must not match REGEX
  local args=("$@")
  local regex=${args[-2]} why=${args[-1]}
  local paths=() p
  for p in "${args[@]:0:${#args[@]}-2}"; do [ -e "$p" ] && paths+=("$p"); done
  [ ${#paths[@]} -gt 0 ] || return 0
  local hits
  hits=$(grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.inl' \
         "^[[:space:]]*#[[:space:]]*include[[:space:]]*[<\"]($regex)" "${paths[@]}")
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

# Assimp's headers stay behind core/io/assimp (its importer and the
# importer's test): everything else reads FBX / Collada through ImportMotionFile.
assimp_hits=$(grep -rnE --include='*.h' --include='*.cpp' '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]assimp/' \
  core evolve learn session ui app assets 2> /dev/null | grep -v '^core/io/assimp/')
if [ -n "$assimp_hits" ]; then
  echo "include rule broken: only core/io/assimp includes Assimp headers"
  echo "$assimp_hits"
  status=1
fi

# The headless editor library (ui/CMakeLists.txt lists the same files).
editor_files=(ui/edit ui/pose ui/input ui/learn ui/evolve ui/mogen ui/view ui/pad ui/direct ui/frame_pacing.h tests/editor)
for f in autosave camera_framing editor_state gizmo outliner_rows preferences scene_mesh; do
  editor_files+=("ui/$f.h" "ui/$f.cpp")
done
window_ui='ui/(panels|backend|render|script)/|ui/(editor|renderer|offscreen|image_file|x11_shm_present)\.h'
check "${editor_files[@]}" "$gfx|OpenImageIO/|X11/|$window_ui" \
  "the headless editor (kinevo_editor) must not include ImGui, GLFW, Vulkan, OpenImageIO, X11 or window-side ui headers"

# The runtime is core's lowest playback layer: it reads editable clips and
# skeletons, never the scene, project, IO or commands above them.
check core/runtime "core/(scene|project|io|command|timeline)/" \
  "core/runtime/ must include only core/base, math, skeleton, clip, curve and itself"
# Secondary motion (springs, ragdoll) works on clips, skeletons and the
# project's commands; it never reaches into file IO, the directing tool or
# the runtime's SIMD path.
check core/secondary "core/(io|direct|runtime)/" \
  "core/secondary/ must not include core/io, core/direct or core/runtime"
# Blend spaces read gaits through core/direct's gait analysis only; the
# directing solver reads blend spaces, so the reverse include would be a cycle.
check core/blend "core/direct/(solver|planner|direct_scene|collision|mode_table|path)\.h|core/io/" \
  "core/blend/ may use core/direct/gait_fit.h only of core/direct, and no file IO"
# One small header holds every intrinsic, so a port touches one file.
simd_hits=$(grep -rnE --include='*.h' --include='*.hpp' --include='*.cpp' --include='*.inl' \
  '^[[:space:]]*#[[:space:]]*include[[:space:]]*<([a-z]*mmintrin|arm_neon)\.h>' \
  core evolve learn session ui app assets 2> /dev/null | grep -v '^core/runtime/simd\.h:')
if [ -n "$simd_hits" ]; then
  echo "include rule broken: SIMD intrinsics only in core/runtime/simd.h"
  echo "$simd_hits"
  status=1
fi

# Panels and the editor's frame ask for keys by Kinevo's names, never GLFW's.
no_glfw() {  # no_glfw FILE...: no mention of GLFW at all
  local hits
  hits=$(grep -nHi 'glfw' "$@" 2> /dev/null)
  if [ -n "$hits" ]; then
    echo "include rule broken: panels and ui/editor.* must not name GLFW (use ui/backend/key_input.h)"
    echo "$hits"
    status=1
  fi
}
panel_files=()
for f in ui/panels/*.h ui/panels/*.cpp ui/editor.h ui/editor.cpp; do
  [ -e "$f" ] || continue
  panel_files+=("$f")
done
[ ${#panel_files[@]} -eq 0 ] || no_glfw "${panel_files[@]}"

# The checker must itself catch a violation: run it on each planted file.
if [ -z "${KINEVO_INCLUDE_RULES_SELFTEST:-}" ]; then
  plant() {  # plant FILE LINE WHAT
    local tmp
    tmp=$(mktemp -d)
    mkdir -p "$tmp/$(dirname "$1")"
    printf '%s\n' "$2" > "$tmp/$1"
    if KINEVO_INCLUDE_RULES_SELFTEST=1 bash "$0" "$tmp" > /dev/null; then
      echo "include_rules.sh self-test failed: a planted $3 was not reported"
      status=1
    fi
    rm -rf "$tmp"
  }
  plant core/bad.cpp '#include "learn/mogen/mogen.h"' "core -> learn include"
  plant core/runtime/bad.cpp '#include "core/scene/scene.h"' "core/runtime -> scene include"
  plant core/secondary/bad.cpp '#include "core/io/gltf/gltf_export.h"' "core/secondary -> io include"
  plant core/blend/bad.cpp '#include "core/direct/solver.h"' "core/blend -> direct solver include"
  plant evolve/bad.cpp '#include <emmintrin.h>' "intrinsics outside core/runtime/simd.h"
  # The session layer sits below ui/.
  plant session/evolution/bad.cpp '#include "ui/panels/menu_bar.h"' "session -> ui include"
  plant ui/edit/bad.cpp '#include "imgui.h"' "headless editor -> ImGui include"
  plant ui/gizmo.cpp '#include "ui/panels/panel.h"' "headless editor -> panel include"
  plant learn/bad.cpp '#include <assimp/scene.h>' "learn -> Assimp include"
  plant ui/panels/bad.cpp 'bool x = ImGui::IsKeyPressed(GLFW_KEY_A);' "GLFW key in a panel"
fi

[ $status -eq 0 ] && echo "include rules: ok"
exit $status
