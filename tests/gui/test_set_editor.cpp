// The hand-edited set's model (issue 12, item 1): pairs move together unless unlocked, undo
// and redo, and its error from core's SetErrorEvaluator is the analysis's own for the same set.
#include <gtest/gtest.h>

#include <algorithm>

#include "core/evaluation/set_error.h"
#include "gui/set_editor.h"
#include "main_window_fixture.h"

using namespace markerlab;
using namespace markerlab::gui;

namespace {

class SetEditorTest : public markerlab::test::MainWindowTest {};

}  // namespace

TEST_F(SetEditorTest, PairsMoveTogetherUnlessUnlockedAndEditsUndo) {
  analyse(3, 6);
  auto r = window_->result("Ada");
  const Layout& layout = window_->study()->study.actors[0].layout;
  const std::vector<int> partners = mirrorPartners(*r, layout);
  ASSERT_EQ(partners.size(), r->faceMarkerNames.size());
  // A paired marker and a midline one, named as the layout names them.
  int paired = -1, midline = -1;
  for (std::size_t i = 0; i < partners.size(); ++i) {
    const LayoutMarker& m = layout.markers[r->faceMarkerLayoutIndex[i]];
    if (partners[i] >= 0 && paired < 0) {
      paired = static_cast<int>(i);
      EXPECT_EQ(r->faceMarkerNames[partners[i]], m.mirror);
      EXPECT_EQ(partners[partners[i]], paired) << "partners are mutual";
    }
    if (partners[i] < 0 && m.mirror.empty() && midline < 0) midline = static_cast<int>(i);
  }
  ASSERT_GE(paired, 0);
  ASSERT_GE(midline, 0);
  SetEditor editor(partners, {});
  editor.toggle(paired);
  EXPECT_EQ(editor.set(), (std::vector<int>{std::min(paired, partners[paired]),
                                            std::max(paired, partners[paired])}));
  editor.toggle(midline);
  EXPECT_EQ(editor.set().size(), 3u);
  editor.setPairsLocked(false);
  editor.toggle(partners[paired]);  // the partner alone
  EXPECT_TRUE(editor.contains(paired));
  EXPECT_FALSE(editor.contains(partners[paired]));
  ASSERT_TRUE(editor.undo());
  EXPECT_TRUE(editor.contains(partners[paired]));
  ASSERT_TRUE(editor.undo());
  EXPECT_FALSE(editor.contains(midline));
  ASSERT_TRUE(editor.redo());
  EXPECT_TRUE(editor.contains(midline));
  editor.toggle(midline);  // a new edit: nothing left to redo
  EXPECT_FALSE(editor.canRedo());
  editor.reset(r->sweep.front().faceMarkers);
  EXPECT_FALSE(editor.canUndo());
  EXPECT_EQ(editor.set(), r->sweep.front().faceMarkers);
}

TEST_F(SetEditorTest, TheEditedSetsErrorIsTheAnalysissForTheSameSet) {
  analyse(3, 6);
  auto r = window_->result("Ada");
  ASSERT_TRUE(r->basis);
  const WeightSolver solver(r->basis->shapesMm, window_->parameters().solver);
  const SetErrorEvaluator evaluator(solver, r->displacementsMm, r->frameUsed, r->referenceWeights);
  const Layout& layout = window_->study()->study.actors[0].layout;
  SetEditor editor(mirrorPartners(*r, layout), r->sweep.front().faceMarkers);
  // Started from PFA's smallest set: its error, as analyze computed it.
  EXPECT_EQ(evaluator.evaluate(editor.set()).mse(), r->sweep.front().error);
  // One pair more: another set, another error, and undo gives the first one back.
  int outside = -1;
  for (int i = 0; i < static_cast<int>(r->faceMarkerNames.size()) && outside < 0; ++i)
    if (!editor.contains(i)) outside = i;
  ASSERT_GE(outside, 0);
  editor.toggle(outside);
  EXPECT_NE(evaluator.evaluate(editor.set()).mse(), r->sweep.front().error);
  editor.undo();
  EXPECT_EQ(evaluator.evaluate(editor.set()).mse(), r->sweep.front().error);
}
