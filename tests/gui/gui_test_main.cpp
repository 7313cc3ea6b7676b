// GUI tests need an X display (run them under xvfb-run); listing them does not, which is what
// CTest's test discovery does at build time.
#include <gtest/gtest.h>

#include <QApplication>
#include <cstring>

#include "gui/vtk_view.h"

bool markerlabHaveDisplay = false;

int main(int argc, char** argv) {
  bool listing = false;
  for (int i = 1; i < argc; ++i)
    listing = listing || std::strcmp(argv[i], "--gtest_list_tests") == 0;
  ::testing::InitGoogleTest(&argc, argv);
  if (listing) return RUN_ALL_TESTS();
  markerlabHaveDisplay =
      qEnvironmentVariableIsSet("DISPLAY") || qEnvironmentVariableIsSet("QT_QPA_PLATFORM");
  if (!markerlabHaveDisplay) qputenv("QT_QPA_PLATFORM", "offscreen");
  qputenv("MARKERLAB_NO_DIALOGS", "1");  // an error dialog's modal loop would hang a test
  markerlab::gui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("MarkerLabTests");
  QApplication::setApplicationName("MarkerLabTests");
  return RUN_ALL_TESTS();
}
