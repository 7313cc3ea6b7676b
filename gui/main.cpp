// markerlab: the desktop front end. Thin: the window, and a study to open from the command line.
#include <QApplication>
#include <QCommandLineParser>
#include <QTimer>

#include "main_window.h"
#include "vtk_view.h"

int main(int argc, char** argv) {
  // VTK needs a 3.2 core profile, which must be the default before the application exists.
  markerlab::gui::VtkView::setDefaultSurfaceFormat();
  QApplication app(argc, argv);
  QApplication::setOrganizationName("MarkerLab");
  QApplication::setApplicationName("MarkerLab");
  QApplication::setApplicationVersion(MARKERLAB_VERSION);
  QCommandLineParser parser;
  parser.setApplicationDescription("Marker selection for facial motion capture");
  parser.addHelpOption();
  parser.addVersionOption();
  parser.addPositionalArgument("file", "a study (*.study.json) or saved results (results.json)");
  QCommandLineOption demo("demo", "open the built-in demo study");
  parser.addOption(demo);
  parser.process(app);
  markerlab::gui::MainWindow window;
  window.show();
  if (!parser.positionalArguments().isEmpty())
    window.openFile(parser.positionalArguments().front());
  else if (parser.isSet(demo))
    window.openDemoStudy();
  return app.exec();
}
