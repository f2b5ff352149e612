// The parameter editors built from plugin declarations, and the task list model (offscreen).
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QLineEdit>
#include <QSpinBox>
#include <QtTest>

#include <live/cpp/params.hpp>

#include "document.hpp"
#include "param_editor.hpp"
#include "task_list_model.hpp"

using namespace live;
using namespace live::studio;

namespace {

constexpr const char* kModes[] = {"slow", "fast"};
constexpr double kOffset[] = {0.5, -1.0, 2.0};
// One parameter of every declared type, and the hints a front end honours.
const live_param_info kParams[] = {
    sdk::param::boolean("loop", "Loop", "Repeat.", true),
    sdk::param::integer("count", "Count", "How many.", 1, 9, 3),
    sdk::param::number("speed", "Speed", "How fast.", 0.25, 4.0, 1.5, "x"),
    sdk::param::choice("mode", "Mode", "Which.", kModes, 2, "fast"),
    sdk::param::text("clip", "Clip", "A clip.", "walk", LIVE_PARAM_HINT_CLIP),
    sdk::param::text("target", "Target", "An object.", "red box", LIVE_PARAM_HINT_OBJECT),
    sdk::param::text("note", "Note", "Free text.", "hello"),
    sdk::param::numbers("offset", "Offset", "A vector.", 3, 1, 1, -5, 5, kOffset, 3, "m"),
    sdk::param::numbers("path", "Path", "Points.", 3, 0, 8, -10, 10, nullptr, 0, "m"),
    sdk::param::texts("tags", "Tags", "Labels.", 0, 4),
};
live_mcm_descriptor descriptor() {
  live_mcm_descriptor d{};
  d.id = "test";
  d.name = "Test";
  d.param_count = sizeof(kParams) / sizeof(kParams[0]);
  d.params = kParams;
  return d;
}

}  // namespace

class TestWidgets : public QObject {
  Q_OBJECT

 private slots:
  void builds_one_fitting_widget_per_declared_parameter() {
    const live_mcm_descriptor d = descriptor();
    ParamEditor editor;
    editor.set_descriptor(&d, param_context(default_scene(), 0));
    QCOMPARE(editor.fields().size(), size_t{10});
    QVERIFY(qobject_cast<QCheckBox*>(editor.field("loop")->editor()));
    auto* count = qobject_cast<QSpinBox*>(editor.field("count")->editor());
    QVERIFY(count);
    QCOMPARE(count->minimum(), 1);
    QCOMPARE(count->maximum(), 9);
    QCOMPARE(count->value(), 3);
    auto* speed = qobject_cast<QDoubleSpinBox*>(editor.field("speed")->editor());
    QVERIFY(speed);
    QCOMPARE(speed->minimum(), 0.25);
    QCOMPARE(speed->maximum(), 4.0);
    QCOMPARE(speed->value(), 1.5);
    QCOMPARE(speed->suffix(), QString(" x"));
    auto* mode = qobject_cast<QComboBox*>(editor.field("mode")->editor());
    QVERIFY(mode);
    QCOMPARE(mode->count(), 2);
    QCOMPARE(mode->currentText(), QString("fast"));
    // The clip hint lists the humanoid's library (walk, sit, reach), the object hint the
    // default scene's objects (stand, red box, chair).
    auto* clip = qobject_cast<QComboBox*>(editor.field("clip")->editor());
    QVERIFY(clip);
    QVERIFY(clip->findText("walk") >= 0);
    QVERIFY(clip->findText("sit") >= 0);
    QVERIFY(clip->findText("reach") >= 0);
    QCOMPARE(clip->currentText(), QString("walk"));
    auto* target = qobject_cast<QComboBox*>(editor.field("target")->editor());
    QVERIFY(target);
    QCOMPARE(target->count(), 3);
    QCOMPARE(target->itemText(1), QString("red box"));
    QVERIFY(qobject_cast<QLineEdit*>(editor.field("note")->editor()));
    // A single 3-vector is three spin boxes; a list of points is text.
    QCOMPARE(editor.field("offset")->findChildren<QDoubleSpinBox*>().size(), 3);
    QVERIFY(qobject_cast<QLineEdit*>(editor.field("path")->editor()));
    QVERIFY(qobject_cast<QLineEdit*>(editor.field("tags")->editor()));
  }

