// The task timeline, after the paper's Figure 5: one bar per task on a time axis, in lanes by
// priority, coloured by the states the host reported, the weight function drawn inside, the
// current-time cursor. Drag on the axis to scrub, the wheel zooms, a middle drag (or shift+wheel)
// pans, dragging a bar's end changes its start or end and dragging its body moves it (to whole
// frames). With a bone chosen, only the tasks that
// touch it show, and a strip below says which task won the bone over time.
#ifndef LIVE_STUDIO_TIMELINE_WIDGET_HPP
#define LIVE_STUDIO_TIMELINE_WIDGET_HPP

#include <QColor>
#include <QImage>
#include <QPixmap>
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
  static constexpr int kLanes = 4;  // one per priority, high on top, base at the bottom

  struct Bar {
    size_t task = 0;  // index in the document's list
    int lane = 0;     // 0 high, 1 medium, 2 low, 3 base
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
  void changeEvent(QEvent* event) override;

 private:
  void relayout();
  void place_bars();
  double bar_end(const TaskSpec& spec) const;
  // The picture as of now, for the part left of the cursor (`past`: the states still running
  // reach the bar's end) or right of it (they are not drawn).
  void paint_bar(class QPainter& painter, const Bar& bar, bool past);
  // A bar's weight curve, name and outline: the same either side of the cursor.
  void paint_bar_marks(class QPainter& painter, const Bar& bar, double max_weight);
  void paint_winners(class QPainter& painter, int top, bool past);
  void paint_background(class QPainter& painter);
  // Everything but the cursor changes only with the list, the view, the size, the selection or
  // the recorded intervals, so it is drawn into two pixmaps (past, future) that each paint cuts
  // at the cursor, with a transparent layer of what both share (curves, names, outlines) drawn
  // once and put over them. A frame then costs a few blits of the strip the cursor moved over.
  void invalidate_cache();
  void rebuild_cache();
  // Changes when the pixmaps must be drawn again whole: a new run (a rebuild, a seek back), a
  // task more in the recorder, the filtered bone's current winners. Within a run the recorded
  // states only grow, so a bar's count of states says when its colours change.
  uint64_t cache_signature();
  size_t state_count(const Bar& bar) const;
  // Draws again the colours of the bars that gained a state; false when the cache does not
  // know the bars (then it must be rebuilt).
  bool refresh_changed_bars();
  void on_time_changed();

  // pressed: on a bar's body, not yet moved the drag distance (a click selects only).
  enum class Drag { none, scrub, pan, start, end, pressed, move };
  double snap_to_frame(double time) const;

  Document& document_;
  double from_ = 0.0;
  double to_ = 32.0;
  std::vector<Bar> bars_;
  int lane_rows_[kLanes] = {1, 1, 1, 1};
  int lane_first_row_[kLanes] = {0, 1, 2, 3};
  int rows_ = kLanes;
  int filter_character_ = -1;
  int filter_bone_ = -1;
  int selected_ = -1;
  Drag drag_ = Drag::none;
  int drag_task_ = -1;
  double drag_value_ = 0.0;  // the dragged end, or the moved start, snapped to a frame
  QPointF press_point_;
  double grab_offset_ = 0.0;  // seconds from the task's start to where its bar was grabbed
  double pan_anchor_time_ = 0.0;
  bool view_fitted_ = false;
  QVector<QPointF> curve_;  // scratch for the weight curves, reused every paint
  QPixmap past_, future_;
  QImage marks_;
  bool cache_dirty_ = true;
  uint64_t cache_key_ = 0;
  double painted_cursor_x_ = -1.0;  // where the last paint drew the cursor
  std::vector<uint32_t> winners_scratch_;
  std::vector<size_t> bar_state_counts_;  // per bar, its states when last drawn
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_TIMELINE_WIDGET_HPP
