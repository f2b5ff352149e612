// The GUI's models and its own actions, offscreen: adding, editing, killing and removing tasks,
// undo and redo, the timeline following the host while playing, task files saved and opened.
#include <QApplication>
#include <QComboBox>
#include <QTemporaryDir>
#include <QWheelEvent>
#include <QtTest>

#include <cmath>
#include <fstream>
#include <set>

#include "commands.hpp"
#include "document.hpp"
#include "live/io/load.hpp"
#include "main_window.hpp"
#include "order_box.hpp"
#include "scene_tree.hpp"
#include "studio_test.hpp"
#include "task_editor.hpp"
#include "task_file_writer.hpp"
#include "timeline_widget.hpp"
#include "transport.hpp"

using namespace live;
using namespace live::studio;

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void write_file(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

TaskSpec pose_task(const PluginRegistry& plugins, const std::string& id, const std::string& bone,
                   double start, double end) {
  TaskSpec spec;
  spec.id = id;
  spec.mcm = "pose";
  spec.bones = {bone};
  spec.start = start;
  spec.end = end;
  spec.priority = LIVE_PRIORITY_MEDIUM;
  spec.params = ParamSet::defaults(*plugins.find_mcm("pose").descriptor);
  spec.params.find("euler_deg")->numbers = {10.0, 20.0, 30.0};
  return spec;
}

}  // namespace

class TestDocument : public QObject {
  Q_OBJECT

  PluginRegistry plugins_;
  std::unique_ptr<MainWindow> window_;
  QStringList errors_;
  QTemporaryDir dir_;

  MainWindow& window() { return *window_; }
  Document& doc() { return window_->document(); }

 private slots:
  void initTestCase() {
    QVERIFY2(test::load_test_plugins(plugins_), "the pose plugin was not found");
  }

  void init() { window_ = test::make_window(plugins_, errors_, QMessageBox::Cancel); }

  void cleanup() {
    window_->document().set_modified(false);
    window_.reset();
  }

  void starts_with_the_demo_all_accepted() {
    QCOMPARE(doc().tasks().size(), size_t{8});
    for (size_t i = 0; i < doc().tasks().size(); ++i)
      QVERIFY2(doc().task_ref(i).has_value(), doc().task_refusal(i).c_str());
    QCOMPARE(doc().time(), 0.0);
    QVERIFY(!doc().modified());
  }

  void the_timeline_follows_the_host_while_playing() {
    window().show();
    const TimelineWidget& timeline = *window().timeline();
    const int task1 = doc().index_of("bend-elbow-40");
    const int task2 = doc().index_of("bend-elbow-80");
    const int bow = doc().index_of("bow");
    const int lean = doc().index_of("lean");
    // Lanes by priority: bow is high, bend-elbow-80 medium, bend-elbow-40 and lean low.
    QCOMPARE(timeline.bar_of(size_t(bow))->lane, 0);
    QCOMPARE(timeline.bar_of(size_t(task2))->lane, 1);
    QCOMPARE(timeline.bar_of(size_t(task1))->lane, 2);
    QCOMPARE(timeline.bar_of(size_t(lean))->lane, 2);
    // bend-elbow-40 and look-around overlap in the low lane, so they get rows of their own.
    QVERIFY(timeline.bar_of(size_t(task1))->row !=
            timeline.bar_of(size_t(doc().index_of("look-around")))->row);

    // Play through the timer's own tick until 12 s of run time have been computed.
    window().player().set_speed(8.0);
    window().player().play();
    QTRY_VERIFY_WITH_TIMEOUT(doc().time() >= 12.0, 60000);
    window().player().pause();
    window().player().set_speed(1.0);
    const double now = doc().time();
    // At 12 s: bend-elbow-80 (medium, 10-30 s) holds the forearm, so bend-elbow-40 (low) waits in
    // STANDBY; bow (high, 8-16 s) holds the spine over lean (low, open).
    QCOMPARE(doc().task_state(size_t(task1)), LIVE_TASK_STANDBY);
    QCOMPARE(doc().task_state(size_t(task2)), LIVE_TASK_RUN);
    QCOMPARE(doc().task_state(size_t(bow)), LIVE_TASK_RUN);
    QCOMPARE(doc().task_state(size_t(lean)), LIVE_TASK_STANDBY);
    QCOMPARE(doc().task_state(size_t(doc().index_of("twist-forearm"))), LIVE_TASK_WAIT);

    // The host's intervals for bend-elbow-40: WAIT to 2 s, START, RUN, STANDBY from 10 s.
    const TaskTimeline& row = doc().timeline().tasks()[size_t(doc().timeline_row(size_t(task1)))];
    std::vector<live_task_state> states;
    for (const StateInterval& interval : row.states)
      states.push_back(interval.state);
    QCOMPARE(states, (std::vector<live_task_state>{LIVE_TASK_WAIT, LIVE_TASK_START, LIVE_TASK_RUN,
                                                   LIVE_TASK_STANDBY}));
    // START on the first frame at or after 2 s; STANDBY once bend-elbow-80 drives the bone, on
    // its start frame (10 s) or the one after.
    const double frame = 1.0 / doc().fps();
    QCOMPARE(row.states[1].from, 2.0);
    QVERIFY(row.states[3].from >= 10.0 && row.states[3].from <= 10.0 + frame + 1e-9);

    // The bar shows those states in their colours, at their times.
    const QImage image = window().timeline()->grab().toImage();
    const TimelineWidget::Bar& bar = *timeline.bar_of(size_t(task1));
    const int y = static_cast<int>(bar.rect.top()) + 3;
    auto color_at = [&](double t) {
      return image.pixelColor(static_cast<int>(std::lround(timeline.time_to_x(t))), y);
    };
    QCOMPARE(color_at(6.0), TimelineWidget::state_color(LIVE_TASK_RUN));
    QCOMPARE(color_at(11.0), TimelineWidget::state_color(LIVE_TASK_STANDBY));
    // Not reached yet: the lane's planned colour, not a state's.
    QVERIFY(color_at(now + 3.0) != TimelineWidget::state_color(LIVE_TASK_STANDBY));
    QVERIFY(color_at(now + 3.0) != TimelineWidget::state_color(LIVE_TASK_RUN));

    // Played on without an edit (the timeline keeps its picture between frames): the running
    // state now reaches the new time, and what comes after it is still the planned colour.
    doc().seek(now + 4.0);
    const QImage later = window().timeline()->grab().toImage();
    auto later_at = [&](double t) {
      return later.pixelColor(static_cast<int>(std::lround(timeline.time_to_x(t))), y);
    };
    QCOMPARE(later_at(now + 3.0), TimelineWidget::state_color(LIVE_TASK_STANDBY));
    QCOMPARE(later_at(11.0), TimelineWidget::state_color(LIVE_TASK_STANDBY));
    QVERIFY(later_at(now + 7.0) != TimelineWidget::state_color(LIVE_TASK_STANDBY));
  }

