#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs the frep FreeCAD workbench for the current user (HOME): the Python package
# freecad_workbench/freecad/frep and the compiled module `frep` go into FreeCAD's user Mod
# folder as Mod/frep/. Builds the module first when no build has it.
#
#   scripts/install_workbench.sh [--build-dir DIR] [--copy]
#
# --build-dir DIR  the CMake build holding python/frep*.so (default: build; built when missing)
# --copy           copy the files instead of symlinking them (symlinks follow rebuilds)
# Environment: HOME (whose FreeCAD gets it), FREECAD_MOD_DIR (overrides the Mod folder).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="$root/build"
mode=link
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir="$(cd "$2" 2>/dev/null && pwd || echo "$2")"; shift 2 ;;
    --copy) mode=copy; shift ;;
    -h|--help) sed -n '3,12p' "$0"; exit 0 ;;
    *) echo "install_workbench: unknown argument '$1'; valid: --build-dir DIR, --copy" >&2; exit 2 ;;
  esac
done

find_module() { compgen -G "$build_dir/python/frep*.so" | head -n 1 || true; }
module="$(find_module)"
if [ -z "$module" ]; then
  echo "install_workbench: no module in $build_dir/python; building target frep_python"
  if [ ! -f "$build_dir/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  fi
  cmake --build "$build_dir" --target frep_python -j"$(nproc)"
  module="$(find_module)"
  [ -n "$module" ] || { echo "install_workbench: the build made no frep module" >&2; exit 1; }
fi

# FreeCAD's user folder (0.20: ~/.local/share/FreeCAD/); ask FreeCAD itself when it is here.
if [ -n "${FREECAD_MOD_DIR:-}" ]; then
  mod_dir="$FREECAD_MOD_DIR"
else
  user_dir=""
  if command -v freecadcmd >/dev/null; then
    probe="$(mktemp --suffix=.py)"
    echo 'import FreeCAD; print("FREP_USER_DIR=" + FreeCAD.getUserAppDataDir())' >"$probe"
    user_dir="$(freecadcmd "$probe" 2>/dev/null | sed -n 's/^FREP_USER_DIR=//p' | tail -n 1)"
    rm -f "$probe"
  fi
  [ -n "$user_dir" ] || user_dir="${XDG_DATA_HOME:-$HOME/.local/share}/FreeCAD/"
  mod_dir="${user_dir%/}/Mod"
fi

target="$mod_dir/frep"
rm -rf "$target"
mkdir -p "$target/freecad"
place() {  # place SOURCE DEST
  if [ "$mode" = copy ]; then cp -R "$1" "$2"; else ln -s "$1" "$2"; fi
}
place "$root/freecad_workbench/freecad/frep" "$target/freecad/frep"
place "$root/freecad_workbench/package.xml" "$target/package.xml"
place "$(readlink -f "$module")" "$target/$(basename "$module")"
echo "install_workbench: installed frep into $target ($mode; module $(basename "$module"))"
