#include "gui/layout_edit_panel.h"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QVBoxLayout>
#include <cmath>
#include <utility>

#include "gui/set_score_worker.h"

namespace markerlab::gui {

namespace {

// %g with 4 digits, as the chart's hover text says errors.
QString number(double v) {
  return std::isfinite(v) ? QString::number(v, 'g', 4) : QStringLiteral("undetermined");
}

const std::vector<int> kNoSet;

}  // namespace

LayoutEditPanel::LayoutEditPanel(QWidget* parent) : QWidget(parent) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  title_ = new QLabel;
  QFont bold = title_->font();
  bold.setBold(true);
  title_->setFont(bold);
  layout->addWidget(title_);
  fromLabel_ = new QLabel;
  fromLabel_->setWordWrap(true);
  layout->addWidget(fromLabel_);
  auto* start = new QHBoxLayout;
  fromCurrent_ = new QPushButton("From current set");
  fromCurrent_->setToolTip("Edit a copy of the set shown now (any selector's, at any size)");
  fromLayout_ = new QPushButton("From layout…");
  fromLayout_->setToolTip("Edit the face markers of a layout file (*.layout.json)");
  start->addWidget(fromCurrent_);
  start->addWidget(fromLayout_);
  layout->addLayout(start);
  auto* edit = new QHBoxLayout;
  undo_ = new QPushButton("Undo");
  undo_->setShortcut(QKeySequence::Undo);
  redo_ = new QPushButton("Redo");
  redo_->setShortcut(QKeySequence::Redo);
  save_ = new QPushButton("Save as layout…");
  edit->addWidget(undo_);
  edit->addWidget(redo_);
  edit->addWidget(save_);
  layout->addLayout(edit);
  pairsLocked_ = new QCheckBox("Pairs move together");
  pairsLocked_->setToolTip(
      "A marker and its mirror partner go in and out together; untick to "
      "move one alone");
  pairsLocked_->setChecked(true);
  onHead_ = new QCheckBox("Click markers on the head to take them in or out");
  onHead_->setChecked(true);
  layout->addWidget(pairsLocked_);
  layout->addWidget(onHead_);
  scoreLabel_ = new QLabel;
  scoreLabel_->setWordWrap(true);
  scoreLabel_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(scoreLabel_);
  list_ = new QListWidget;
  list_->setToolTip("Ticked: in the edited set");
  layout->addWidget(list_, 1);

  connect(fromCurrent_, &QPushButton::clicked, this, &LayoutEditPanel::startFromCurrentAsked);
  connect(fromLayout_, &QPushButton::clicked, this, &LayoutEditPanel::startFromLayoutAsked);
  connect(save_, &QPushButton::clicked, this, &LayoutEditPanel::saveAsked);
  connect(undo_, &QPushButton::clicked, this, &LayoutEditPanel::undo);
  connect(redo_, &QPushButton::clicked, this, &LayoutEditPanel::redo);
  connect(pairsLocked_, &QCheckBox::toggled, this, &LayoutEditPanel::setPairsLocked);
  connect(list_, &QListWidget::itemChanged, this, [this](QListWidgetItem* item) {
    if (fillingList_) return;
    const int marker = item->data(Qt::UserRole).toInt();
    // The tick asks for the marker's new state; toggle() may move its partner too.
    if ((item->checkState() == Qt::Checked) != (editor_ && editor_->contains(marker)))
      toggle(marker);
  });
  worker_ = std::make_unique<SetScoreWorker>([this](SetScoreResult result) {
    QMetaObject::invokeMethod(
        this, [this, result = std::move(result)]() mutable { onScored(std::move(result)); },
        Qt::QueuedConnection);
  });
  refreshLabels();
}

LayoutEditPanel::~LayoutEditPanel() {
  worker_.reset();  // joined while the panel it delivers to still exists
}

void LayoutEditPanel::begin(Source source, std::vector<int> start, const QString& from) {
  source_ = std::move(source);
  const Actor& actor = source_.study->actors.at(source_.actor);
  editor_ = std::make_unique<SetEditor>(mirrorPartners(*source_.analysis, actor.layout),
                                        std::move(start));
  editor_->setPairsLocked(pairsLocked_->isChecked());
  from_ = from;
  score_.reset();
  scoredSet_.clear();
  refreshList();
  changed();
}

void LayoutEditPanel::end() {
  if (!editor_) return;
  editor_.reset();
  source_ = {};
  score_.reset();
  scoredSet_.clear();
  ++generation_;  // a score on its way is of a set that has gone
  refreshList();
  refreshLabels();
  emit setChanged();
}

QString LayoutEditPanel::actor() const {
  return editor_ ? QString::fromStdString(source_.study->actors.at(source_.actor).name) : QString();
}

const std::vector<int>& LayoutEditPanel::set() const {
  return editor_ ? editor_->set() : kNoSet;
}

void LayoutEditPanel::toggle(int faceMarker) {
  if (!editor_) return;
  const std::vector<int> before = editor_->set();
  editor_->toggle(faceMarker);
  if (editor_->set() != before) changed();
}

bool LayoutEditPanel::undo() {
  if (!editor_ || !editor_->undo()) return false;
  changed();
  return true;
}

