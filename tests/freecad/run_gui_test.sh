#!/bin/sh
# ctest's FreeCAD GUI test: gui_render_view.py in FreeCAD under Xvfb, with a throwaway HOME in
# which the workbench is linked into FreeCAD's Mod folder, and the built ibl module on FreeCAD's
# Python path (-P: the GUI empties PYTHONPATH). Usage: run_gui_test.sh PLUGIN_DIR PYTHON_DIR
set -eu
plugin="$1"
python_dir="$2"
home="$(mktemp -d)"
trap 'rm -rf "$home"' EXIT
mkdir -p "$home/.local/share/FreeCAD/Mod"
ln -s "$plugin" "$home/.local/share/FreeCAD/Mod/IBL"
HOME="$home" XDG_DATA_HOME="$home/.local/share" XDG_CONFIG_HOME="$home/.config" \
  QTWEBENGINE_DISABLE_SANDBOX=1 IBL_FREECAD_PLUGIN="$plugin" \
  xvfb-run -a -s "-screen 0 1280x1024x24" freecad -P "$python_dir" "$(dirname "$0")/gui_render_view.py"
