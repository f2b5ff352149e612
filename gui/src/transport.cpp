#include "transport.hpp"

#include <QAction>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QLabel>
#include <QStyle>

#include <cmath>

#include "document.hpp"

namespace live::studio {

Player::Player(Document& document, QObject* parent) : QObject(parent), document_(document) {
  timer_.setInterval(1000 / 60);
  timer_.setTimerType(Qt::PreciseTimer);
  connect(&timer_, &QTimer::timeout, this, &Player::tick);
}

void Player::play() {
  if (playing()) return;
  owed_ = 0.0;
  clock_.start();
  timer_.start();
  emit playing_changed(true);
}

void Player::pause() {
  if (!playing()) return;
  timer_.stop();
  emit playing_changed(false);
}

void Player::toggle() {
  playing() ? pause() : play();
}

void Player::step() {
  pause();
  document_.step();
}

void Player::rewind() {
  document_.seek(0.0);
}

void Player::set_speed(double speed) {
  if (speed > 0.0) speed_ = speed;
}

void Player::set_loop(bool loop) {
  loop_ = loop;
}

void Player::tick() {
  const double elapsed = clock_.isValid() ? clock_.restart() / 1000.0 : 1.0 / 60.0;
  owed_ += elapsed * speed_;
  const double dt = 1.0 / document_.fps();
  int frames = 0;
  while (owed_ >= dt && frames < kMaxFramesPerTick) {
    if (loop_ && document_.time() + dt > document_.duration()) {
      document_.seek(0.0);
    } else {
      document_.step();
    }
    owed_ -= dt;
    ++frames;
  }
  // What could not be computed in time is dropped: playback slows down rather than piling up.
  if (frames == kMaxFramesPerTick) owed_ = std::min(owed_, dt);
}

TransportBar::TransportBar(Document& document, Player& player, QWidget* parent)
    : QToolBar("Transport", parent), document_(document) {
  setObjectName("transport");
  // The style's icons, not symbol characters: fonts such as DejaVu Sans have no ⏮ or ⏸, and a
  // missing glyph draws as a box.
  setToolButtonStyle(Qt::ToolButtonTextBesideIcon);
  const QStyle& look = *style();
  rewind_ =
      addAction(look.standardIcon(QStyle::SP_MediaSkipBackward), "Start", &player, &Player::rewind);
  rewind_->setObjectName("rewind");
  rewind_->setShortcut(Qt::Key_Home);
  play_ = addAction(look.standardIcon(QStyle::SP_MediaPlay), "Play", &player, &Player::toggle);
  play_->setObjectName("play");
  play_->setShortcut(Qt::Key_Space);
  play_->setCheckable(true);
  step_ = addAction(look.standardIcon(QStyle::SP_MediaSeekForward), "Step", &player, &Player::step);
  step_->setObjectName("step");
  step_->setShortcut(Qt::Key_Period);
  for (QAction* action : {rewind_, play_, step_})
    action->setToolTip(QString("%1 (%2)").arg(
        action->text(), action->shortcut().toString(QKeySequence::NativeText)));
  connect(&player, &Player::playing_changed, this, [this](bool playing) {
    play_->setChecked(playing);
    play_->setText(playing ? "Pause" : "Play");
    play_->setIcon(style()->standardIcon(playing ? QStyle::SP_MediaPause : QStyle::SP_MediaPlay));
  });
  addSeparator();
  loop_ = new QCheckBox("Loop", this);
  loop_->setChecked(player.loop());
  connect(loop_, &QCheckBox::toggled, &player, &Player::set_loop);
  addWidget(loop_);
  addWidget(new QLabel(" Speed ", this));
  speed_ = new QDoubleSpinBox(this);
  speed_->setRange(0.05, 8.0);
  speed_->setSingleStep(0.25);
  speed_->setValue(1.0);
  speed_->setSuffix("×");
  connect(speed_, &QDoubleSpinBox::valueChanged, &player, &Player::set_speed);
  addWidget(speed_);
  addWidget(new QLabel(" Frame rate ", this));
  fps_ = new QDoubleSpinBox(this);
  fps_->setRange(1.0, 240.0);
  fps_->setDecimals(1);
  fps_->setValue(document.fps());
  fps_->setSuffix(" fps");
  connect(fps_, &QDoubleSpinBox::editingFinished, this,
          [this] { document_.set_fps(fps_->value()); });
  addWidget(fps_);
  addSeparator();
  time_ = new QLabel(this);
  time_->setMinimumWidth(150);
  addWidget(time_);
  connect(&document_, &Document::time_changed, this, &TransportBar::refresh_time);
  refresh_time();
}

TransportBar::~TransportBar() {
  // While Qt takes the bar down, its children lose focus and the frame-rate box says its editing
  // finished; by then this is no TransportBar any more (UBSan caught the lambda reading it), so
  // the box must no longer call into it.
  disconnect(fps_, nullptr, this, nullptr);
}

void TransportBar::refresh_time() {
  time_->setText(QString(" t = %1 s  (frame %2)")
                     .arg(document_.time(), 0, 'f', 2)
                     .arg(document_.session().frame()));
}

}  // namespace live::studio