  void adds_edits_kills_and_removes_through_the_actions_with_undo() {
    TaskEditor& editor = *window().editor();
    window().select_task(-1);
    editor.set_spec(pose_task(plugins_, "wave2", "RightArm", 1.0, 5.0));
    window().action("add_task")->trigger();
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join("\n")));
    QCOMPARE(doc().tasks().size(), size_t{9});
    const size_t added = size_t(doc().index_of("wave2"));
    QCOMPARE(added, size_t{8});
    QVERIFY(doc().task_ref(added).has_value());
    QCOMPARE(doc().tasks()[added].params.find("euler_deg")->numbers,
             (std::vector<double>{10.0, 20.0, 30.0}));
    QCOMPARE(window().selected_task(), 8);
    QVERIFY(doc().modified());

    // Edit: start at 2 s through the editor and the apply action.
    editor.set_spec(pose_task(plugins_, "wave2", "RightArm", 2.0, 5.0));
    window().action("apply_task")->trigger();
    QCOMPARE(doc().tasks()[added].start, 2.0);

    // Kill at 3 s (frame 90 at 30 fps) while it runs; it is KILL on the next frame.
    doc().seek(3.0);
    QCOMPARE(doc().task_state(added), LIVE_TASK_RUN);
    window().action("kill_task")->trigger();
    QCOMPARE(doc().tasks()[added].kill_at, 3.0);
    doc().seek(3.5);
    QCOMPARE(doc().task_state(added), LIVE_TASK_KILL);
    // Killing it again is refused with a message.
    QVERIFY(!window().kill_task(int(added)));
    QCOMPARE(errors_.size(), 1);
    QVERIFY(errors_.front().contains("not running"));

    window().action("remove_task")->trigger();
    QCOMPARE(doc().tasks().size(), size_t{8});
    QCOMPARE(doc().index_of("wave2"), -1);
    QCOMPARE(window().undo_stack().count(), 4);

    // Undo each step, in reverse.
    window().action("undo")->trigger();
    QCOMPARE(doc().index_of("wave2"), 8);
    window().action("undo")->trigger();
    QVERIFY(std::isinf(doc().tasks()[added].kill_at));
    QCOMPARE(doc().task_state(added), LIVE_TASK_RUN);  // at 3.5 s, no kill any more
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks()[added].start, 1.0);
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks().size(), size_t{8});
    QVERIFY(!doc().modified());  // back where it was opened
    // And redo them all.
    for (int i = 0; i < 4; ++i)
      window().action("redo")->trigger();
    QCOMPARE(doc().tasks().size(), size_t{8});
    QCOMPARE(doc().index_of("wave2"), -1);
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks()[added].kill_at, 3.0);
    QCOMPARE(doc().tasks()[added].start, 2.0);
  }

  // A base task goes through the editor (its priority box offers base) and gets the fourth lane,
  // below low.
  void a_base_task_is_edited_and_drawn_in_its_own_lane() {
    TaskEditor& editor = *window().editor();
    window().select_task(-1);
    TaskSpec stance = pose_task(plugins_, "stance", "Spine", 0.0, 5.0);
    stance.priority = LIVE_PRIORITY_BASE;
    editor.set_spec(stance);
    window().action("add_task")->trigger();
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join("\n")));
    const int added = doc().index_of("stance");
    QVERIFY(added >= 0);
    QCOMPARE(doc().tasks()[size_t(added)].priority, LIVE_PRIORITY_BASE);
    QCOMPARE(window().timeline()->bar_of(size_t(added))->lane, 3);
    QCOMPARE(TimelineWidget::lane_of(LIVE_PRIORITY_LOW), 2);
  }

  // The document's run keeps the host's idle under its tasks, as `live run` does, unless the
  // task file turns it off; the idle is no task of the list.
  void the_run_keeps_the_idle_unless_the_file_turns_it_off() {
    auto has_idle = [this] {
      const Scheduler& scheduler = doc().session().scheduler(0);
      for (uint32_t t = 0; t < scheduler.task_count(); ++t)
        if (scheduler.task_spec(t).id == "idle" &&
            scheduler.task_spec(t).priority == LIVE_PRIORITY_BASE)
          return true;
      return false;
    };
    QVERIFY(has_idle());
    QVERIFY(doc().idle_refusal().empty());
    QCOMPARE(doc().tasks().size(), size_t{8});
    TaskFile file = doc().task_file();
    file.idle = false;
    doc().set_task_file(file);
    QVERIFY(!has_idle());
  }

  // Undo and redo with the editor open: the form shows the task as it is after each, so that
  // Apply never re-applies an edit just undone.
  void the_editor_follows_undo_and_redo() {
    TaskEditor& editor = *window().editor();
    const int raise = doc().index_of("raise-left-arm");  // 4-14 s
    window().select_task(raise);
    auto shown_end = [&] {
      TaskSpec spec;
      QString error;
      if (!editor.read(spec, &error)) qWarning("%s", qPrintable(error));
      return spec.end;
    };
    QCOMPARE(shown_end(), 14.0);
    TaskSpec edited = doc().tasks()[size_t(raise)];
    edited.end = 10.0;
    editor.set_spec(edited);
    window().action("apply_task")->trigger();
    QCOMPARE(doc().tasks()[size_t(raise)].end, 10.0);
    QCOMPARE(window().undo_stack().count(), 1);

    window().action("undo")->trigger();
    QCOMPARE(doc().tasks()[size_t(raise)].end, 14.0);
    QCOMPARE(editor.task_index(), raise);
    QCOMPARE(shown_end(), 14.0);
    window().action("redo")->trigger();
    QCOMPARE(shown_end(), 10.0);
    window().action("undo")->trigger();
    QCOMPARE(shown_end(), 14.0);
    // Apply now changes nothing and adds no step: the form is the task as it is.
    window().action("apply_task")->trigger();
    QCOMPARE(doc().tasks()[size_t(raise)].end, 14.0);
    QCOMPARE(window().undo_stack().count(), 1);
    QCOMPARE(window().undo_stack().index(), 0);

    // What the user typed stays while other tasks change.
    QVERIFY(window().add_task(pose_task(plugins_, "other", "RightArm", 1.0, 3.0)));
    window().select_task(raise);
    TaskSpec typing = doc().tasks()[size_t(raise)];
    typing.start = 5.5;
    editor.set_spec(typing);
    window().undo_stack().undo();  // the other task goes
    QCOMPARE(editor.task_index(), raise);
    TaskSpec kept;
    QVERIFY(editor.read(kept, nullptr));
    QCOMPARE(kept.start, 5.5);

    // Undoing the addition of the task shown leaves the editor on a new task.
    window().select_task(-1);
    editor.set_spec(pose_task(plugins_, "added", "RightArm", 1.0, 3.0));
    window().action("add_task")->trigger();
    QCOMPARE(editor.task_index(), int(doc().tasks().size()) - 1);
    window().action("undo")->trigger();
    QCOMPARE(editor.task_index(), -1);
    QCOMPARE(doc().index_of("added"), -1);
  }

  void a_task_the_host_refuses_changes_nothing() {
    window().select_task(-1);
    window().editor()->set_spec(pose_task(plugins_, "bad", "NoSuchBone", 1.0, 5.0));
    window().action("add_task")->trigger();
    QCOMPARE(errors_.size(), 1);
    // The session's message names the field.
    QVERIFY2(errors_.front().startsWith("bones[0]"), qPrintable(errors_.front()));
    QVERIFY2(errors_.front().contains("NoSuchBone"), qPrintable(errors_.front()));
    QCOMPARE(doc().tasks().size(), size_t{8});
    QCOMPARE(window().undo_stack().count(), 0);
    // Same id as another task: refused too.
    QVERIFY(!window().add_task(pose_task(plugins_, "bow", "Head", 1.0, 5.0)));
    QCOMPARE(errors_.size(), 2);
    QVERIFY(errors_.back().startsWith("id:"));
  }

  void dragging_a_bar_end_moves_the_task_end() {
    window().resize(1400, 900);
    window().show();
    QVERIFY(QTest::qWaitForWindowExposed(&window()));
    TimelineWidget& timeline = *window().timeline();
    timeline.set_view(0.0, 32.0);
    const size_t task = size_t(doc().index_of("raise-left-arm"));  // 4-14 s
    const QRectF bar = timeline.bar_of(task)->rect;
    const QPoint from(static_cast<int>(std::lround(bar.right())),
                      static_cast<int>(bar.center().y()));
    const QPoint to(static_cast<int>(std::lround(timeline.time_to_x(20.0))), from.y());
    QTest::mousePress(&timeline, Qt::LeftButton, {}, from);
    QTest::mouseMove(&timeline, to);
    QTest::mouseRelease(&timeline, Qt::LeftButton, {}, to);
    // Within a pixel of 20 s.
    const double pixel = 32.0 / (timeline.width() - TimelineWidget::kLabelWidth - 8);
    QVERIFY2(std::abs(doc().tasks()[task].end - 20.0) <= pixel,
             qPrintable(QString::number(doc().tasks()[task].end)));
    QCOMPARE(doc().tasks()[task].start, 4.0);
    QCOMPARE(window().selected_task(), int(task));
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks()[task].end, 14.0);
    // A click on the axis scrubs.
    QTest::mouseClick(&timeline, Qt::LeftButton, {},
                      QPoint(static_cast<int>(std::lround(timeline.time_to_x(7.0))), 5));
    QVERIFY(std::abs(doc().time() - 7.0) <= pixel + 1.0 / 30.0);
  }

  void a_selected_bone_filters_the_timeline_and_shows_its_winners() {
    const Skeleton& skeleton = *doc().scene().characters[0].skeleton;
    const int forearm = static_cast<int>(*skeleton.find_bone("RightForeArm"));
    window().scene_tree()->select_bone(0, forearm);
    TimelineWidget& timeline = *window().timeline();
    QCOMPARE(timeline.filter_bone(), forearm);
    // The three Figure 5 tasks, and nothing else, drive the right forearm.
    QCOMPARE(timeline.bars().size(), size_t{3});
    std::set<std::string> ids;
    for (const TimelineWidget::Bar& bar : timeline.bars())
      ids.insert(doc().tasks()[bar.task].id);
    QCOMPARE(ids, (std::set<std::string>{"bend-elbow-40", "bend-elbow-80", "twist-forearm"}));
    doc().seek(25.0);
    // Who won it: the host's idle until 2 s (it drives every bone under the list's tasks),
    // bend-elbow-40 from 2 s, bend-elbow-80 from 10 s, then 2 and 3 blended from 20 s.
    const BoneTimeline* bone = nullptr;
    for (const BoneTimeline* b : doc().timeline().driven_bones())
      if (b->bone == "RightForeArm") bone = b;
    QVERIFY(bone != nullptr);
    QVERIFY(bone->winners.size() >= 3);
    QCOMPARE(bone->winners[0].tasks, (std::vector<std::string>{"idle"}));
    QCOMPARE(bone->winners[0].from, 0.0);
    QCOMPARE(bone->winners[1].tasks, (std::vector<std::string>{"bend-elbow-40"}));
    const double frame = 1.0 / doc().fps();
    QVERIFY(bone->winners[1].from >= 2.0 && bone->winners[1].from <= 2.0 + frame + 1e-9);
    QCOMPARE(bone->winners[2].tasks, (std::vector<std::string>{"bend-elbow-80"}));
    QVERIFY(bone->winners[2].from >= 10.0 && bone->winners[2].from <= 10.0 + frame + 1e-9);
    std::vector<uint32_t> now;
    doc().session().scheduler(0).bone_winners(static_cast<uint32_t>(forearm), now);
    QCOMPARE(now.size(), size_t{2});
    window().scene_tree()->clearSelection();
    QCOMPARE(timeline.filter_bone(), -1);
    QCOMPARE(timeline.bars().size(), size_t{8});
  }

  void save_then_open_gives_the_same_task_file() {
    const std::filesystem::path file = dir_.filePath("demo.json").toStdString();
    const std::string before = doc().task_file_text();
    QVERIFY(window().save_task_file(file));
    QCOMPARE(read_file(file), before);
    window().open_task_file(file);
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join("\n")));
    QCOMPARE(doc().task_file_text(), before);
    // And `live run --tasks` reads it as the embedded demo it came from.
    auto saved = load_task_file(file, plugins_);
    QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().message.c_str());
    auto demo = demo_tasks(doc().scene(), plugins_);
    QCOMPARE(saved.value().tasks.size(), demo.value().tasks.size());
    QCOMPARE(format_task_file(saved.value(), plugins_), format_task_file(demo.value(), plugins_));
    QVERIFY(saved.value().blend_mode == BlendMode::euler);
    const TaskSpec& wave = saved.value().tasks[size_t(doc().index_of("wave"))];
    QCOMPARE(wave.params.find("keys")->numbers.size(), size_t{24});  // 6 keys of [u, x, y, z]
    QCOMPARE(wave.fade_in, 1.0);
    QCOMPARE(saved.value().tasks[size_t(doc().index_of("look-around"))].kill_at, 26.0);
    QVERIFY(std::isinf(saved.value().tasks[size_t(doc().index_of("lean"))].end));
  }

  void records_are_saved_and_replayed_into_the_library() {
    TaskFile::Record record;
    record.spec.clip = "wave_take";
    record.spec.bones = {"left_arm"};
    record.spec.start = 4.0;
    record.spec.end = 6.0;
    QVERIFY(window().add_record(record));
    doc().seek(7.0);
    const ClipLibrary& library = doc().session().scene().characters[0].character->library;
    const Clip* clip = library.find("wave_take");
    QVERIFY(clip != nullptr);
    // Two seconds at 30 fps: frames 4.0 ... 6.0, so keys from 0 to 2 s.
    QCOMPARE(clip->end_time(), 2.0f);
    // The recording is in the saved file, and only the session's library got the clip.
    QVERIFY(doc().task_file_text().find("\"wave_take\"") != std::string::npos);
    QVERIFY(doc().scene().characters[0].character->library.find("wave_take") == nullptr);
    // A bad bone is refused.
    record.spec.clip = "other";
    record.spec.bones = {"Tail"};
    QVERIFY(!window().add_record(record));
    QVERIFY(errors_.back().startsWith("bones[0]"));
  }

  // A record entry's `save` is written by the GUI itself: when the run passes the recording's
  // end, again when an edit changes what it holds, on saving the task file, and after reopening.
  void a_recordings_file_is_written_saved_and_written_again_after_reopening() {
    const std::filesystem::path clip_file = dir_.filePath("myrec.glb").toStdString();
    const std::filesystem::path task_file = dir_.filePath("with_record.json").toStdString();
    std::filesystem::remove(clip_file);
    QStringList written;
    QObject listener;  // the connection ends with this test
    connect(&doc(), &Document::recording_saved, &listener,
            [&](const QString& file, const QString& error) {
              QVERIFY2(error.isEmpty(), qPrintable(error));
              written << file;
            });
    TaskFile::Record record;
    record.spec.clip = "myrec";
    record.spec.bones = {"left_arm"};
    record.spec.start = 4.0;
    record.spec.end = 6.0;
    record.save = clip_file.string();
    QVERIFY(window().add_record(record));
    QVERIFY(!std::filesystem::exists(clip_file));  // the run is at 0 s
    doc().seek(5.0);
    QVERIFY(!std::filesystem::exists(clip_file));  // not over yet
    doc().seek(7.0);
    QVERIFY(std::filesystem::exists(clip_file));
    QCOMPARE(written, QStringList{QString::fromStdString(clip_file.string())});
    auto clips = io::load_clips(clip_file);
    QVERIFY2(clips.ok(), clips.ok() ? "" : clips.error().message.c_str());
    QCOMPARE(clips.value().size(), size_t{1});
    QCOMPARE(clips.value()[0].end_time(), 2.0f);
    const std::string first = read_file(clip_file);

    // An edit elsewhere (the right arm) leaves the file alone; one of the recorded arm
    // (raise-left-arm turned further) writes it again, with other contents.
    QVERIFY(window().add_task(pose_task(plugins_, "right", "RightArm", 1.0, 3.0)));
    QCOMPARE(written.size(), 1);
    TaskSpec raise = doc().tasks()[size_t(doc().index_of("raise-left-arm"))];
    raise.params.find("euler_deg")->numbers = {0.0, 0.0, 45.0};
    QVERIFY(window().apply_task(doc().index_of("raise-left-arm"), raise));
    QCOMPARE(written.size(), 2);
    QVERIFY(read_file(clip_file) != first);
    const std::string second = read_file(clip_file);

    // Saving the task file writes the recording's file too, even with the run before its end.
    std::filesystem::remove(clip_file);
    doc().seek(0.0);
    QVERIFY(window().save_task_file(task_file));
    QCOMPARE(read_file(clip_file), second);
    auto saved = load_task_file(task_file, plugins_);
    QVERIFY2(saved.ok(), saved.ok() ? "" : saved.error().message.c_str());
    QCOMPARE(saved.value().records.size(), size_t{1});
    QCOMPARE(saved.value().records[0].save, clip_file.string());

    // Reopened, the record is there and its file is written again once the run passes 6 s.
    std::filesystem::remove(clip_file);
    QVERIFY(window().open_task_file(task_file));
    QCOMPARE(doc().task_file().records.size(), size_t{1});
    doc().seek(6.5);
    QCOMPARE(read_file(clip_file), second);
    QVERIFY(errors_.isEmpty());
  }

  void bad_files_show_the_hosts_message_and_keep_the_work() {
    const std::filesystem::path broken = dir_.filePath("broken.json").toStdString();
    write_file(broken, "{ \"tasks\": [ { \"mcm\": \"pose\", ");
    QVERIFY(!window().open_task_file(broken));
    QCOMPARE(errors_.size(), 1);
    QVERIFY2(errors_.back().contains("broken.json"), qPrintable(errors_.back()));
    const std::filesystem::path wrong = dir_.filePath("wrong.json").toStdString();
    write_file(wrong, R"({ "tasks": [ { "mcm": "nope", "bones": ["Head"] } ] })");
    QVERIFY(!window().open_task_file(wrong));
    QVERIFY2(errors_.back().contains("tasks[0].mcm"), qPrintable(errors_.back()));
    QVERIFY(!window().open_task_file(dir_.filePath("missing.json").toStdString()));
    QCOMPARE(errors_.size(), 3);
    QCOMPARE(doc().tasks().size(), size_t{8});  // the demo is still there
    const std::filesystem::path scene = dir_.filePath("scene.json").toStdString();
    write_file(scene, R"({ "characters": [] })");
    QVERIFY(!window().open_scene(scene));
    QVERIFY2(errors_.back().contains("characters"), qPrintable(errors_.back()));
    QCOMPARE(doc().scene().characters.size(), size_t{1});
    // Saving where no file can be written says so and keeps the work unsaved.
    window().remove_task(0);
    // Under a file (broken.json), no folder can be made, even by root.
    const std::filesystem::path under_a_file = broken / "tasks.json";
    QVERIFY(!window().save_task_file(under_a_file));
    QVERIFY(errors_.back().contains(QString::fromStdString(under_a_file.string())));
    QVERIFY(doc().modified());
  }

  void unsaved_work_is_never_dropped_without_asking() {
    window().show();
    window().remove_task(0);
    QVERIFY(doc().modified());
    QStringList asked;
    window().unsaved_handler = [&](const QString& question) {
      asked << question;
      return QMessageBox::Cancel;
    };
    window().action("new")->trigger();
    QCOMPARE(asked.size(), 1);
    QCOMPARE(doc().tasks().size(), size_t{7});
    QVERIFY(!window().close());
    QCOMPARE(asked.size(), 2);
    // Save: the file is asked for, written, and then the new document comes.
    const QString file = dir_.filePath("kept.json");
    window().unsaved_handler = [](const QString&) { return QMessageBox::Save; };
    window().file_handler = [&](const QString&, const QString&, bool save) {
      return save ? file : QString();
    };
    window().action("new")->trigger();
    QCOMPARE(doc().tasks().size(), size_t{0});
    auto kept = load_task_file(file.toStdString(), plugins_);
    QVERIFY(kept.ok());
    QCOMPARE(kept.value().tasks.size(), size_t{7});
  }

  void the_wheel_zooms_around_the_pointer_and_shift_pans() {
    window().resize(1400, 900);
    window().show();
    TimelineWidget& timeline = *window().timeline();
    timeline.set_view(0.0, 32.0);
    const QPointF at(timeline.time_to_x(8.0), 40.0);
    QWheelEvent zoom(at, timeline.mapToGlobal(at), {}, QPoint(0, 120), Qt::NoButton, Qt::NoModifier,
                     Qt::NoScrollPhase, false);
    QApplication::sendEvent(&timeline, &zoom);
    // One notch zooms by 0.8 around 8 s: [8 - 8 * 0.8, 8 + 24 * 0.8] = [1.6, 27.2].
    QVERIFY(std::abs(timeline.view_from() - 1.6) < 1e-9);
    QVERIFY(std::abs(timeline.view_to() - 27.2) < 1e-9);
    QWheelEvent pan(at, timeline.mapToGlobal(at), {}, QPoint(0, -120), Qt::NoButton,
                    Qt::ShiftModifier, Qt::NoScrollPhase, false);
    QApplication::sendEvent(&timeline, &pan);
    // Shift pans by a tenth of the span (25.6 s) per notch.
    QVERIFY(std::abs(timeline.view_from() - 4.16) < 1e-9);
    QVERIFY(std::abs(timeline.view_to() - 29.76) < 1e-9);
  }

  // Names typed without an extension get the one of what is written, so that File > Open's
  // *.json filter shows a saved task file and a viewer recognises an export.
  void save_and_export_add_their_extensions() {
    QString answer;
    window().file_handler = [&](const QString&, const QString&, bool save) {
      return save ? answer : QString();
    };
    const QDir dir(dir_.path());
    answer = dir.filePath("my-tasks");
    window().action("save_tasks_as")->trigger();
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join("\n")));
    QVERIFY(QFileInfo::exists(dir.filePath("my-tasks.json")));
    QVERIFY(!QFileInfo::exists(dir.filePath("my-tasks")));
    QVERIFY(dir.entryList({"*.json"}).contains("my-tasks.json"));
    QCOMPARE(QString::fromStdString(doc().task_file_path().filename().string()),
             QString("my-tasks.json"));
    // A name with its extension keeps it, once.
    answer = dir.filePath("named.json");
    window().action("save_tasks_as")->trigger();
    QVERIFY(QFileInfo::exists(dir.filePath("named.json")));
    QVERIFY(!QFileInfo::exists(dir.filePath("named.json.json")));

    answer = dir.filePath("run");
    window().action("export_glb")->trigger();
    QVERIFY2(errors_.isEmpty(), qPrintable(errors_.join("\n")));
    QVERIFY(QFileInfo::exists(dir.filePath("run.glb")));
    QVERIFY(!QFileInfo::exists(dir.filePath("run")));
    QCOMPARE(read_file(dir.filePath("run.glb").toStdString()).substr(0, 4), std::string("glTF"));
    // Another extension would name another format: refused, nothing written.
    answer = dir.filePath("run.gltf");
    window().action("export_glb")->trigger();
    QCOMPARE(errors_.size(), 1);
    QVERIFY2(errors_.back().contains("expected a .glb file name"), qPrintable(errors_.back()));
    QVERIFY(!QFileInfo::exists(dir.filePath("run.gltf")));

    // A recording's bare file name becomes a .glb; a name of another format is refused.
    TaskFile::Record record;
    record.spec.clip = "take";
    record.spec.start = 1.0;
    record.spec.end = 2.0;
    record.save = dir.filePath("take").toStdString();
    QVERIFY(window().add_record(record));
    QCOMPARE(doc().task_file().records.back().save, dir.filePath("take.glb").toStdString());
    record.spec.clip = "take2";
    record.save = dir.filePath("take2.txt").toStdString();
    QVERIFY(!window().add_record(record));
    QVERIFY2(errors_.back().startsWith("save: expected a .glb or .bvh"),
             qPrintable(errors_.back()));
  }

  void exports_the_run_as_binary_gltf() {
    const std::filesystem::path file = dir_.filePath("run.glb").toStdString();
    QVERIFY2(window().export_glb(file), qPrintable(window().last_error()));
    const std::string bytes = read_file(file);
    QVERIFY(bytes.size() > 1000);
    QCOMPARE(bytes.substr(0, 4), std::string("glTF"));  // the binary glTF magic
    // It reads back as a character with the run as a clip of the demo's length (32 s).
    auto clips = io::load_clips(file);
    QVERIFY2(clips.ok(), clips.ok() ? "" : clips.error().message.c_str());
    QCOMPARE(clips.value().size(), size_t{1});
    QVERIFY(std::abs(clips.value()[0].end_time() - 32.0f) < 1e-3f);
    // Under a file, no folder can be made, even by root.
    const std::filesystem::path under_a_file = file / "run.glb";
    QVERIFY(!window().export_glb(under_a_file));
    QVERIFY(errors_.back().contains(QString::fromStdString(under_a_file.string())));
  }

  // A kill sent by an order's script, and one by the user's Kill action, are part of the edit:
  // an unrelated edit rebuilds the session, and both tasks are still killed at the same frame.
  void kills_from_orders_and_the_user_replay_after_a_rebuild() {
    const std::filesystem::path script = dir_.filePath("kills.live").toStdString();
    write_file(script,
               "order \"stop leaning\"\n"
               "  task hold: pose  bones head  start 0  end open  fade_out 0.2\n"
               "  kill lean at 0.5\n"
               "  kill hold at 1\n"
               "end\n");
    doc().set_order_scripts({script});
    doc().seek(4.0);
    const size_t lean = size_t(doc().index_of("lean"));
    QVERIFY(std::isinf(doc().tasks()[lean].kill_at));
    QCOMPARE(doc().task_state(lean), LIVE_TASK_RUN);
    QVERIFY2(window().send_order("livescript", "stop leaning"),
             errors_.isEmpty() ? "" : qPrintable(errors_.front()));
    // The order's kill of a task of the list is now that task's kill_at (4 s + 0.5 s, to within
    // a frame), and the kill of its own task is in the new task's.
    const double frame = 1.0 / doc().fps();
    QVERIFY2(std::abs(doc().tasks()[lean].kill_at - 4.5) <= frame + 1e-9,
             qPrintable(QString::number(doc().tasks()[lean].kill_at)));
    const int hold = doc().index_of("hold");
    QVERIFY(hold >= 0);
    QVERIFY2(std::abs(doc().tasks()[size_t(hold)].kill_at - 5.0) <= frame + 1e-9,
             qPrintable(QString::number(doc().tasks()[size_t(hold)].kill_at)));

    // The user's kill of another running task.
    doc().seek(6.0);
    const size_t look = size_t(doc().index_of("look-around"));
    QCOMPARE(doc().task_state(look), LIVE_TASK_RUN);
    QVERIFY(window().kill_task(int(look)));

    // When each task reached KILL, from the timeline the host recorded.
    auto kill_times = [&] {
      doc().seek(12.0);
      std::vector<double> times;
      for (const char* id : {"lean", "hold", "look-around"}) {
        const int row = doc().timeline_row(size_t(doc().index_of(id)));
        double at = -1.0;
        if (row >= 0) {
          for (const auto& span : doc().timeline().tasks()[size_t(row)].states)
            if (span.state == LIVE_TASK_KILL && at < 0.0) at = span.from;
        }
        times.push_back(at);
      }
      return times;
    };
    const std::vector<double> before = kill_times();
    for (double at : before)
      QVERIFY2(at > 0.0 && at < 12.0, qPrintable(QString::number(at)));
    QVERIFY(before[0] < 6.0);  // lean: killed at 4.5 s, ended after its fade-out
    QVERIFY(before[1] < 6.0);  // hold: killed at 5 s

    // An unrelated edit: a new task on another bone. The session is rebuilt and replayed.
    const size_t tasks = doc().tasks().size();
    window().undo_stack().push(new AddTasksCommand(
        doc(), {pose_task(plugins_, "unrelated", "LeftHand", 1.0, 3.0)}, "Add"));
    QCOMPARE(doc().tasks().size(), tasks + 1);
    QCOMPARE(kill_times(), before);

    // Undoing the order takes its kill back: lean goes on (in STANDBY under the bow at 12 s).
    window().undo_stack().undo();  // the unrelated task
    window().undo_stack().undo();  // the user's kill
    window().undo_stack().undo();  // the order
    QVERIFY(std::isinf(doc().tasks()[size_t(doc().index_of("lean"))].kill_at));
    QCOMPARE(doc().index_of("hold"), -1);
    doc().seek(12.0);
    QCOMPARE(doc().task_state(size_t(doc().index_of("lean"))), LIVE_TASK_STANDBY);
  }

  // A kill the script sends for later than the copy of the run goes (its own task is open, so
  // the copy stops at once) is kept too, at its exact time: the host reports it.
  void a_kill_long_after_the_order_is_kept_at_its_time() {
    const std::filesystem::path script = dir_.filePath("late_kill.live").toStdString();
    write_file(script,
               "order \"stop leaning later\"\n"
               "  task steady: pose  bones head  start 0  end open\n"
               "  kill lean at 20\n"
               "end\n");
    doc().set_order_scripts({script});
    doc().seek(2.0);
    const size_t lean = size_t(doc().index_of("lean"));
    QVERIFY(std::isinf(doc().tasks()[lean].kill_at));
    QVERIFY2(window().send_order("livescript", "stop leaning later"),
             errors_.isEmpty() ? "" : qPrintable(errors_.front()));
    // The order starts on the next frame after 2 s.
    const double frame = 1.0 / doc().fps();
    QVERIFY2(std::abs(doc().tasks()[lean].kill_at - (22.0 + frame)) <= 1e-9,
             qPrintable(QString::number(doc().tasks()[lean].kill_at, 'g', 12)));
    window().undo_stack().undo();
    QVERIFY(std::isinf(doc().tasks()[lean].kill_at));
    QCOMPARE(doc().index_of("steady"), -1);
    doc().set_order_scripts({});
  }

  void an_order_adds_its_tasks_in_one_undo_step() {
    const std::vector<std::string> units = doc().decision_units();
    QVERIFY2(std::find(units.begin(), units.end(), "livescript") != units.end(),
             "the livescript decision unit was not loaded");
    const size_t before = doc().tasks().size();
    QVERIFY2(window().send_order("livescript", "walk to the red box"),
             qPrintable(window().last_error()));
    QVERIFY(doc().tasks().size() > before);
    for (size_t i = before; i < doc().tasks().size(); ++i) {
      QVERIFY2(doc().task_ref(i).has_value(), doc().task_refusal(i).c_str());
      QVERIFY(doc().tasks()[i].start >= 0.0);
    }
    QVERIFY(
        window().order_box()->result().contains(QString::fromStdString(doc().tasks()[before].id)));
    window().action("undo")->trigger();
    QCOMPARE(doc().tasks().size(), before);
    // An order no script understands comes back as the unit's message.
    QVERIFY(!window().send_order("livescript", "juggle three flaming torches"));
    QVERIFY(!window().last_error().isEmpty());
    QCOMPARE(doc().tasks().size(), before);
  }
};

QTEST_MAIN(TestDocument)
#include "test_document.moc"
