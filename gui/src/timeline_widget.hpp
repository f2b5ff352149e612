// The task timeline, after the paper's Figure 5: one bar per task on a time axis, in lanes by
// priority, coloured by the states the host reported, the weight function drawn inside, the
// current-time cursor. Drag on the axis to scrub, the wheel zooms, a middle drag (or shift+wheel)
// pans, dragging a bar's end changes its start or end. With a bone chosen, only the tasks that
// touch it show, and a strip below says which task won the bone over time.
#ifndef LIVE_STUDIO_TIMELINE_WIDGET_HPP
#define LIVE_STUDIO_TIMELINE_WIDGET_HPP

#include <QColor>
#include <QPointF>
#include <QVector>
#include <QWidget>

#include <optional>
#include <vector>

#include "document.hpp"

namespace live::studio {

class TimelineWidget : public QWidget {
  Q_OBJECT

 public:
  static constexpr int kLabelWidth = 74;
  static constexpr int kAxisHeight = 22;
  static constexpr int kRowHeight = 24;

  struct Bar {
    size_t task = 0;  // index in the document's list
    int lane = 0;     // 0 high, 1 medium, 2 low
    int row = 0;      // the row within the widget, from the top
    QRectF rect;      // as drawn
  };

  explicit TimelineWidget(Document& document, QWidget* parent = nullptr);

  static QColor state_color(live_task_state state);
  static int lane_of(live_priority priority);

  double view_from() const { return from_; }
  double view_to() const { return to_; }
  void set_view(double from, double to);
  double time_to_x(double time) const;
  double x_to_time(double x) const;

  const std::vector<Bar>& bars() const { return bars_; }
  const Bar* bar_of(size_t task) const;
  // The bar under a point, or null.
  const Bar* bar_at(QPointF point) const;

  // Shows only the tasks that touch this bone, and who won it; a negative bone shows all.
  void set_bone_filter(int character, int bone);
  int filter_bone() const { return filter_bone_; }
  int selected() const { return selected_; }
  void set_selected(int task);

  QSize sizeHint() const override { return {900, 220}; }
  QSize minimumSizeHint() const override { return {300, 120}; }

 signals:
  void task_selected(int task);
  void task_times_edited(int task, double start, double end);
  void scrubbed(double time);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;

 private:
  void relayout();
  void place_bars();
  double bar_end(const TaskSpec& spec) const;
  void paint_bar(class QPainter& painter, const Bar& bar, double max_weight);
  void paint_winners(class QPainter& painter, int top);

  enum class Drag { none, scrub, pan, start, end };

  Document& document_;
  double from_ = 0.0;
  double to_ = 32.0;
  std::vector<Bar> bars_;
  int lane_rows_[3] = {1, 1, 1};
  int lane_first_row_[3] = {0, 1, 2};
  int rows_ = 3;
  int filter_character_ = -1;
  int filter_bone_ = -1;
  int selected_ = -1;
  Drag drag_ = Drag::none;
  int drag_task_ = -1;
  double drag_value_ = 0.0;
  double pan_anchor_time_ = 0.0;
  bool view_fitted_ = false;
  QVector<QPointF> curve_;  // scratch for the weight curves, reused every paint
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_TIMELINE_WIDGET_HPP