bool LayoutEditPanel::redo() {
  if (!editor_ || !editor_->redo()) return false;
  changed();
  return true;
}

void LayoutEditPanel::setPairsLocked(bool locked) {
  if (pairsLocked_->isChecked() != locked) pairsLocked_->setChecked(locked);  // emits again
  if (editor_) editor_->setPairsLocked(locked);
}

bool LayoutEditPanel::pairsLocked() const {
  return pairsLocked_->isChecked();
}

bool LayoutEditPanel::editsOnHead() const {
  return editor_ && onHead_->isChecked();
}

bool LayoutEditPanel::scoreIsCurrent() const {
  return editor_ && score_ && scoredSet_ == editor_->set();
}

int LayoutEditPanel::scoresStarted() const {
  return worker_->scoresStarted();
}

int LayoutEditPanel::mostScoresAtOnce() const {
  return worker_->mostAtOnce();
}

bool LayoutEditPanel::listChecked(int faceMarker) const {
  if (faceMarker < 0 || faceMarker >= list_->count()) return false;
  return list_->item(faceMarker)->checkState() == Qt::Checked;
}

void LayoutEditPanel::changed() {
  changedAt_ = std::chrono::steady_clock::now();
  fillingList_ = true;
  for (int i = 0; i < list_->count(); ++i)
    list_->item(i)->setCheckState(editor_->contains(i) ? Qt::Checked : Qt::Unchecked);
  fillingList_ = false;
  ++generation_;  // a score on its way is of the set before
  if (!editor_->set().empty())
    worker_->submit({source_.study, source_.actor, source_.analysis, source_.parameters,
                     editor_->set(), generation_});
  refreshLabels();
  emit setChanged();
}

void LayoutEditPanel::onScored(SetScoreResult result) {
  if (result.request.generation != generation_ || !editor_) return;  // replaced meanwhile
  if (!result.error.empty()) {
    score_.reset();
    scoredSet_.clear();
    scoreLabel_->setText("Cannot score this set: " + QString::fromStdString(result.error));
    return;
  }
  score_ = std::move(result.score);
  scoredSet_ = result.request.faceMarkers;
  refreshLabels();
  emit scored();  // the window draws the chart's point and the bars before this returns
  lastLatencyMs_ =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - changedAt_)
          .count();
  emit measured(QString("edited set of %1 markers: scores shown %2 ms after the change (the "
                        "solve %3 ms)")
                    .arg(scoredSet_.size())
                    .arg(lastLatencyMs_, 0, 'f', 1)
                    .arg(1000.0 * result.solveSeconds, 0, 'f', 1));
}

void LayoutEditPanel::refreshList() {
  fillingList_ = true;
  list_->clear();
  if (editor_) {
    const ActorAnalysis& a = *source_.analysis;
    const Layout& layout = source_.study->actors.at(source_.actor).layout;
    for (std::size_t i = 0; i < a.faceMarkerNames.size(); ++i) {
      const LayoutMarker& m = layout.markers[a.faceMarkerLayoutIndex[i]];
      QString text = QString::fromStdString(m.name);
      if (!m.mirror.empty()) text += "  (pair: " + QString::fromStdString(m.mirror) + ")";
      auto* item = new QListWidgetItem(text, list_);
      item->setData(Qt::UserRole, static_cast<int>(i));
      item->setFlags(Qt::ItemIsEnabled | Qt::ItemIsUserCheckable);
      item->setCheckState(editor_->contains(static_cast<int>(i)) ? Qt::Checked : Qt::Unchecked);
    }
  }
  fillingList_ = false;
}

QString LayoutEditPanel::title() const {
  return editor_ ? QString("edited: %1 markers").arg(editor_->set().size())
                 : QString("No edited set");
}

QString LayoutEditPanel::scoreText() const {
  if (!editor_) return {};
  if (editor_->set().empty()) return "No face marker in the set: nothing to score.";
  if (!score_) return "Scoring…";
  const SelectedSet& s = score_->set;
  QString text = QString("Weight MSE %1 over every frame").arg(number(s.error));
  text += s.errorHeldout ? QString(", %1 held out").arg(number(*s.errorHeldout))
                         : QString(" (no held-out error: the run had one fold)");
  const int count = static_cast<int>(s.faceMarkers.size());
  if (score_->randomDraws > 0)
    text += QString(".\nRank: %1 % of %2 random layouts of %3 markers have a lower error")
                .arg(score_->randomPercentile, 0, 'f', 0)
                .arg(score_->randomDraws)
                .arg(count);
  else
    text += QString(".\nNo random layouts of %1 markers to rank it among.").arg(count);
  if (!scoreIsCurrent()) text += "\n(of the set before the last change; scoring…)";
  return text;
}

void LayoutEditPanel::refreshLabels() {
  title_->setText(title());
  fromLabel_->setText(editor_ ? "Started from " + from_
                              : "Start from the current set (any selector's) or a layout "
                                "file, then tick markers here or click them on the head.");
  scoreLabel_->setText(scoreText());
  undo_->setEnabled(editor_ && editor_->canUndo());
  redo_->setEnabled(editor_ && editor_->canRedo());
  save_->setEnabled(editor_ && !editor_->set().empty());
}

}  // namespace markerlab::gui
