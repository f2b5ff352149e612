// Playback: a wall-clock driven player over the document (play, pause, step, loop, speed) and
// its tool bar (with the frame rate and the time).
#ifndef LIVE_STUDIO_TRANSPORT_HPP
#define LIVE_STUDIO_TRANSPORT_HPP

#include <QElapsedTimer>
#include <QTimer>
#include <QToolBar>

class QAction;
class QCheckBox;
class QDoubleSpinBox;
class QLabel;

namespace live::studio {

class Document;

class Player : public QObject {
  Q_OBJECT

 public:
  // Frames computed per timer tick at most: a slow machine plays slower instead of freezing.
  static constexpr int kMaxFramesPerTick = 4;

  explicit Player(Document& document, QObject* parent = nullptr);

  bool playing() const { return timer_.isActive(); }
  double speed() const { return speed_; }
  bool loop() const { return loop_; }

 public slots:
  void play();
  void pause();
  void toggle();
  void step();
  void rewind();
  void set_speed(double speed);
  void set_loop(bool loop);
  // One tick, as the timer calls it (public so tests can drive playback without waiting).
  void tick();

 signals:
  void playing_changed(bool playing);

 private:
  Document& document_;
  QTimer timer_;
  QElapsedTimer clock_;
  double speed_ = 1.0;
  bool loop_ = true;
  double owed_ = 0.0;  // seconds of run time not computed yet
};

class TransportBar : public QToolBar {
  Q_OBJECT

 public:
  TransportBar(Document& document, Player& player, QWidget* parent = nullptr);
  ~TransportBar() override;

  QAction* play_action() const { return play_; }
  QAction* step_action() const { return step_; }
  QAction* rewind_action() const { return rewind_; }
  QDoubleSpinBox* speed_box() const { return speed_; }
  QDoubleSpinBox* fps_box() const { return fps_; }

 private:
  void refresh_time();

  Document& document_;
  QAction* play_ = nullptr;
  QAction* step_ = nullptr;
  QAction* rewind_ = nullptr;
  QCheckBox* loop_ = nullptr;
  QDoubleSpinBox* speed_ = nullptr;
  QDoubleSpinBox* fps_ = nullptr;
  QLabel* time_ = nullptr;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_TRANSPORT_HPP