  void reads_back_the_values_it_was_given() {
    const live_mcm_descriptor d = descriptor();
    ParamEditor editor;
    editor.set_descriptor(&d, param_context(default_scene(), 0));
    ParamSet values = ParamSet::defaults(d);
    values.find("loop")->number = 0.0;
    values.find("count")->number = 7;
    values.find("speed")->number = 2.75;
    values.find("mode")->text = "slow";
    values.find("clip")->text = "sit";
    values.find("target")->text = "chair";
    values.find("note")->text = "a note";
    values.find("offset")->numbers = {1.0, 2.0, -3.0};
    values.find("path")->numbers = {0, 1, 2, 3, 4, 5};
    values.find("tags")->texts = {"a", "b"};
    editor.set_values(values);
    ParamSet read;
    QString error;
    QVERIFY2(editor.read(read, &error), qPrintable(error));
    QCOMPARE(read.values().size(), values.values().size());
    for (size_t i = 0; i < values.values().size(); ++i) {
      const ParamSet::Value& a = values.values()[i];
      const ParamSet::Value& b = read.values()[i];
      QCOMPARE(b.id, a.id);
      QCOMPARE(b.number, a.number);
      QCOMPARE(b.text, a.text);
      QCOMPARE(b.numbers, a.numbers);
      QCOMPARE(b.texts, a.texts);
    }
    // The list of points is shown nested, three numbers per element.
    auto* path = qobject_cast<QLineEdit*>(editor.field("path")->editor());
    QCOMPARE(path->text(), QString("[[0, 1, 2], [3, 4, 5]]"));
  }

  void a_list_that_does_not_parse_names_the_parameter() {
    const live_mcm_descriptor d = descriptor();
    ParamEditor editor;
    editor.set_descriptor(&d, param_context(default_scene(), 0));
    auto* path = qobject_cast<QLineEdit*>(editor.field("path")->editor());
    path->setText("[1, two, 3]");
    ParamSet read;
    QString error;
    QVERIFY(!editor.read(read, &error));
    QVERIFY2(error.startsWith("params.path:"), qPrintable(error));
    QVERIFY2(error.contains("two"), qPrintable(error));
  }

  void number_lists_parse_flat_and_nested() {
    std::vector<double> numbers;
    QVERIFY(parse_number_list("[[0, 1], [2.5, -3]]", numbers));
    QCOMPARE(numbers, (std::vector<double>{0, 1, 2.5, -3}));
    QVERIFY(parse_number_list("1 2, 3", numbers));
    QCOMPARE(numbers, (std::vector<double>{1, 2, 3}));
    QVERIFY(!parse_number_list("[1, nan]", numbers));
    QCOMPARE(format_number_list({0, 1, 2.5, -3}, 2), QString("[[0, 1], [2.5, -3]]"));
  }

  void the_task_list_shows_the_documents_tasks_and_their_states() {
    PluginRegistry plugins;
    load_plugins(plugins, {LIVE_PLUGIN_DIR});
    Document document(plugins);
    auto demo = demo_tasks(document.scene(), plugins);
    QVERIFY2(demo.ok(), demo.ok() ? "" : demo.error().message.c_str());
    document.set_task_file(demo.value());
    TaskListModel model(document);
    // The embedded demo has 8 tasks (assets/demo/tasks.json).
    QCOMPARE(model.rowCount(), 8);
    QCOMPARE(model.data(model.index(0, TaskListModel::kId)).toString(), QString("bend-elbow-40"));
    QCOMPARE(model.data(model.index(0, TaskListModel::kPriority)).toString(), QString("low"));
    QCOMPARE(model.data(model.index(6, TaskListModel::kEnd)).toString(), QString("open"));
    QCOMPARE(model.data(model.index(0, TaskListModel::kState)).toString(), QString("WAIT"));
    // bend-elbow-40 runs from 2 s to 30 s alone on its bone until 10 s.
    document.seek(5.0);
    QCOMPARE(model.data(model.index(0, TaskListModel::kState)).toString(), QString("RUN"));

    // Times as people read them, to the millisecond; the seconds themselves in Qt::UserRole.
    QCOMPARE(model.data(model.index(0, TaskListModel::kStart)).toString(), QString("2 s"));
    TaskSpec odd = document.tasks()[0];
    odd.start = 0.533333;
    odd.end = 1.87836;
    document.replace_task(0, odd);
    QCOMPARE(model.data(model.index(0, TaskListModel::kStart)).toString(), QString("0.533 s"));
    QCOMPARE(model.data(model.index(0, TaskListModel::kEnd)).toString(), QString("1.878 s"));
    QCOMPARE(model.data(model.index(0, TaskListModel::kEnd), Qt::UserRole).toDouble(), 1.87836);
    QCOMPARE(format_seconds(10.0), QString("10 s"));
    QCOMPARE(format_seconds(0.1), QString("0.1 s"));
    QCOMPARE(format_seconds(-0.0001), QString("0 s"));
  }
};

QTEST_MAIN(TestWidgets)
#include "test_widgets.moc"
