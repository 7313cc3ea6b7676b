#pragma once
// Image comparison against committed baselines (tests/gui/baselines): a rendering that drifts
// (a colour map, a camera, glyph sizes, a chart's layout) fails with figures a person can
// judge, and the new image is written to the build folder beside a difference image so that
// they can look at it and, if it is right, copy it over the baseline
// (scripts/refresh-images.sh --baselines does that for all of them). A missing baseline fails
// too, with the new image written for review: a test never passes on a picture nobody saw.
// The tolerances allow for Mesa llvmpipe and font rasterisation, which differ by a few grey
// levels along edges between machines; a changed colour map, camera or layout moves far more.
#include <QDir>
#include <QImage>
#include <QString>
#include <algorithm>
#include <cstdlib>

namespace markerlab::test {

struct ImageDifference {
  double meanAbsolute = 0.0;  // mean over pixels and RGB channels, 0..255
  double badFraction = 0.0;   // pixels with a channel off by more than 64
};

inline ImageDifference imageDifference(const QImage& a, const QImage& b, QImage* diff = nullptr) {
  const QImage x = a.convertToFormat(QImage::Format_RGB32),
               y = b.convertToFormat(QImage::Format_RGB32);
  if (diff) *diff = QImage(x.size(), QImage::Format_RGB32);
  double sum = 0.0;
  long bad = 0;
  for (int r = 0; r < x.height(); ++r) {
    const QRgb* p = reinterpret_cast<const QRgb*>(x.constScanLine(r));
    const QRgb* q = reinterpret_cast<const QRgb*>(y.constScanLine(r));
    for (int c = 0; c < x.width(); ++c) {
      const int dr = std::abs(qRed(p[c]) - qRed(q[c])), dg = std::abs(qGreen(p[c]) - qGreen(q[c])),
                db = std::abs(qBlue(p[c]) - qBlue(q[c]));
      sum += dr + dg + db;
      const int worst = std::max({dr, dg, db});
      bad += worst > 64;
      if (diff) diff->setPixel(c, r, qRgb(std::min(255, 4 * worst), 0, 0));
    }
  }
  const double pixels = static_cast<double>(x.width()) * x.height();
  return {sum / (3.0 * pixels), bad / pixels};
}

// "" when `image` matches baseline `name`.png within the tolerances; else what is wrong.
// The image is written to the build folder as `saveAs`.png (default: `name`).
inline QString compareWithBaseline(const QImage& image, const QString& name,
                                   const QString& saveAs = {}, double maxMeanAbsolute = 1.5,
                                   double maxBadFraction = 0.005) {
  const QString baselinePath = QString(MARKERLAB_BASELINE_DIR) + "/" + name + ".png";
  const QString outDir = QString(MARKERLAB_OUTPUT_DIR) + "/baselines";
  const QString stem = saveAs.isEmpty() ? name : saveAs;
  const QString actualPath = outDir + "/" + stem + ".png";
  QDir().mkpath(outDir);
  image.save(actualPath);
  const QImage baseline(baselinePath);
  if (baseline.isNull())
    return "no baseline " + baselinePath + "; the new image is " + actualPath +
           " (look at it, then copy it there)";
  if (baseline.size() != image.size())
    return QString("%1 is %2 x %3, the baseline %4 x %5; the new image is %6")
        .arg(name)
        .arg(image.width())
        .arg(image.height())
        .arg(baseline.width())
        .arg(baseline.height())
        .arg(actualPath);
  QImage diff;
  const ImageDifference d = imageDifference(image, baseline, &diff);
  if (d.meanAbsolute <= maxMeanAbsolute && d.badFraction <= maxBadFraction) return {};
  const QString diffPath = outDir + "/" + stem + ".diff.png";
  diff.save(diffPath);
  return QString(
             "%1 differs from its baseline: mean difference %2 (at most %3), %4 % of the "
             "pixels off by more than 64 (at most %5 %); new image %6, difference %7")
      .arg(name)
      .arg(d.meanAbsolute, 0, 'f', 2)
      .arg(maxMeanAbsolute)
      .arg(100 * d.badFraction, 0, 'f', 3)
      .arg(100 * maxBadFraction)
      .arg(actualPath, diffPath);
}

}  // namespace markerlab::test

// One line per baseline test: EXPECT_MATCHES_BASELINE(image, "head_front").
#define EXPECT_MATCHES_BASELINE(image, name)                                         \
  do {                                                                               \
    const QString markerlabBaselineFault = markerlab::test::compareWithBaseline(image, name); \
    EXPECT_TRUE(markerlabBaselineFault.isEmpty()) << markerlabBaselineFault.toStdString();   \
  } while (false)
