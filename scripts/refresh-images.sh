#!/usr/bin/env bash
# Regenerates the pictures of the user guide (docs/images) from the demo study, by running the
# GUI tests that draw them under a virtual X server. With --baselines, also takes the images
# of this build as the new baselines of the image comparisons (tests/gui/baselines): look at
# build/tests/gui/images/baselines first, and commit them only if they are right.
#
#   scripts/refresh-images.sh [--baselines] [BUILD_DIR]   (default BUILD_DIR: build)
set -euo pipefail
cd "$(dirname "$0")/.."
baselines=0
if [[ "${1:-}" == "--baselines" ]]; then baselines=1; shift; fi
build="${1:-build}"
if [[ ! -f "$build/build.ninja" && ! -f "$build/Makefile" ]]; then
  cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
cmake --build "$build" --target markerlab_gui_tests
images="$build/tests/gui/images"
rm -rf "$images"
# The tests that draw the pictures; a baseline mismatch is expected when refreshing baselines.
filter='MainWindowTest.HeadViewShowsFrequencyColoursAtTheMarkersAndPicksThem:MainWindowTest.ExportsReadBack:LayoutEditorTest.ClickingMarkersOnTheHeadEditsTheSetAndShowsCoresError:Baselines.*:DesignGui.PanelShowsTheCoresCountAndErrorsAfterARun:DesignGui.FigureNumbersTheSitesAndMatchesItsBaseline'
MARKERLAB_NO_DIALOGS=1 xvfb-run -a -s "-screen 0 1920x1200x24" \
  "$build/tests/gui/markerlab_gui_tests" --gtest_filter="$filter" || [[ $baselines == 1 ]]
cp "$images/main_window.png" docs/images/main-window-demo.png
cp "$images/head_export.png" docs/images/head-export-demo.png
cp "$images/baselines/chart_band.png" docs/images/chart-band-demo.png
cp "$images/baselines/shape_bars.png" docs/images/shape-bars-demo.png
cp "$images/design_panel.png" docs/images/design-panel-demo.png
cp "$images/layout_editor.png" docs/images/layout-editor-demo.png
echo "updated docs/images: main-window, head-export, chart-band, shape-bars, design-panel and layout-editor"
if [[ $baselines == 1 ]]; then
  for image in "$images"/baselines/*.png; do
    name="$(basename "$image")"
    # Difference images and the tolerance check's deliberately changed head are no baselines.
    [[ "$name" == *.diff.png || "$name" == head_front_unselected.png ]] && continue
    cp "$image" "tests/gui/baselines/$name"
  done
  echo "updated tests/gui/baselines"
fi
git status --short docs/images tests/gui/baselines
