#include "timeline_widget.hpp"

#include <QApplication>
#include <QEvent>
#include <QMouseEvent>
#include <QPaintEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

#include "live/host/scheduler.hpp"

namespace live::studio {

namespace {

constexpr double kEdgeGrab = 5.0;  // pixels either side of a bar's end that grab it
constexpr int kLanes = TimelineWidget::kLanes;
constexpr const char* kLaneNames[kLanes] = {"high", "medium", "low", "base"};

QColor lane_color(int lane) {
  static const QColor colors[kLanes] = {QColor(214, 190, 230), QColor(190, 212, 236),
                                        QColor(214, 226, 200), QColor(222, 214, 196)};
  return colors[std::clamp(lane, 0, kLanes - 1)];
}

// A steady colour per task id for the winners strip.
QColor id_color(const std::string& id) {
  const size_t hash = std::hash<std::string>{}(id);
  return QColor::fromHsv(static_cast<int>(hash % 360), 120, 225);
}

}  // namespace

TimelineWidget::TimelineWidget(Document& document, QWidget* parent)
    : QWidget(parent), document_(document) {
  setMouseTracking(true);
  setFocusPolicy(Qt::ClickFocus);
  setAttribute(Qt::WA_OpaquePaintEvent);
  connect(&document_, &Document::tasks_changed, this, [this] {
    if (selected_ >= static_cast<int>(document_.tasks().size())) selected_ = -1;
    relayout();
  });
  connect(&document_, &Document::time_changed, this, &TimelineWidget::on_time_changed);
  relayout();
}

QColor TimelineWidget::state_color(live_task_state state) {
  switch (state) {
    case LIVE_TASK_WAIT:
      return QColor(158, 158, 158);
    case LIVE_TASK_START:
      return QColor(242, 201, 76);
    case LIVE_TASK_RUN:
      return QColor(76, 175, 80);
    case LIVE_TASK_STANDBY:
      return QColor(255, 152, 0);
    case LIVE_TASK_KILL:
      return QColor(229, 57, 53);
  }
  return Qt::black;
}

int TimelineWidget::lane_of(live_priority priority) {
  switch (priority) {
    case LIVE_PRIORITY_HIGH:
      return 0;
    case LIVE_PRIORITY_MEDIUM:
      return 1;
    case LIVE_PRIORITY_BASE:
      return 3;
    default:
      return 2;
  }
}

void TimelineWidget::set_view(double from, double to) {
  if (!(to > from) || !std::isfinite(from) || !std::isfinite(to)) return;
  // Between a tenth of a second and a day on screen.
  const double span = std::clamp(to - from, 0.1, 86400.0);
  from_ = std::max(0.0, from);
  to_ = from_ + span;
  view_fitted_ = true;
  place_bars();
  update();
}

double TimelineWidget::time_to_x(double time) const {
  const double width = std::max(1, this->width() - kLabelWidth - 8);
  return kLabelWidth + (time - from_) / (to_ - from_) * width;
}

double TimelineWidget::x_to_time(double x) const {
  const double width = std::max(1, this->width() - kLabelWidth - 8);
  return from_ + (x - kLabelWidth) / width * (to_ - from_);
}

double TimelineWidget::bar_end(const TaskSpec& spec) const {
  double end = spec.end;
  if (std::isfinite(spec.kill_at)) end = std::min(end, spec.kill_at + spec.fade_out);
  // An open end runs off the view.
  return std::isfinite(end) ? end : std::max(to_, spec.start) + 1.0;
}

const TimelineWidget::Bar* TimelineWidget::bar_of(size_t task) const {
  for (const Bar& bar : bars_)
    if (bar.task == task) return &bar;
  return nullptr;
}

const TimelineWidget::Bar* TimelineWidget::bar_at(QPointF point) const {
  for (const Bar& bar : bars_) {
    if (bar.rect.adjusted(-kEdgeGrab, 0, kEdgeGrab, 0).contains(point)) return &bar;
  }
  return nullptr;
}

void TimelineWidget::set_bone_filter(int character, int bone) {
  filter_character_ = bone < 0 ? -1 : character;
  filter_bone_ = bone < 0 ? -1 : bone;
  relayout();
}

void TimelineWidget::set_selected(int task) {
  selected_ = task;
  invalidate_cache();
}

void TimelineWidget::resizeEvent(QResizeEvent*) {
  place_bars();
}

void TimelineWidget::changeEvent(QEvent* event) {
  if (event->type() == QEvent::PaletteChange || event->type() == QEvent::FontChange)
    invalidate_cache();
  QWidget::changeEvent(event);
}

void TimelineWidget::invalidate_cache() {
  cache_dirty_ = true;
  update();
}

uint64_t TimelineWidget::cache_signature() {
  // FNV-1a over a few numbers: no allocation, a handful of operations per frame.
  uint64_t hash = 1469598103934665603ull;
  auto mix = [&hash](uint64_t value) {
    hash ^= value;
    hash *= 1099511628211ull;
  };
  mix(document_.run_generation());
  const auto& rows = document_.timeline().tasks();
  mix(rows.size());
  if (filter_bone_ >= 0 &&
      static_cast<uint32_t>(filter_character_) < document_.session().character_count()) {
    // A change of winners closes the open interval: the set of the open one tells.
    document_.session()
        .scheduler(static_cast<uint32_t>(filter_character_))
        .bone_winners(static_cast<uint32_t>(filter_bone_), winners_scratch_);
    mix(winners_scratch_.size());
    for (uint32_t winner : winners_scratch_)
      mix(winner);
  }
  return hash;
}

size_t TimelineWidget::state_count(const Bar& bar) const {
  const int row = document_.timeline_row(bar.task);
  return row < 0 ? 0 : document_.timeline().tasks()[static_cast<size_t>(row)].states.size();
}

bool TimelineWidget::refresh_changed_bars() {
  if (bar_state_counts_.size() != bars_.size()) return false;
  const QRectF bars_area(kLabelWidth, kAxisHeight, width() - kLabelWidth, height());
  for (size_t b = 0; b < bars_.size(); ++b) {
    const size_t count = state_count(bars_[b]);
    if (count == bar_state_counts_[b]) continue;
    // A state closed and one opened: only this bar's colours change (its curve, name and
    // outline are on the layer above), so only they are drawn again, on both sides.
    bar_state_counts_[b] = count;
    for (const bool past : {false, true}) {
      QPainter painter(past ? &past_ : &future_);
      painter.setRenderHint(QPainter::Antialiasing, false);
      painter.setClipRect(bars_area);
      paint_bar(painter, bars_[b], past);
    }
    update(bars_[b].rect.toAlignedRect().adjusted(-1, -1, 1, 1));
  }
  return true;
}

void TimelineWidget::on_time_changed() {
  const uint64_t key = cache_signature();
  if (cache_dirty_ || key != cache_key_ || !refresh_changed_bars()) {
    cache_dirty_ = true;
    update();
    return;
  }
  // Only the strip between the cursor as painted and as it is now changes: the running states
  // grow over it and the cursor moves.
  const double x = time_to_x(document_.time());
  const double from = painted_cursor_x_ < 0.0 ? x : std::min(painted_cursor_x_, x);
  const double to = painted_cursor_x_ < 0.0 ? x : std::max(painted_cursor_x_, x);
  const int left = std::max(0, static_cast<int>(std::floor(from)) - 3);
  const int right = std::min(width(), static_cast<int>(std::ceil(to)) + 3);
  if (right > left) update(QRect(left, 0, right - left, height()));
}

void TimelineWidget::relayout() {
  const auto& tasks = document_.tasks();
  if (!view_fitted_) {
    from_ = 0.0;
    to_ = std::max(1.0, document_.duration());
  }
  // Tasks of a lane are packed into rows so that bars that overlap in time never overlap.
  std::vector<std::vector<double>> row_ends[kLanes];
  bars_.clear();
  for (size_t i = 0; i < tasks.size(); ++i) {
    if (filter_bone_ >= 0) {
      if (document_.task_character(i) != filter_character_) continue;
      const auto bones = document_.task_bones(i);
      if (!std::binary_search(bones.begin(), bones.end(), static_cast<uint32_t>(filter_bone_)))
        continue;
    }
    const int lane = lane_of(tasks[i].priority);
    const double start = tasks[i].start;
    const double end = std::isfinite(tasks[i].end) ? tasks[i].end : 1e300;
    auto& rows = row_ends[lane];
    size_t row = 0;
    while (row < rows.size() && !rows[row].empty() && rows[row].back() > start)
      ++row;
    if (row == rows.size()) rows.emplace_back();
    rows[row].push_back(end);
    Bar bar;
    bar.task = i;
    bar.lane = lane;
    bar.row = static_cast<int>(row);  // within the lane for now
    bars_.push_back(bar);
  }
  int first = 0;
  for (int lane = 0; lane < kLanes; ++lane) {
    lane_first_row_[lane] = first;
    lane_rows_[lane] = std::max<int>(1, static_cast<int>(row_ends[lane].size()));
    first += lane_rows_[lane];
  }
  rows_ = first;
  for (Bar& bar : bars_)
    bar.row += lane_first_row_[bar.lane];
  const int winners = filter_bone_ >= 0 ? kRowHeight + 6 : 0;
  setMinimumHeight(kAxisHeight + rows_ * kRowHeight + winners + 4);
  place_bars();
  update();
}

void TimelineWidget::place_bars() {
  invalidate_cache();
  const auto& tasks = document_.tasks();
  for (Bar& bar : bars_) {
    if (bar.task >= tasks.size()) continue;
    const TaskSpec& spec = tasks[bar.task];
    double start = spec.start, end = bar_end(spec);
    if (drag_task_ == static_cast<int>(bar.task) && drag_ == Drag::start) start = drag_value_;
    if (drag_task_ == static_cast<int>(bar.task) && drag_ == Drag::end) end = drag_value_;
    if (drag_task_ == static_cast<int>(bar.task) && drag_ == Drag::move) {
      end += drag_value_ - start;
      start = drag_value_;
    }
    const double x0 = time_to_x(start), x1 = time_to_x(end);
    bar.rect =
        QRectF(x0, kAxisHeight + bar.row * kRowHeight + 2, std::max(2.0, x1 - x0), kRowHeight - 4);
  }
}

void TimelineWidget::paint_bar(QPainter& painter, const Bar& bar, bool past) {
  const QRectF rect = bar.rect;
  painter.fillRect(rect, lane_color(bar.lane));
  painter.save();
  // Within the clip already set (the plot area): a bar that starts left of the view must not
  // paint over the lane labels.
  painter.setClipRect(rect, Qt::IntersectClip);
  const int row = document_.timeline_row(bar.task);
  if (row >= 0) {
    const TaskTimeline& timeline = document_.timeline().tasks()[static_cast<size_t>(row)];
    for (size_t s = 0; s < timeline.states.size(); ++s) {
      const StateInterval& state = timeline.states[s];
      // The state still running lasts until now: in the past picture to the bar's end (the
      // cursor cuts it), in the future one not at all.
      const bool running = s + 1 == timeline.states.size();
      if (running && !past) continue;
      const double x0 = time_to_x(state.from);
      const double x1 = running ? std::max(rect.right() + 1.0, x0 + 1.0)
                                : std::max(time_to_x(state.to), x0 + 1.0);
      painter.fillRect(QRectF(x0, rect.top(), x1 - x0, rect.height()), state_color(state.state));
    }
  } else {
    // Refused by the session: hatched.
    painter.fillRect(rect, QBrush(QColor(200, 60, 60), Qt::BDiagPattern));
  }
  painter.restore();
}

void TimelineWidget::paint_bar_marks(QPainter& painter, const Bar& bar, double max_weight) {
  const TaskSpec& spec = document_.tasks()[bar.task];
  const QRectF rect = bar.rect;
  painter.save();
  // Within the clip already set (the plot area): a bar that starts left of the view must not
  // paint over the lane labels.
  painter.setClipRect(rect, Qt::IntersectClip);
  // The weight function times the fades, on the task's own time, scaled to the heaviest task.
  // A constant weight without fades is a straight line: two points do.
  const double end = std::isfinite(spec.end) ? spec.end : bar_end(spec);
  double stop = spec.end;
  if (std::isfinite(spec.kill_at)) stop = std::min(stop, spec.kill_at + spec.fade_out);
  const bool flat =
      spec.weight.shape == LIVE_WEIGHT_CONSTANT && spec.fade_in <= 0.0 && spec.fade_out <= 0.0;
  const int samples = flat ? 1 : std::clamp(static_cast<int>(rect.width() / 4), 8, 200);
  curve_.resize(samples + 1);
  for (int k = 0; k <= samples; ++k) {
    const double t = spec.start + (end - spec.start) * k / samples;
    const double w = spec.weight.evaluate(normalised_time(spec, t)) *
                     fade_factor(t, spec.start, stop, spec.fade_in, spec.fade_out);
    curve_[k] = QPointF(time_to_x(t),
                        rect.bottom() - 2 - (rect.height() - 7) * std::min(1.0, w / max_weight));
  }
  QPen pen(QColor(30, 30, 60));
  pen.setCosmetic(true);
  painter.setPen(pen);
  painter.drawPolyline(curve_.constData(), static_cast<int>(curve_.size()));
  painter.setPen(Qt::black);
  // The name where the bar comes into view, so a bar panned half out still says what it is.
  QRectF name = rect.adjusted(4, 0, -2, 0);
  name.setLeft(std::max(name.left(), kLabelWidth + 4.0));
  painter.drawText(name, Qt::AlignVCenter | Qt::AlignLeft, QString::fromStdString(spec.id));
  painter.restore();
  const bool selected = selected_ == static_cast<int>(bar.task);
  painter.setPen(QPen(selected ? QColor(20, 90, 220) : QColor(60, 60, 60), selected ? 3 : 1));
  painter.setBrush(Qt::NoBrush);
  painter.drawRect(rect);
}

void TimelineWidget::paint_winners(QPainter& painter, int top, bool past) {
  const QRectF strip(kLabelWidth, top, width() - kLabelWidth - 8, kRowHeight - 4);
  painter.fillRect(QRectF(0, top, kLabelWidth - 4, kRowHeight - 4), palette().window());
  painter.setPen(Qt::black);
  painter.drawText(QRectF(4, top, kLabelWidth - 8, kRowHeight - 4), Qt::AlignVCenter, "winner");
  painter.save();
  painter.setClipRect(strip);
  auto draw = [&](double from, double to, const std::vector<std::string>& ids) {
    const double x0 = time_to_x(from), x1 = std::max(time_to_x(to), x0 + 1.0);
    const QRectF rect(x0, top, x1 - x0, kRowHeight - 4);
    QString text;
    for (const std::string& id : ids)
      text += (text.isEmpty() ? "" : " + ") + QString::fromStdString(id);
    painter.fillRect(rect, ids.empty() ? QColor(235, 235, 235) : id_color(ids.front()));
    painter.setPen(QColor(40, 40, 40));
    painter.drawRect(rect);
    painter.drawText(rect.adjusted(3, 0, 0, 0), Qt::AlignVCenter, text);
  };
  const SceneCharacter& character =
      document_.scene().characters[static_cast<size_t>(filter_character_)];
  const std::string& bone_name = character.skeleton->bone_name(static_cast<uint32_t>(filter_bone_));
  double closed_until = 0.0;
  for (const BoneTimeline* bone : document_.timeline().driven_bones()) {
    if (bone->character != character.name || bone->bone != bone_name) continue;
    for (const WinnerInterval& interval : bone->winners) {
      draw(interval.from, interval.to, interval.tasks);
      closed_until = std::max(closed_until, interval.to);
    }
  }
  // The interval still open: who wins the bone now, since the last change.
  const Session& session = document_.session();
  if (static_cast<uint32_t>(filter_character_) < session.character_count()) {
    std::vector<uint32_t> winners;
    const Scheduler& scheduler = session.scheduler(static_cast<uint32_t>(filter_character_));
    scheduler.bone_winners(static_cast<uint32_t>(filter_bone_), winners);
    if (!winners.empty() && past) {
      std::vector<std::string> ids;
      for (uint32_t w : winners)
        ids.push_back(scheduler.task_spec(w).id);
      // To the strip's end: the cursor cuts it.
      draw(closed_until, x_to_time(strip.right() + 1.0), ids);
    }
  }
  painter.restore();
}

void TimelineWidget::paint_background(QPainter& painter) {
  painter.fillRect(rect(), palette().base());
  painter.setRenderHint(QPainter::Antialiasing, false);
  // Lanes.
  for (int lane = 0; lane < kLanes; ++lane) {
    const QRectF band(0, kAxisHeight + lane_first_row_[lane] * kRowHeight, width(),
                      lane_rows_[lane] * kRowHeight);
    painter.fillRect(band, lane % 2 == 0 ? QColor(248, 248, 248) : QColor(238, 238, 238));
    painter.setPen(QColor(90, 90, 90));
    painter.drawText(
        band.adjusted(6, 0, 0, 0).intersected(QRectF(0, band.top(), kLabelWidth, band.height())),
        Qt::AlignVCenter | Qt::AlignLeft, kLaneNames[lane]);
  }
  // Axis, with ticks at a step that keeps labels apart.
  painter.fillRect(QRectF(0, 0, width(), kAxisHeight), QColor(225, 225, 230));
  const double seconds_per_pixel = (to_ - from_) / std::max(1, width() - kLabelWidth - 8);
  double step = 0.1;
  for (double candidate : {0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 30.0, 60.0, 120.0, 300.0,
                           600.0, 1800.0, 3600.0}) {
    step = candidate;
    if (candidate / seconds_per_pixel >= 60.0) break;
  }
  painter.setPen(QColor(80, 80, 80));
  for (double t = std::ceil(from_ / step) * step; t <= to_; t += step) {
    const double x = time_to_x(t);
    painter.drawLine(QPointF(x, kAxisHeight - 6), QPointF(x, kAxisHeight));
    painter.drawText(QPointF(x + 2, kAxisHeight - 8), QString::number(t, 'g', 4) + " s");
    painter.setPen(QColor(215, 215, 215));
    painter.drawLine(QPointF(x, kAxisHeight), QPointF(x, height()));
    painter.setPen(QColor(80, 80, 80));
  }
}

void TimelineWidget::rebuild_cache() {
  cache_key_ = cache_signature();
  cache_dirty_ = false;
  // Allocated on a rebuild only, which a change of the list or the view makes.
  bar_state_counts_.resize(bars_.size());
  for (size_t b = 0; b < bars_.size(); ++b)
    bar_state_counts_[b] = state_count(bars_[b]);
  const qreal ratio = devicePixelRatioF();
  const QSize pixels = (QSizeF(size()) * ratio).toSize().expandedTo(QSize(1, 1));
  // Reallocated only when the size changes.
  for (QPixmap* pixmap : {&past_, &future_}) {
    if (pixmap->size() != pixels) *pixmap = QPixmap(pixels);
    pixmap->setDevicePixelRatio(ratio);
  }
  if (marks_.size() != pixels) marks_ = QImage(pixels, QImage::Format_ARGB32_Premultiplied);
  marks_.setDevicePixelRatio(ratio);
  marks_.fill(Qt::transparent);
  {
    QPainter painter(&future_);
    paint_background(painter);
  }
  {
    // The background is the same for both: copied, not drawn again.
    QPainter painter(&past_);
    painter.setCompositionMode(QPainter::CompositionMode_Source);
    painter.drawPixmap(0, 0, future_);
  }
  const QRectF bars_area(kLabelWidth, kAxisHeight, width() - kLabelWidth, height());
  for (const bool past : {false, true}) {
    QPainter painter(past ? &past_ : &future_);
    painter.setRenderHint(QPainter::Antialiasing, false);
    painter.save();
    painter.setClipRect(bars_area);
    for (const Bar& bar : bars_)
      paint_bar(painter, bar, past);
    painter.restore();
    if (filter_bone_ >= 0 &&
        static_cast<size_t>(filter_character_) < document_.scene().characters.size())
      paint_winners(painter, kAxisHeight + rows_ * kRowHeight + 4, past);
  }
  // The curves, names and outlines are the same on both sides: drawn once, on a layer of
  // their own that goes over either.
  double max_weight = 1.0;
  for (const TaskSpec& spec : document_.tasks()) {
    max_weight = std::max<double>(max_weight, spec.weight.value);
    for (const auto& key : spec.weight.keys)
      max_weight = std::max(max_weight, key.second);
  }
  QPainter painter(&marks_);
  painter.setRenderHint(QPainter::Antialiasing, false);
  painter.setClipRect(bars_area);
  for (const Bar& bar : bars_)
    paint_bar_marks(painter, bar, max_weight);
}

void TimelineWidget::paintEvent(QPaintEvent* event) {
  if (cache_dirty_ || cache_signature() != cache_key_ || !refresh_changed_bars()) rebuild_cache();
  QPainter painter(this);
  // Left of the cursor the past picture, right of it the future one.
  const double x = time_to_x(document_.time());
  const int cut = std::clamp(static_cast<int>(std::lround(x)), 0, width());
  const qreal ratio = past_.devicePixelRatio();
  for (const bool past : {true, false}) {
    const QRect side = past ? QRect(0, 0, cut, height()) : QRect(cut, 0, width() - cut, height());
    const QRect target = side.intersected(event->rect());
    if (target.isEmpty()) continue;
    const QRectF source(target.x() * ratio, target.y() * ratio, target.width() * ratio,
                        target.height() * ratio);
    painter.drawPixmap(QRectF(target), past ? past_ : future_, source);
  }
  const QRect target = event->rect().intersected(rect());
  painter.drawImage(QRectF(target), marks_,
                    QRectF(target.x() * ratio, target.y() * ratio, target.width() * ratio,
                           target.height() * ratio));
  // The current time.
  if (x >= kLabelWidth) {
    painter.setPen(QPen(QColor(220, 0, 0), 2));
    painter.drawLine(QPointF(x, 0), QPointF(x, height()));
  }
  painted_cursor_x_ = x;
}

double TimelineWidget::snap_to_frame(double time) const {
  const double fps = document_.fps();
  return std::max(0.0, std::round(time * fps) / fps);
}

void TimelineWidget::mousePressEvent(QMouseEvent* event) {
  const QPointF point = event->position();
  if (event->button() == Qt::MiddleButton) {
    drag_ = Drag::pan;
    pan_anchor_time_ = x_to_time(point.x());
    return;
  }
  if (event->button() != Qt::LeftButton) return;
  if (point.y() > kAxisHeight) {
    if (const Bar* bar = bar_at(point)) {
      selected_ = static_cast<int>(bar->task);
      emit task_selected(selected_);
      const TaskSpec& spec = document_.tasks()[bar->task];
      drag_task_ = static_cast<int>(bar->task);
      if (std::abs(point.x() - bar->rect.left()) <= kEdgeGrab) {
        drag_ = Drag::start;
        drag_value_ = snap_to_frame(x_to_time(point.x()));
      } else if (std::abs(point.x() - bar->rect.right()) <= kEdgeGrab && std::isfinite(spec.end)) {
        drag_ = Drag::end;
        drag_value_ = snap_to_frame(x_to_time(point.x()));
      } else {
        // A move once the pointer has gone the drag distance; a click only selects.
        drag_ = Drag::pressed;
        press_point_ = point;
        grab_offset_ = x_to_time(point.x()) - spec.start;
        drag_value_ = spec.start;
      }
      invalidate_cache();
      return;
    }
  }
  drag_ = Drag::scrub;
  emit scrubbed(std::max(0.0, x_to_time(point.x())));
}

void TimelineWidget::mouseMoveEvent(QMouseEvent* event) {
  const QPointF point = event->position();
  switch (drag_) {
    case Drag::scrub:
      emit scrubbed(std::max(0.0, x_to_time(point.x())));
      return;
    case Drag::pan: {
      const double shift = pan_anchor_time_ - x_to_time(point.x());
      set_view(from_ + shift, to_ + shift);
      return;
    }
    case Drag::pressed:
      if (std::abs(point.x() - press_point_.x()) < QApplication::startDragDistance()) return;
      drag_ = Drag::move;
      [[fallthrough]];
    case Drag::move:
      drag_value_ = snap_to_frame(x_to_time(point.x()) - grab_offset_);
      place_bars();
      update();
      return;
    case Drag::start:
    case Drag::end:
      // Whole frames, as the host steps: a bar's ends land where a frame is computed.
      drag_value_ = snap_to_frame(x_to_time(point.x()));
      place_bars();
      update();
      return;
    case Drag::none: {
      const Bar* bar = point.y() > kAxisHeight ? bar_at(point) : nullptr;
      const bool edge = bar != nullptr && (std::abs(point.x() - bar->rect.left()) <= kEdgeGrab ||
                                           std::abs(point.x() - bar->rect.right()) <= kEdgeGrab);
      setCursor(edge ? Qt::SizeHorCursor : Qt::ArrowCursor);
      return;
    }
  }
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent*) {
  const Drag drag = drag_;
  const int task = drag_task_;
  drag_ = Drag::none;
  drag_task_ = -1;
  if ((drag == Drag::start || drag == Drag::end || drag == Drag::move) && task >= 0 &&
      static_cast<size_t>(task) < document_.tasks().size()) {
    const TaskSpec& spec = document_.tasks()[static_cast<size_t>(task)];
    // A frame apart at least, so the bar keeps a length.
    const double frame = 1.0 / document_.fps();
    double start = spec.start, end = spec.end;
    if (drag == Drag::start) start = std::clamp(drag_value_, 0.0, std::max(0.0, end - frame));
    if (drag == Drag::end) end = std::max(drag_value_, start + frame);
    if (drag == Drag::move) {
      start = drag_value_;
      end = spec.end + (start - spec.start);  // an open end stays open
    }
    place_bars();
    if (start != spec.start || end != spec.end) emit task_times_edited(task, start, end);
  }
}

void TimelineWidget::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  const double horizontal = event->angleDelta().x() / 120.0;
  if ((event->modifiers() & Qt::ShiftModifier) || horizontal != 0.0) {
    const double shift = -(to_ - from_) * 0.1 * (horizontal != 0.0 ? horizontal : steps);
    set_view(from_ + shift, to_ + shift);
  } else {
    const double anchor = x_to_time(event->position().x());
    const double factor = std::pow(0.8, steps);
    set_view(anchor - (anchor - from_) * factor, anchor + (to_ - anchor) * factor);
  }
  event->accept();
}

}  // namespace live::studio
