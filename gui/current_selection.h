#pragma once
// The one current study, actor and set of the window: PFA's set at k, or a set of another
// selector (greedy, consensus, a compared layout) by its marker count. Every view that shows "the current set"
// (window title, study tree row, head, chart ring, animation, hover line) is drawn from this
// object when it changes, and none keeps a copy of its own, so they cannot disagree.
#include <QObject>
#include <QString>

namespace markerlab::gui {

class CurrentSelection : public QObject {
  Q_OBJECT
 public:
  using QObject::QObject;
  QString study() const { return study_; }  // the study's display name; empty: none loaded
  QString actor() const { return actor_; }  // empty: none
  int k() const { return k_; }              // -1: no result to choose from, or not PFA's set
  // The selector of the current set when it is not PFA's ("greedy", "compared:FILE", ...);
  // empty: PFA's set at k().
  QString selector() const { return selector_; }
  int count() const { return count_; }  // the face markers of that set; -1 for PFA's

  // Sets all at once, so that observers never see a new actor with the old k. Emits
  // changed() once when anything differs; returns whether it did. `set`: PFA's set at k.
  bool set(const QString& study, const QString& actor, int k) {
    return assign(study, actor, k, {}, -1);
  }
  // Another selector's set of `count` face markers (a chart point that is not PFA's): no k.
  bool setSet(const QString& study, const QString& actor, const QString& selector, int count) {
    return assign(study, actor, -1, selector, count);
  }
  bool clear() { return set({}, {}, -1); }

  // "study — actor, k = 5 — MarkerLab" (or "…, greedy: 12 markers"), "[*]" marking unsaved
  // results (QWidget::setWindowModified).
  QString windowTitle() const;
  // The name a study is shown by: its file name, or "demo study" for the built-in one.
  static QString studyName(const QString& source);

 signals:
  // `actorChanged`: the actor or the study changed, not only k.
  void changed(bool actorChanged);

 private:
  bool assign(const QString& study, const QString& actor, int k, const QString& selector,
              int count);

  QString study_, actor_, selector_;
  int k_ = -1, count_ = -1;
};

}  // namespace markerlab::gui
