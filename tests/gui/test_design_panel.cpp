// The design mode and the design's picture: the panel after a run shows what the core gives
// for the same options, the slider steps through greedy's sets, Save writes a layout that
// reads back, and the picture numbers the sites (an image baseline, and the numbers found
// where the sites are).
#include <gtest/gtest.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>

#include <QAction>
#include <QDir>
#include <QDoubleSpinBox>
#include <QSignalSpy>
#include <QSlider>
#include <QTest>
#include <cmath>
#include <memory>
#include <random>

#include "core/design/layout_design.h"
#include "demo/demo_study.h"
#include "gui/analysis_job.h"
#include "gui/design_figure.h"
#include "gui/design_panel.h"
#include "gui/design_scene.h"
#include "gui/figure_files.h"
#include "gui/main_window.h"
#include "image_compare.h"
#include "io/layout_io.h"
#include "io/file_error.h"
#include "io/weights_csv.h"
#include "temp_folder.h"

extern bool markerlabHaveDisplay;

using namespace markerlab;
using namespace markerlab::gui;

namespace {

// Seconds, not the CLI's defaults: few markers, a small mix, few restarts.
DesignOptions smallDesign() {
  DesignOptions o;
  o.maxFaceMarkers = 12;
  o.builtinCombinations = 60;
  o.screenFrames = 60;
  o.pfaRestarts = 20;
  o.randomDraws = 10;
  o.everyCount = true;
  return o;
}

std::shared_ptr<const LoadedStudy> demoStudy() {
  static const std::shared_ptr<const LoadedStudy> study = [] {
    auto s = std::make_shared<LoadedStudy>();
    s->source = "built-in demo study";
    s->study = makeDemoStudy();
    return std::shared_ptr<const LoadedStudy>(s);
  }();
  return study;
}

// The design the panel must show, computed here straight from the core.
const LayoutDesign& coreDesign() {
  static const LayoutDesign design = [] {
    const Actor& a = demoStudy()->study.actors.front();
    DesignInput input;
    input.scans = &*a.scans;
    input.actorLayout = &a.layout;
    return designLayout(input, smallDesign());
  }();
  return design;
}

std::vector<int> sorted(std::vector<int> v) {
  std::sort(v.begin(), v.end());
  return v;
}

class DesignGui : public markerlab::test::TempFolderTest {
 protected:
  void SetUp() override {
    TempFolderTest::SetUp();
    if (!markerlabHaveDisplay) GTEST_SKIP() << "no X display: run the GUI tests under xvfb-run";
  }
  // A panel with a finished run of smallDesign().
  std::unique_ptr<DesignPanel> designedPanel() {
    auto panel = std::make_unique<DesignPanel>(demoStudy(), 0);
    panel->setOptions(smallDesign());
    panel->show();
    EXPECT_TRUE(QTest::qWaitForWindowExposed(panel.get()));
    QSignalSpy finished(panel.get(), &DesignPanel::designFinished);
    panel->startDesign();
    EXPECT_TRUE(panel->running());
    EXPECT_TRUE(finished.wait(120000));
    EXPECT_EQ(finished.count(), 1);
    if (finished.count() == 1) {
      EXPECT_TRUE(finished.front().front().toBool())
          << finished.front()[1].toString().toStdString();
    }
    return panel;
  }
};

}  // namespace

TEST_F(DesignGui, PanelShowsTheCoresCountAndErrorsAfterARun) {
  const auto panel = designedPanel();
  ASSERT_NE(panel->design(), nullptr);
  const LayoutDesign& core = coreDesign();
  ASSERT_FALSE(core.greedySequence.empty());
  // At the end of the slider: the core's greedy choice, its count and both errors.
  const DesignedSet& last = core.greedySequence.back();
  EXPECT_EQ(panel->slider()->value(), panel->slider()->maximum());
  EXPECT_EQ(panel->faceMarkerCount(), static_cast<int>(last.vertices.size()));
  ASSERT_NE(panel->currentSet(), nullptr);
  EXPECT_EQ(panel->currentSet()->mse, last.mse);
  EXPECT_EQ(panel->currentSet()->mseHeldout, last.mseHeldout);
  const QString text = panel->errorText();
  EXPECT_TRUE(text.startsWith(QString("%1 face markers").arg(last.vertices.size())))
      << text.toStdString();
  EXPECT_TRUE(text.contains(QString::number(std::sqrt(last.mse), 'g', 3))) << text.toStdString();
  EXPECT_TRUE(text.contains(QString::number(std::sqrt(last.mseHeldout), 'g', 3)))
      << text.toStdString();
  // The head: the candidates as points, the chosen sites as the layout's face markers.
  EXPECT_EQ(panel->scene().candidates(), core.candidates.faceVertices);
  EXPECT_EQ(sorted(panel->scene().faceVertices()), sorted(last.vertices));
  // What a user sees (docs/images/design-panel-demo.png, scripts/refresh-images.sh).
  QTest::qWait(100);
  QDir().mkpath(MARKERLAB_OUTPUT_DIR);
  panel->grab().save(QString(MARKERLAB_OUTPUT_DIR) + "/design_panel.png");
}

