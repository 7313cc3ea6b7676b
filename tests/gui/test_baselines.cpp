// Image baselines, one line each (as F3D's application tests): the head from three sides,
// without its colour bar, the selection cages, the chart with the random band, on a log axis,
// of a plain capture, the animation's two heads and the per-expression bars. Each picture is
// drawn from the demo study with small settings (seconds, not the tool's minutes) and compared
// with tests/gui/baselines/NAME.png (image_compare.h): a missing baseline fails and writes the
// new image for review, a mismatch writes a difference image beside it.
#include <gtest/gtest.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <QImage>
#include <QPainter>
#include <QSignalSpy>
#include <QTest>
#include <memory>

#include "core/animation/head_model.h"
#include "core/animation/shape_focus.h"
#include "core/study/analysis.h"
#include "demo/demo_study.h"
#include "gui/animation_view.h"
#include "gui/chart_export.h"
#include "gui/curve_chart.h"
#include "gui/curve_model.h"
#include "gui/figures.h"
#include "gui/head_scene.h"
#include "gui/shape_chart.h"
#include "gui/shape_model.h"
#include "gui/vtk_view.h"
#include "image_compare.h"
#include "small_selectors.h"
#include "temp_folder.h"

extern bool markerlabHaveDisplay;

using namespace markerlab;
using namespace markerlab::gui;

namespace {

// The analyses the pictures show, made once for all of them.
struct Pictured {
  Study study = makeDemoStudy();
  std::vector<HeadModel> heads;
  std::vector<ActorAnalysis> pfa;  // every actor: the poster's PFA, 20 restarts, seed 1
  ActorAnalysis ada;               // the first actor with every selector and the band
};

const Pictured& pictured() {
  static const std::unique_ptr<Pictured> p = [] {
    auto out = std::make_unique<Pictured>();
    AnalysisParameters poster;
    poster.pfa.restarts = 20;
    poster.pfa.seed = 1;
    for (const Actor& a : out->study.actors) {
      out->heads.push_back(makeHeadModel(a));
      out->pfa.push_back(analyzeActor(a, poster));
    }
    AnalysisParameters all = markerlab::test::smallSelectorParameters(12, 20);
    all.pfa.seed = 1;
    out->ada = analyzeActor(out->study.actors.front(), all);
    return out;
  }();
  return *p;
}

class Baselines : public markerlab::test::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!markerlabHaveDisplay) GTEST_SKIP() << "no X display: run the GUI tests under xvfb-run";
  }

  // The first actor's head at 640 x 480, configured by `setUp` (its PFA best set by default).
  QImage head(CameraPreset preset, bool scalarBar,
              const std::function<void(HeadScene&, const ActorAnalysis&)>& setUp = {}) {
    const Pictured& p = pictured();
    const ActorAnalysis& a = p.pfa.front();
    // The camera comes from a scene of its own: the presets are computed from the data.
    auto renderer = vtkSmartPointer<vtkRenderer>::New();
    HeadScene cameraScene(renderer);
    cameraScene.setModel(p.heads.front(), p.study.actors.front().layout);
    cameraScene.setCamera(preset);
    const std::string file = at("head.png");
    renderHeadPng(
        p.heads.front(), p.study.actors.front().layout,
        [&](HeadScene& scene) {
          if (setUp)
            setUp(scene, a);
          else
            scene.setSelection(a, a.sweep[a.best]);
        },
        file, 640, 480, scalarBar, renderer->GetActiveCamera());
    return QImage(QString::fromStdString(file));
  }

  QImage figure(QChart* chart, double heightMm = kFigureHeightMm) {
    const QString file = QString::fromStdString(at("figure.png"));
    exportChartPng(chart, file, kFigureWidthMm, heightMm, 150);
    return QImage(file);
  }

  QImage chart(const std::vector<ActorCurve>& curves, bool log = false) {
    CurveChart c;
    for (const ActorCurve& curve : curves) c.setCurve(curve);
    c.setLogarithmic(log);
    return figure(c.chart());
  }

  // The bars of the first actor's best set over all selectors, PFA's of its size beside.
  QImage bars() {
    const ActorAnalysis& a = pictured().ada;
    const std::optional<SetKey> best = bestSetOf(a);
    EXPECT_TRUE(best);
    if (!best) return {};
    ShapeErrorChart c;
    const std::optional<ShapeBars> current = barsOf(a, best->selector, best->count, best->k);
    EXPECT_TRUE(current);
    if (!current) return {};
    c.setBars(shapeNamesOf(a), *current, pfaBarsBeside(a, best->selector, best->count));
    c.setHighlightedShape(c.rowOrder().front());
    return figure(c.chart(), shapeFigureHeightMm(static_cast<int>(current->rmse.size())));
  }

  // Both heads of the animation, side by side, at the frame where the worst-recovered shape
  // of PFA's smallest set is strongest.
  QImage animation() {
    const Pictured& p = pictured();
    auto a = std::make_shared<const ActorAnalysis>(p.pfa.front());
    AnimationView view;
    view.resize(900, 760);
    view.show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(&view));
    QSignalSpy ready(&view, &AnimationView::setWeightsReady);
    view.setActor(&p.study.actors.front(), &p.heads.front(), a);
    view.setComparedSet(a->sweep.front().faceMarkers, a->sweep.front().k);
    EXPECT_TRUE(ready.count() > 0 || ready.wait(20000));
    view.setFrame(strongestFrame(a->referenceWeights.front(), 0));
    const QImage left = view.completeView()->frame(), right = view.selectedView()->frame();
    QImage both(left.width() + right.width(), std::max(left.height(), right.height()),
                QImage::Format_RGB32);
    both.fill(Qt::white);
    QPainter painter(&both);
    painter.drawImage(0, 0, left);
    painter.drawImage(left.width(), 0, right);
    return both;
  }
};

