#include "demo/detail/performance.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "demo/detail/capture_settings.h"
#include "demo/detail/demo_math.h"

namespace markerlab::demo {

int shapeSectionStart(int shape) {
  return kNeutralFrames + kFramesPerShape * shape;
}
int shapeBasisFrame(int shape) {
  return shapeSectionStart(shape) + kRampFrames + kHoldFrames / 2;
}

Eigen::MatrixXd calibrationWeights(int shapeCount) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(shapeSectionStart(shapeCount), shapeCount);
  for (int k = 0; k < shapeCount; ++k)
    for (int i = 0; i < kFramesPerShape; ++i) {
      double value = 1.0;
      if (i < kRampFrames) value = smoothstep(static_cast<double>(i) / kRampFrames);
      if (i >= kRampFrames + kHoldFrames)
        value = smoothstep(static_cast<double>(kFramesPerShape - i) / kRampFrames);
      w(shapeSectionStart(k) + i, k) = value;
    }
  return w;
}

// A performance: the actor talks (phrases of back-to-back syllables that open the jaw, now
// and then with a lip shape) and, independently, makes sparse, overlapping expressions: every
// few tenths of a second one shape (now and then with its mirror, as faces are mostly
// symmetric) rises, holds and falls within 0.7-1.7 s, with at most six shapes at once.
// Talking gives the take the large, varied motion of real speech: the noise stays near 1 % of
// the marker variance, so that the poster's 98 % of variance is signal, not noise. Expressions
// come in shuffled rounds so every shape is played. A shape never overlaps itself, so weights
// stay in [0, 1].
Eigen::MatrixXd performanceWeights(const Scans& scans, int frames, Random& rng) {
  const int shapeCount = static_cast<int>(scans.shapeNames.size());
  const double seconds = frames / kDemoRateHz;
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(frames, shapeCount);
  std::vector<std::vector<std::pair<double, double>>> playing(shapeCount);
  auto isFree = [&](int shape, double start, double end) {
    for (const auto& [from, to] : playing[shape])
      if (start < to + 0.1 && from < end + 0.1) return false;
    return true;
  };
  // How many shapes play at some time of [start, end]: a face does a few things at once.
  auto playingDuring = [&](double start, double end) {
    int n = 0;
    for (int shape = 0; shape < shapeCount; ++shape)
      n += std::any_of(playing[shape].begin(), playing[shape].end(),
                       [&](const auto& p) { return start < p.second && p.first < end; });
    return n;
  };
  auto play = [&](int shape, double start, double end, double attack, double release, double peak) {
    playing[shape].emplace_back(start, end);
    for (int fr = static_cast<int>(std::ceil(start * kDemoRateHz));
         fr < frames && fr / kDemoRateHz <= end; ++fr) {
      const double t = fr / kDemoRateHz;
      w(fr, shape) += peak * smoothstep((t - start) / attack) * smoothstep((end - t) / release);
    }
  };

  const int jaw = scans.shapeIndex("jawOpen");
  const int lips[] = {scans.shapeIndex("lipLowerDown"), scans.shapeIndex("lipUpperUp"),
                      scans.shapeIndex("mouthPucker")};
  for (double now = 0.5 + rng.uniform(); now < seconds - 1.5;) {
    const double phraseEnd = std::min(now + 2.0 + 2.0 * rng.uniform(), seconds - 0.5);
    for (double syllable = 0.22 + 0.18 * rng.uniform(); now + syllable < phraseEnd;
         syllable = 0.22 + 0.18 * rng.uniform()) {
      // Syllables touch but do not overlap: each starts and ends at weight 0.
      play(jaw, now, now + syllable, syllable / 2, syllable / 2, 0.3 + 0.6 * rng.uniform());
      const int lip = lips[rng.below(std::size(lips))];
      if (rng.uniform() < 0.4 && isFree(lip, now, now + syllable))
        play(lip, now, now + syllable, syllable / 2, syllable / 2, 0.2 + 0.4 * rng.uniform());
      now += syllable;
    }
    now = phraseEnd + 0.3 + 0.5 * rng.uniform();
  }

  std::vector<int> round;
  for (double now = 0.5, wait = 0.0; now < seconds - 0.8; now += wait) {
    const double duration = 0.7 + rng.uniform();
    const double end = std::min(now + duration, seconds - 0.2);
    if (round.empty()) {
      round.resize(shapeCount);
      for (int i = 0; i < shapeCount; ++i) round[i] = i;
      for (int i = shapeCount - 1; i > 0; --i)
        std::swap(round[i], round[rng.below(static_cast<std::uint64_t>(i) + 1)]);
    }
    // The next shape of the round that is free now; a busy one waits for a later turn.
    auto next = std::find_if(round.rbegin(), round.rend(),
                             [&](int shape) { return isFree(shape, now, end); });
    // When the face is busy, try again a little later rather than lose the turn.
    wait = 0.05;
    if (next == round.rend() || playingDuring(now, end) > 4) continue;
    wait = 0.2 + 0.3 * rng.uniform();
    const int shape = *next;
    round.erase(std::next(next).base());
    const double attack = (end - now) * (0.25 + 0.15 * rng.uniform());
    const double release = (end - now) * (0.25 + 0.15 * rng.uniform());
    const double peak = 0.55 + 0.45 * rng.uniform();
    play(shape, now, end, attack, release, peak);
    const std::string& name = scans.shapeNames[shape];
    if (rng.uniform() < 0.35 && name.size() > 2 && name[name.size() - 2] == '_') {
      const std::string other = name.substr(0, name.size() - 1) + (name.back() == 'L' ? "R" : "L");
      const int mirror = scans.shapeIndex(other);
      if (mirror >= 0 && isFree(mirror, now, end)) {
        play(mirror, now, end, attack, release, peak * (0.8 + 0.2 * rng.uniform()));
        std::erase(round, mirror);
      }
    }
  }
  return w;
}

}  // namespace markerlab::demo
