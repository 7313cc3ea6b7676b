#pragma once
// The one current study, actor and k of the window. Every view that shows "the current set"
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
  int k() const { return k_; }              // -1: no result to choose from

  // Sets all three at once, so that observers never see a new actor with the old k. Emits
  // changed() once when anything differs; returns whether it did.
  bool set(const QString& study, const QString& actor, int k);
  bool clear() { return set({}, {}, -1); }

  // "study — actor — MarkerLab", "[*]" marking unsaved results (QWidget::setWindowModified).
  QString windowTitle() const;
  // The name a study is shown by: its file name, or "demo study" for the built-in one.
  static QString studyName(const QString& source);

 signals:
  // `actorChanged`: the actor or the study changed, not only k.
  void changed(bool actorChanged);

 private:
  QString study_, actor_;
  int k_ = -1;
};

}  // namespace markerlab::gui