TEST_F(DesignGui, SliderShowsTheDesignsSetOfThatCount) {
  const auto panel = designedPanel();
  const LayoutDesign& core = coreDesign();
  ASSERT_GE(core.greedySequence.size(), 3u);
  ASSERT_EQ(panel->slider()->maximum() + 1, static_cast<int>(core.greedySequence.size()));
  for (int step : {0, static_cast<int>(core.greedySequence.size()) / 2}) {
    panel->slider()->setValue(step);
    const DesignedSet& set = core.greedySequence[static_cast<std::size_t>(step)];
    EXPECT_EQ(panel->faceMarkerCount(), static_cast<int>(set.vertices.size()));
    EXPECT_EQ(sorted(panel->scene().faceVertices()), sorted(set.vertices)) << "step " << step;
    EXPECT_TRUE(panel->errorText().contains(QString::number(std::sqrt(set.mseHeldout), 'g', 3)));
  }
  // Fewer markers, more error: the held-out error of the smallest set exceeds the largest's.
  EXPECT_GT(core.greedySequence.front().mseHeldout, core.greedySequence.back().mseHeldout);
}

TEST_F(DesignGui, SaveWritesTheStepsLayoutThatReadsBack) {
  const auto panel = designedPanel();
  panel->slider()->setValue(1);
  const DesignedSet& set = coreDesign().greedySequence[1];
  EXPECT_TRUE(panel->suggestedFileName().endsWith(
      QString(".design%1.layout.json").arg(set.vertices.size(), 2, 10, QChar('0'))))
      << panel->suggestedFileName().toStdString();
  const std::filesystem::path path = dir_ / "saved.layout.json";
  panel->saveLayout(QString::fromStdString(path.string()));
  const Layout back = readLayout(path);
  std::vector<int> face;
  int head = 0;
  for (const LayoutMarker& m : back.markers) {
    if (m.role == MarkerRole::Head) {
      ++head;
      continue;
    }
    ASSERT_TRUE(m.vertex) << m.name;
    face.push_back(*m.vertex);
  }
  EXPECT_EQ(sorted(face), sorted(set.vertices));
  int coreHead = 0;
  for (const DesignedMarker& m : coreDesign().markers) coreHead += m.role == MarkerRole::Head;
  EXPECT_GE(coreHead, 4);
  EXPECT_EQ(head, coreHead);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

// A performance from a file, as design --weights: the panel designs on it (the core's design
// on the same matrix), names it, and a file whose columns are not the scans' shapes is refused
// with its name while the weights set before stay.
TEST_F(DesignGui, PerformanceWeightsFromAFileAreWhatTheDesignRunsOn) {
  const Actor& a = demoStudy()->study.actors.front();
  WeightTable table;
  table.shapeNames = a.scans->shapeNames;
  const int frames = 80;
  table.values = Eigen::MatrixXd::Zero(frames, static_cast<Eigen::Index>(table.shapeNames.size()));
  std::mt19937 random(7);
  std::uniform_int_distribution<int> shape(0, static_cast<int>(table.shapeNames.size()) - 1);
  std::uniform_real_distribution<double> strength(0.2, 1.0);
  for (int f = 0; f < frames; ++f) {
    table.frames.push_back(f);
    for (int i = 0; i < 3; ++i) table.values(f, shape(random)) = strength(random);
  }
  const std::filesystem::path file = dir_ / "performance.weights.csv";
  writeWeightsCsv(file, table);

  auto panel = std::make_unique<DesignPanel>(demoStudy(), 0);
  panel->setOptions(smallDesign());
  EXPECT_TRUE(panel->weightsSummary().contains("Chosen on: the built-in mix"))
      << panel->weightsSummary().toStdString();
  panel->setPerformanceWeights(QString::fromStdString(file.string()));
  EXPECT_TRUE(panel->weightsSummary().contains("Chosen on: performance.weights.csv (80 frames)"))
      << panel->weightsSummary().toStdString();

  WeightTable wrong = table;
  wrong.shapeNames.back() = "notAShapeOfTheScans";
  const std::filesystem::path bad = dir_ / "wrong.weights.csv";
  writeWeightsCsv(bad, wrong);
  try {
    panel->setHeldOutWeights(QString::fromStdString(bad.string()));
    ADD_FAILURE() << "a weights file with a shape the scans lack was taken";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("wrong.weights.csv"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("notAShapeOfTheScans"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(panel->weightsSummary().contains("Chosen on: performance.weights.csv"));

  QSignalSpy finished(panel.get(), &DesignPanel::designFinished);
  panel->startDesign();
  ASSERT_TRUE(finished.wait(120000));
  ASSERT_TRUE(finished.front().front().toBool()) << finished.front()[1].toString().toStdString();

  DesignInput input;
  input.scans = &*a.scans;
  input.actorLayout = &a.layout;
  input.weights = table.values;
  const LayoutDesign core = designLayout(input, smallDesign());
  ASSERT_NE(panel->design(), nullptr);
  ASSERT_EQ(panel->design()->greedySequence.size(), core.greedySequence.size());
  const DesignedSet& last = core.greedySequence.back();
  EXPECT_EQ(sorted(panel->currentSet()->vertices), sorted(last.vertices));
  EXPECT_EQ(panel->currentSet()->mse, last.mse);
  EXPECT_EQ(panel->currentSet()->mseHeldout, last.mseHeldout);
  // Not the built-in mix's design: the file made a difference.
  EXPECT_NE(panel->currentSet()->mse, coreDesign().greedySequence.back().mse);
}

// The spacing and noise boxes and a layout to extend, as design --min-spacing, --noise and
// --keep: the panel's run is the core's with the same options, its face sites are that far
// apart, and an extended layout keeps every face marker of the file.
TEST_F(DesignGui, SpacingNoiseAndAKeptLayoutAreWhatTheDesignRunsWith) {
  const Actor& a = demoStudy()->study.actors.front();
  const auto first = designedPanel();
  first->slider()->setValue(1);
  const std::vector<int> keptSites = first->currentSet()->vertices;
  const std::filesystem::path keptFile = dir_ / "kept.layout.json";
  first->saveLayout(QString::fromStdString(keptFile.string()));

  auto panel = std::make_unique<DesignPanel>(demoStudy(), 0);
  panel->setOptions(smallDesign());
  panel->findChild<QDoubleSpinBox*>("designSpacing")->setValue(12.0);
  panel->findChild<QDoubleSpinBox*>("designNoise")->setValue(0.35);
  panel->setKeptLayout(QString::fromStdString(keptFile.string()));
  EXPECT_EQ(panel->options().candidates.minSpacingMm, 12.0);
  EXPECT_EQ(panel->options().noiseMm, 0.35);
  EXPECT_TRUE(panel->weightsSummary().contains(
      QString("Extends kept.layout.json (%1 face markers kept)").arg(keptSites.size())))
      << panel->weightsSummary().toStdString();
  EXPECT_THROW(panel->setKeptLayout(QString::fromStdString((dir_ / "absent.json").string())),
               std::exception);
  EXPECT_TRUE(panel->weightsSummary().contains("Extends kept.layout.json"));

  QSignalSpy finished(panel.get(), &DesignPanel::designFinished);
  panel->startDesign();
  ASSERT_TRUE(finished.wait(120000));
  ASSERT_TRUE(finished.front().front().toBool()) << finished.front()[1].toString().toStdString();

  DesignOptions options = smallDesign();
  options.candidates.minSpacingMm = 12.0;
  options.noiseMm = 0.35;
  const Layout kept = readLayout(keptFile);
  DesignInput input;
  input.scans = &*a.scans;
  input.actorLayout = &a.layout;
  input.keep = &kept;
  const LayoutDesign core = designLayout(input, options);
  ASSERT_FALSE(core.greedySequence.empty());
  const DesignedSet& last = core.greedySequence.back();
  ASSERT_NE(panel->currentSet(), nullptr);
  EXPECT_EQ(sorted(panel->currentSet()->vertices), sorted(last.vertices));
  EXPECT_EQ(panel->currentSet()->mse, last.mse);
  EXPECT_EQ(panel->currentSet()->mseHeldout, last.mseHeldout);
  for (int v : keptSites)
    EXPECT_NE(std::find(last.vertices.begin(), last.vertices.end(), v), last.vertices.end())
        << "kept site " << v;
  // Spacing between the sites the design added (the kept ones were placed 8 mm apart).
  std::vector<Eigen::Vector3d> added;
  for (const DesignedMarker& m : panel->currentSet()->markers)
    if (m.role == MarkerRole::Face && m.vertex &&
        std::find(keptSites.begin(), keptSites.end(), *m.vertex) == keptSites.end())
      added.push_back(m.positionMm);
  ASSERT_GE(added.size(), 2u);
  for (std::size_t i = 0; i < added.size(); ++i)
    for (std::size_t j = i + 1; j < added.size(); ++j)
      EXPECT_GE((added[i] - added[j]).norm(), 12.0 - 1e-9) << i << " " << j;
}

TEST_F(DesignGui, CancelledRunLeavesWhatWasShown) {
  auto panel = std::make_unique<DesignPanel>(demoStudy(), 0);
  panel->setOptions(smallDesign());
  QSignalSpy finished(panel.get(), &DesignPanel::designFinished);
  panel->startDesign();
  panel->cancelDesign();
  ASSERT_TRUE(finished.wait(60000));
  EXPECT_FALSE(finished.front().front().toBool());
  EXPECT_EQ(panel->design(), nullptr);
  EXPECT_EQ(panel->faceMarkerCount(), 0);
  EXPECT_FALSE(panel->running());
}

TEST_F(DesignGui, ToolsMenuOpensThePanelForTheStudysActor) {
  MainWindow window;
  QSignalSpy loaded(&window, &MainWindow::studyLoaded);
  window.openDemoStudy();
  ASSERT_TRUE(loaded.wait(60000));
  QAction* design = window.action("designLayout");
  ASSERT_NE(design, nullptr);
  EXPECT_TRUE(design->isEnabled());
  DesignPanel* panel = window.openDesignPanel();
  ASSERT_NE(panel, nullptr);
  EXPECT_TRUE(panel->isVisible());
  EXPECT_TRUE(panel->windowTitle().contains(
      QString::fromStdString(window.study()->study.actors.front().name)));
  panel->close();
}

// The picture of a design: three files, the PNG 1600 x 1200, and a number beside every site
// the front view shows: where the numbered picture is dark and the bare one is not.
TEST_F(DesignGui, FigureNumbersTheSitesAndMatchesItsBaseline) {
  const LayoutDesign& core = coreDesign();
  const Scans& scans = *demoStudy()->study.actors.front().scans;
  const Layout layout = toLayout(core);
  const std::vector<std::filesystem::path> files =
      writeDesignFigures(scans, layout, dir_ / "A.head.png");
  ASSERT_EQ(files, designFigureFiles(dir_ / "A.head.png"));
  for (const auto& f : files) EXPECT_GT(std::filesystem::file_size(f), 1000u) << f;
  const QImage png(QString::fromStdString(files[0].string()));
  EXPECT_EQ(png.size(), QSize(kDesignFigureWidth, kDesignFigureHeight));

  const int width = 800, height = 600;
  const QImage numbered = renderDesignImage(scans, layout, {}, width, height, true);
  const QImage bare = renderDesignImage(scans, layout, {}, width, height, false);
  // The sites' pixels from a scene of the test's own at the same size.
  auto window = vtkSmartPointer<vtkRenderWindow>::New();
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  auto renderer = vtkSmartPointer<vtkRenderer>::New();
  window->AddRenderer(renderer);
  DesignScene scene(renderer);
  scene.show(scans, layout, true);
  window->Render();
  int labelled = 0, face = 0;
  const double font = height / 48.0;
  for (std::size_t m = 0; m < layout.markers.size(); ++m) {
    if (layout.markers[m].role != MarkerRole::Face) continue;
    ++face;
    const Eigen::Vector2d p = scene.project(static_cast<int>(m));
    const int x0 = static_cast<int>(p.x() + 0.3 * font), y1 = height - static_cast<int>(p.y());
    int dark = 0;  // text pixels: near black in the numbered picture only
    for (int y = std::max(0, y1 - static_cast<int>(2 * font)); y < std::min(height, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(width, x0 + static_cast<int>(3 * font)); ++x)
        dark += qGray(numbered.pixel(x, y)) < 60 && qGray(bare.pixel(x, y)) > 100;
    labelled += dark >= 4;
  }
  EXPECT_GE(labelled, face * 9 / 10) << labelled << " of " << face << " face sites numbered";
  const QString fault = markerlab::test::compareWithBaseline(numbered, "design_head");
  EXPECT_TRUE(fault.isEmpty()) << fault.toStdString();
}