ActorCurve plainCapture() {
  ActorCurve c;
  c.actor = "Sing";
  c.reconstruction = true;
  SelectorCurve pfa{kPfa, {}};
  const int counts[] = {6, 10, 14, 18, 22, 26};
  const double mm[] = {4.8, 3.1, 2.2, 1.4, 0.9, 0.0};
  for (int i = 0; i < 6; ++i) {
    ChartPoint point;
    point.k = i + 2;
    point.count = counts[i];
    point.error = mm[i];
    pfa.points.push_back(point);
  }
  c.selectors.push_back(pfa);
  c.bestSelector = kPfa;
  c.bestCount = 18;
  c.bestK = 5;
  return c;
}

std::vector<ActorCurve> everyActor() {
  std::vector<ActorCurve> out;
  for (const ActorAnalysis& a : pictured().pfa) out.push_back(curveFromAnalysis(a));
  return out;
}

}  // namespace

TEST_F(Baselines, HeadFront) { EXPECT_MATCHES_BASELINE(head(CameraPreset::Front, true), "head_front"); }
TEST_F(Baselines, HeadLeft) { EXPECT_MATCHES_BASELINE(head(CameraPreset::Left, true), "head_left"); }
TEST_F(Baselines, HeadRight) { EXPECT_MATCHES_BASELINE(head(CameraPreset::Right, true), "head_right"); }
TEST_F(Baselines, HeadWithoutColourBar) { EXPECT_MATCHES_BASELINE(head(CameraPreset::Front, false), "head_no_colour_bar"); }
TEST_F(Baselines, SelectionCages) {
  EXPECT_MATCHES_BASELINE(head(CameraPreset::Front, true, [](HeadScene& s, const ActorAnalysis& a) {
    s.setSelection(a, a.sweep[a.best]);  // the black cages of the set, and in orange the markers
    std::vector<int> markers;            // that see the first shape most
    for (int m : markersSeeingShape(*a.basis, 0, 6, 0.5)) markers.push_back(a.faceMarkerLayoutIndex[m]);
    s.setHighlighted(markers);
  }), "selection_cages");
}
TEST_F(Baselines, HeadKeptAndDropped) {
  EXPECT_MATCHES_BASELINE(head(CameraPreset::Front, true,
                               [](HeadScene& s, const ActorAnalysis& a) {
                                 std::vector<char> kept(s.layout().markers.size(),
                                                        0);  // a set without frequencies
                                 for (int m : a.sweep[a.best].faceMarkers)
                                   kept[a.faceMarkerLayoutIndex[m]] = 1;
                                 s.setMembership(kept);
                               }),
                          "head_kept_dropped");
}
TEST_F(Baselines, ChartOfEveryActor) { EXPECT_MATCHES_BASELINE(chart(everyActor()), "chart"); }
TEST_F(Baselines, ChartWithTheRandomBand) { EXPECT_MATCHES_BASELINE(chart({curveFromAnalysis(pictured().ada)}), "chart_band"); }
TEST_F(Baselines, LogChart) { EXPECT_MATCHES_BASELINE(chart({curveFromAnalysis(pictured().ada)}, true), "chart_log"); }
TEST_F(Baselines, PlainCaptureChart) { EXPECT_MATCHES_BASELINE(chart({plainCapture()}), "chart_plain_capture"); }
TEST_F(Baselines, AnimationHeads) { EXPECT_MATCHES_BASELINE(animation(), "animation_heads"); }
TEST_F(Baselines, PerExpressionBars) { EXPECT_MATCHES_BASELINE(bars(), "shape_bars"); }

// The tolerance tells a changed picture: the same head without its selection is not a match.
TEST_F(Baselines, TheToleranceTellsAChangedPicture) {
  const QString fault = markerlab::test::compareWithBaseline(
      head(CameraPreset::Front, true, [](HeadScene&, const ActorAnalysis&) {}), "head_front",
      "head_front_unselected");
  EXPECT_TRUE(fault.contains("differs from its baseline")) << fault.toStdString();
}
