#include "main_window.hpp"

#include <QAction>
#include <QApplication>
#include <QCloseEvent>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMenuBar>
#include <QPainter>
#include <QSettings>
#include <QStatusBar>
#include <QTableView>
#include <QTextBrowser>
#include <QTimer>

#include <cmath>

#include "commands.hpp"
#include "help.hpp"
#include "order_box.hpp"
#include "plugins_panel.hpp"
#include "scene_tree.hpp"
#include "task_editor.hpp"
#include "task_file_writer.hpp"
#include "task_list_model.hpp"
#include "timeline_widget.hpp"
#include "transport.hpp"
#include "view3d.hpp"

namespace live::studio {

namespace fs = std::filesystem;

namespace {

constexpr int kMaxRecent = 8;
// saveState's version: a layout saved by an older window of other docks is not restored.
constexpr int kLayoutVersion = 1;
constexpr int kStatusMilliseconds = 6000;
constexpr const char* kTaskFilter = "Task files (*.json);;All files (*)";

// What a save dialog gives, with `suffix` added when the name has none ("my-tasks" becomes
// "my-tasks.json"), as QFileDialog::setDefaultSuffix does, so that File > Open's filter shows it.
QString with_default_suffix(const QString& name, const QString& suffix) {
  if (name.isEmpty() || suffix.isEmpty() || !QFileInfo(name).suffix().isEmpty()) return name;
  return name + "." + suffix;
}

QString path_text(const fs::path& path) {
  return QString::fromStdString(path.string());
}

fs::path to_path(const QString& text) {
  return fs::path(text.toStdString());
}

}  // namespace

MainWindow::MainWindow(const PluginRegistry& plugins, StudioOptions options, QWidget* parent)
    : QMainWindow(parent), options_(options), document_(std::make_unique<Document>(plugins)) {
  setObjectName("live_studio");
  player_ = new Player(*document_, this);
  // The demo, so the window shows something moving at once.
  if (auto demo = demo_tasks(document_->scene(), plugins)) {
    document_->set_task_file(std::move(demo.value()));
  }
  if (options_.gl_view) {
    view_ = new View3D(*document_);
    // The container owns the window from here on.
    view_container_ = QWidget::createWindowContainer(view_, this);
    view_container_->setObjectName("view3d");
    view_container_->setFocusPolicy(Qt::ClickFocus);
    view_container_->setMinimumSize(320, 240);
    setCentralWidget(view_container_);
  } else {
    auto* placeholder = new QLabel("(3D view off: no OpenGL)", this);
    placeholder->setAlignment(Qt::AlignCenter);
    setCentralWidget(placeholder);
  }
  if (options_.remember) {
    settings_ = options_.settings_file.isEmpty()
                    ? std::make_unique<QSettings>("LIVE", "live-studio")
                    : std::make_unique<QSettings>(options_.settings_file, QSettings::IniFormat);
  }
  transport_ = new TransportBar(*document_, *player_, this);
  addToolBar(Qt::TopToolBarArea, transport_);
  build_docks();
  build_actions();
  connect(&undo_, &QUndoStack::cleanChanged, this,
          [this](bool clean) { document_->set_modified(!clean); });
  connect(document_.get(), &Document::modified_changed, this, &MainWindow::refresh_title);
  connect(document_.get(), &Document::tasks_changed, this, [this] {
    if (selected_ >= static_cast<int>(document_->tasks().size())) select_task(-1);
    // The run goes on without the idle the host could not keep: say why, without a dialog.
    if (!document_->idle_refusal().empty())
      statusBar()->showMessage(QString::fromStdString(document_->idle_refusal()), 10000);
  });
  connect(document_.get(), &Document::recording_saved, this,
          [this](const QString& file, const QString& error) {
            if (!error.isEmpty()) return show_error(error);
            show_status("Recording written to " + file);
          });
  refresh_title();
  statusBar()->showMessage(QString("%1 plugins loaded, %2 skipped")
                               .arg(plugins.loaded().size())
                               .arg(plugins.skipped().size()));
  resize(1500, 950);
  default_layout_ = saveState(kLayoutVersion);
  restore_layout();
}

void MainWindow::save_layout() {
  if (!settings_) return;
  settings_->setValue("window/geometry", saveGeometry());
  settings_->setValue("window/state", saveState(kLayoutVersion));
  settings_->sync();
}

void MainWindow::restore_layout() {
  if (!settings_) return;
  const QByteArray geometry = settings_->value("window/geometry").toByteArray();
  if (!geometry.isEmpty()) restoreGeometry(geometry);
  const QByteArray state = settings_->value("window/state").toByteArray();
  if (!state.isEmpty()) restoreState(state, kLayoutVersion);
}

void MainWindow::showEvent(QShowEvent* event) {
  QMainWindow::showEvent(event);
  if (shown_once_) return;
  shown_once_ = true;
  // The first run explains itself: the Getting started page, once per user. A window that
  // remembers nothing (tests, benchmarks) shows it only when asked.
  if (!settings_) return;
  if (!settings_->value("help/getting_started_seen", false).toBool()) {
    show_getting_started();
    // A tabbed dock is raised through its tab bar, which the window makes when it lays its
    // docks out: raised before that, the page stayed behind the editor's tab.
    QTimer::singleShot(0, this, &MainWindow::show_getting_started);
  }
  settings_->setValue("help/getting_started_seen", true);
}

void MainWindow::show_getting_started() {
  help_dock_->show();
  // raise() does nothing to a widget already last among its siblings, and a dock brings its
  // tab forward only when raised: lowered first, so that F1 works while the page is behind
  // another tab.
  help_dock_->lower();
  help_dock_->raise();
}

void MainWindow::show_about() {
  auto* box = new QMessageBox(QMessageBox::Information, "About live-studio", about_html(),
                              QMessageBox::Close, this);
  box->setObjectName("about_box");
  box->setTextFormat(Qt::RichText);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
}

MainWindow::~MainWindow() {
  player_->pause();
  // The widgets read the document (and signal this window) while they go, so they go here,
  // before the members: QWidget's own destructor would delete them after the document.
  undo_.clear();
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    delete dock;
  delete centralWidget();
  view_ = nullptr;
  delete transport_;
}

QImage MainWindow::screenshot() {
  QImage shot = grab().toImage();
  if (view_ == nullptr || view_container_ == nullptr) return shot;
  const QImage view = view_->render_image();
  if (view.isNull()) return shot;
  QPainter painter(&shot);
  painter.drawImage(QRect(view_container_->mapTo(this, QPoint(0, 0)), view_container_->size()),
                    view);
  return shot;
}

QAction* MainWindow::action(const QString& name) const {
  return findChild<QAction*>(name);
}

void MainWindow::build_docks() {
  setDockOptions(QMainWindow::AllowTabbedDocks | QMainWindow::AnimatedDocks);
  auto dock = [this](const QString& title, const QString& name, QWidget* widget,
                     Qt::DockWidgetArea area) {
    auto* d = new QDockWidget(title, this);
    d->setObjectName(name);
    d->setWidget(widget);
    addDockWidget(area, d);
    return d;
  };
  scene_tree_ = new SceneTree(*document_, this);
  dock("Scene", "scene_dock", scene_tree_, Qt::LeftDockWidgetArea);
  timeline_ = new TimelineWidget(*document_, this);
  dock("Timeline", "timeline_dock", timeline_, Qt::BottomDockWidgetArea);
  editor_ = new TaskEditor(*document_, this);
  QDockWidget* editor_dock = dock("Task editor", "editor_dock", editor_, Qt::RightDockWidgetArea);
  task_model_ = new TaskListModel(*document_, this);
  task_table_ = new QTableView(this);
  task_table_->setModel(task_model_);
  task_table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  task_table_->setSelectionMode(QAbstractItemView::SingleSelection);
  task_table_->horizontalHeader()->setStretchLastSection(true);
  task_table_->verticalHeader()->hide();
  QDockWidget* tasks_dock = dock("Tasks", "tasks_dock", task_table_, Qt::RightDockWidgetArea);
  order_box_ = new OrderBox(*document_, this);
  QDockWidget* orders_dock = dock("Orders", "orders_dock", order_box_, Qt::RightDockWidgetArea);
  plugins_panel_ = new PluginsPanel(document_->plugins(), this);
  QDockWidget* plugins_dock =
      dock("Plugins", "plugins_dock", plugins_panel_, Qt::LeftDockWidgetArea);
  auto* help = new QTextBrowser(this);
  help->setObjectName("getting_started");
  help->setHtml(getting_started_html());
  help->setOpenExternalLinks(true);
  help_dock_ = dock("Getting started", "help_dock", help, Qt::RightDockWidgetArea);
  // Split before tabifying: a dock split from a tabbed one becomes one more tab.
  splitDockWidget(editor_dock, orders_dock, Qt::Vertical);
  tabifyDockWidget(editor_dock, tasks_dock);
  tabifyDockWidget(editor_dock, help_dock_);
  // Hidden until asked for, or the first run.
  help_dock_->hide();
  editor_dock->raise();
  tabifyDockWidget(findChild<QDockWidget*>("scene_dock"), plugins_dock);
  findChild<QDockWidget*>("scene_dock")->raise();

  connect(timeline_, &TimelineWidget::task_selected, this, &MainWindow::select_task);
  connect(timeline_, &TimelineWidget::scrubbed, this, [this](double time) {
    player_->pause();
    document_->seek(time);
  });
  connect(timeline_, &TimelineWidget::task_times_edited, this, &MainWindow::set_task_times);
  connect(task_table_->selectionModel(), &QItemSelectionModel::currentRowChanged, this,
          [this](const QModelIndex& current) {
            if (current.isValid() && current.row() != selected_) select_task(current.row());
          });
  connect(scene_tree_, &SceneTree::bone_selected, this, [this](int character, int bone) {
    if (character >= 0) selected_character_ = character;
    timeline_->set_bone_filter(character, bone);
    if (view_ != nullptr) view_->set_selected_bone(character, bone);
  });
  connect(scene_tree_, &SceneTree::object_selected, this, [this](int object) {
    if (view_ != nullptr) view_->set_selected_object(object);
  });
  connect(scene_tree_, &SceneTree::bones_chosen, this, [this](int, const QString& name) {
    TaskSpec spec;
    QString current;
    if (editor_->read(spec, nullptr)) {
      for (const std::string& bone : spec.bones)
        current += (current.isEmpty() ? "" : ", ") + QString::fromStdString(bone);
    }
    editor_->set_bones_text(current.isEmpty() ? name : current + ", " + name);
  });
  connect(editor_, &TaskEditor::apply_requested, this, &MainWindow::apply_task);
  connect(editor_, &TaskEditor::add_requested, this, &MainWindow::add_task);
  connect(editor_, &TaskEditor::kill_requested, this, &MainWindow::kill_task);
  connect(editor_, &TaskEditor::remove_requested, this, &MainWindow::remove_task);
  connect(order_box_, &OrderBox::order_requested, this, &MainWindow::send_order);
}

void MainWindow::build_actions() {
  auto make = [this](QMenu* menu, const QString& text, const QString& name,
                     const QKeySequence& shortcut, auto&& slot) {
    QAction* a = menu->addAction(text);
    a->setObjectName(name);
    if (!shortcut.isEmpty()) a->setShortcut(shortcut);
    connect(a, &QAction::triggered, this, slot);
    return a;
  };
  QMenu* file = menuBar()->addMenu("&File");
  make(file, "&New", "new", QKeySequence::New, [this] { new_document(); });
  make(file, "Open &scene…", "open_scene", QKeySequence("Ctrl+Shift+O"), [this] {
    const QString name = ask_file("Open scene", "Scene files (*.json);;All files (*)", false);
    if (!name.isEmpty()) open_scene(to_path(name));
  });
  make(file, "&Open task file…", "open_tasks", QKeySequence::Open, [this] {
    if (!maybe_save()) return;
    const QString name = ask_file("Open task file", kTaskFilter, false);
    if (!name.isEmpty()) open_task_file(to_path(name));
  });
  recent_menu_ = file->addMenu("Open &recent");
  recent_menu_->setObjectName("recent_menu");
  rebuild_recent_menu();
  make(file, "&Save task file", "save_tasks", QKeySequence::Save, [this] {
    fs::path path = document_->task_file_path();
    if (path.empty()) {
      const QString name = ask_file("Save task file", kTaskFilter, true, "json");
      if (name.isEmpty()) return;
      path = to_path(name);
    }
    save_task_file(path);
  });
  make(file, "Save task file &as…", "save_tasks_as", QKeySequence::SaveAs, [this] {
    const QString name = ask_file("Save task file", kTaskFilter, true, "json");
    if (!name.isEmpty()) save_task_file(to_path(name));
  });
  make(file, "&Export glTF…", "export_glb", QKeySequence("Ctrl+E"), [this] {
    const QString name = ask_file("Export binary glTF", "Binary glTF (*.glb)", true, "glb");
    if (!name.isEmpty()) export_glb(to_path(name));
  });
  file->addSeparator();
  make(file, "&Quit", "quit", QKeySequence::Quit, [this] { close(); });

  QMenu* edit = menuBar()->addMenu("&Edit");
  QAction* undo = undo_.createUndoAction(this, "&Undo");
  undo->setObjectName("undo");
  undo->setShortcut(QKeySequence::Undo);
  QAction* redo = undo_.createRedoAction(this, "&Redo");
  redo->setObjectName("redo");
  redo->setShortcut(QKeySequence::Redo);
  edit->addAction(undo);
  edit->addAction(redo);
  edit->addSeparator();
  make(edit, "&Add task from the editor", "add_task", QKeySequence("Ctrl+T"), [this] {
    TaskSpec spec;
    QString error;
    if (!editor_->read(spec, &error)) return show_error(error);
    spec.id = document_->unique_id(spec.id);
    add_task(spec);
  });
  make(edit, "Apply the editor to the task", "apply_task", QKeySequence("Ctrl+Return"), [this] {
    TaskSpec spec;
    QString error;
    if (selected_ < 0) return show_error("Select a task first.");
    if (!editor_->read(spec, &error)) return show_error(error);
    apply_task(selected_, spec);
  });
  make(edit, "&Kill the task now", "kill_task", QKeySequence("Ctrl+K"),
       [this] { kill_task(selected_); });
  make(edit, "&Remove the task", "remove_task", QKeySequence::Delete,
       [this] { remove_task(selected_); });
  make(edit, "&New task in the editor", "new_task", QKeySequence("Ctrl+Shift+T"),
       [this] { select_task(-1); });

  QMenu* view = menuBar()->addMenu("&View");
  QAction* skeleton =
      make(view, "Show &skeleton", "show_skeleton", QKeySequence("S"), [this](bool on) {
        if (view_ != nullptr) view_->set_show_skeleton(on);
      });
  skeleton->setCheckable(true);
  QAction* capsules =
      make(view, "Show the &capsules", "show_capsules", QKeySequence("B"), [this](bool on) {
        if (view_ != nullptr) view_->set_show_capsules(on);
      });
  capsules->setCheckable(true);
  capsules->setToolTip(
      "The shape layer's capsules and boxes (the solids dynamics uses) instead "
      "of the body");
  make(view, "&Frame the selection", "frame_selection", QKeySequence("F"), [this] {
    if (view_ != nullptr) view_->frame_selection();
  });
  make(view, "Fit the &timeline", "fit_timeline", QKeySequence("Ctrl+0"),
       [this] { timeline_->set_view(0.0, std::max(1.0, document_->duration())); });
  view->addSeparator();
  for (QDockWidget* dock : findChildren<QDockWidget*>())
    view->addAction(dock->toggleViewAction());

  view->addAction(transport_->toggleViewAction());
  view->addSeparator();
  make(view, "Reset the &layout", "reset_layout", QKeySequence(),
       [this] { restoreState(default_layout_, kLayoutVersion); });

  // The transport's actions here too, so that the menu lists their shortcuts.
  QMenu* play = menuBar()->addMenu("&Playback");
  play->addAction(transport_->play_action());
  play->addAction(transport_->step_action());
  play->addAction(transport_->rewind_action());
  play->addSeparator();
  make(play, "&Record bones…", "record", QKeySequence("Ctrl+R"), [this] { record_dialog(); });

  build_help_menu();
}

void MainWindow::build_help_menu() {
  QMenu* help = menuBar()->addMenu("&Help");
  QAction* start = help->addAction("&Getting started", this, &MainWindow::show_getting_started);
  start->setObjectName("getting_started");
  start->setShortcut(QKeySequence::HelpContents);
  help->addSeparator();
  QAction* about = help->addAction("&About live-studio", this, &MainWindow::show_about);
  about->setObjectName("about");
  about->setMenuRole(QAction::AboutRole);
  QAction* about_qt = help->addAction("About &Qt", qApp, &QApplication::aboutQt);
  about_qt->setObjectName("about_qt");
  about_qt->setMenuRole(QAction::AboutQtRole);
}

QString MainWindow::ask_file(const QString& caption, const QString& filter, bool save,
                             const QString& default_suffix) {
  if (file_handler) return with_default_suffix(file_handler(caption, filter, save), default_suffix);
  QFileDialog dialog(this, caption, QString(), filter);
  dialog.setAcceptMode(save ? QFileDialog::AcceptSave : QFileDialog::AcceptOpen);
  dialog.setFileMode(save ? QFileDialog::AnyFile : QFileDialog::ExistingFile);
  // The dialog adds it before it asks about overwriting, so the file it asks about is the one
  // written.
  dialog.setDefaultSuffix(default_suffix);
  if (dialog.exec() != QDialog::Accepted || dialog.selectedFiles().isEmpty()) return {};
  return with_default_suffix(dialog.selectedFiles().front(), default_suffix);
}

void MainWindow::push(QUndoCommand* command) {
  const QString text = command->text();
  undo_.push(command);
  // A success replaces an earlier error in the status bar, which would otherwise still say
  // that something failed.
  show_status(text);
}

void MainWindow::show_status(const QString& message) {
  statusBar()->showMessage(message, kStatusMilliseconds);
}

void MainWindow::show_error(const QString& message) {
  last_error_ = message;
  statusBar()->showMessage(message, 2 * kStatusMilliseconds);
  if (error_handler) {
    error_handler(message);
    return;
  }
  QMessageBox::critical(this, "live-studio", message);
}

void MainWindow::refresh_title() {
  const fs::path& path = document_->task_file_path();
  setWindowTitle(QString("live-studio — %1[*]")
                     .arg(path.empty() ? QString("untitled") : path_text(path.filename())));
  setWindowModified(document_->modified());
}

bool MainWindow::add_task(const TaskSpec& spec) {
  if (document_->index_of(spec.id) >= 0) {
    show_error(
        QString("id: another task is already called \"%1\"").arg(QString::fromStdString(spec.id)));
    return false;
  }
  if (Status checked = document_->check_task(spec); !checked) {
    const Error& error = checked.error();
    show_error(QString::fromStdString(error.where.empty() ? error.message
                                                          : error.where + ": " + error.message));
    return false;
  }
  push(new AddTasksCommand(*document_, {spec},
                           QString("Add task %1").arg(QString::fromStdString(spec.id))));
  select_task(static_cast<int>(document_->tasks().size()) - 1);
  return true;
}

bool MainWindow::apply_task(int index, const TaskSpec& spec) {
  if (index < 0 || static_cast<size_t>(index) >= document_->tasks().size()) return false;
  const int other = document_->index_of(spec.id);
  if (other >= 0 && other != index) {
    show_error(
        QString("id: another task is already called \"%1\"").arg(QString::fromStdString(spec.id)));
    return false;
  }
  if (Status checked = document_->check_task(spec); !checked) {
    const Error& error = checked.error();
    show_error(QString::fromStdString(error.where.empty() ? error.message
                                                          : error.where + ": " + error.message));
    return false;
  }
  if (same_task(document_->tasks()[static_cast<size_t>(index)], spec, document_->plugins())) {
    // Nothing to undo later: an edit that changes nothing is no step.
    show_status(
        QString("Task %1 already is as the editor shows it").arg(QString::fromStdString(spec.id)));
    return true;
  }
  push(new EditTaskCommand(*document_, static_cast<size_t>(index), spec,
                           QString("Edit task %1").arg(QString::fromStdString(spec.id))));
  select_task(index);
  return true;
}

bool MainWindow::set_task_times(int index, double start, double end) {
  if (index < 0 || static_cast<size_t>(index) >= document_->tasks().size()) return false;
  TaskSpec spec = document_->tasks()[static_cast<size_t>(index)];
  if (!(end > start) || start < 0.0) {
    show_error("end: expected an end after the start");
    return false;
  }
  // Both ends shifted alike: the task moved (its planned kill with it); else one end moved.
  const bool moved =
      start != spec.start && (std::abs((end - spec.end) - (start - spec.start)) < 1e-9 ||
                              (!std::isfinite(end) && !std::isfinite(spec.end)));
  if (moved && std::isfinite(spec.kill_at)) spec.kill_at += start - spec.start;
  spec.start = start;
  spec.end = end;
  const QString what = moved ? "Move task %1" : "Resize task %1";
  push(new EditTaskCommand(*document_, static_cast<size_t>(index), spec,
                           what.arg(QString::fromStdString(spec.id))));
  select_task(index);
  return true;
}

bool MainWindow::kill_task(int index) {
  if (index < 0 || static_cast<size_t>(index) >= document_->tasks().size()) {
    show_error("Select a task to kill.");
    return false;
  }
  const live_task_state state = document_->task_state(static_cast<size_t>(index));
  TaskSpec spec = document_->tasks()[static_cast<size_t>(index)];
  if (state == LIVE_TASK_KILL || state == LIVE_TASK_WAIT) {
    show_error(QString("Task %1 is not running (it is %2): only a running task can be killed.")
                   .arg(QString::fromStdString(spec.id), task_state_name(state)));
    return false;
  }
  // Kept in the task as a kill command, so the kill replays with every rebuild and is saved.
  spec.kill_at = std::min(spec.kill_at, document_->time());
  push(new EditTaskCommand(*document_, static_cast<size_t>(index), spec,
                           QString("Kill task %1").arg(QString::fromStdString(spec.id))));
  select_task(index);
  return true;
}

bool MainWindow::remove_task(int index) {
  if (index < 0 || static_cast<size_t>(index) >= document_->tasks().size()) {
    show_error("Select a task to remove.");
    return false;
  }
  push(new RemoveTaskCommand(*document_, static_cast<size_t>(index)));
  select_task(-1);
  return true;
}

bool MainWindow::add_record(const TaskFile::Record& given) {
  TaskFile::Record record = given;
  if (!record.save.empty()) {
    // As task files name it: a .glb (the default, added to a bare name) or a .bvh file.
    record.save = with_default_suffix(QString::fromStdString(record.save), "glb").toStdString();
    const QString suffix = QFileInfo(QString::fromStdString(record.save)).suffix();
    if (suffix != "glb" && suffix != "bvh") {
      show_error(QString("save: expected a .glb or .bvh file name, found \"%1\"")
                     .arg(QString::fromStdString(record.save)));
      return false;
    }
  }
  if (record.spec.clip.empty()) {
    show_error("clip: expected a name for the recorded clip");
    return false;
  }
  if (!(record.spec.end > record.spec.start)) {
    show_error("end: expected an end after the start");
    return false;
  }
  const int character =
      record.spec.character.empty() ? 0 : document_->scene().character_index(record.spec.character);
  if (character < 0) {
    show_error(QString("character: the scene has no character \"%1\"")
                   .arg(QString::fromStdString(record.spec.character)));
    return false;
  }
  const Skeleton& skeleton =
      *document_->scene().characters[static_cast<size_t>(character)].skeleton;
  size_t unknown = 0;
  if (!record.spec.bones.empty() && !skeleton.resolve(record.spec.bones, &unknown)) {
    show_error(QString("bones[%1]: expected a bone or group of the character, found \"%2\"")
                   .arg(unknown)
                   .arg(QString::fromStdString(record.spec.bones[unknown])));
    return false;
  }
  for (const TaskFile::Record& other : document_->task_file().records) {
    if (other.spec.clip == record.spec.clip && other.spec.character == record.spec.character) {
      show_error(QString("clip: another recording already makes \"%1\"")
                     .arg(QString::fromStdString(record.spec.clip)));
      return false;
    }
  }
  push(new AddRecordCommand(*document_, record));
  return true;
}

bool MainWindow::send_order(const QString& unit, const QString& order) {
  auto result =
      document_->run_order(unit.toStdString(), order.toStdString(), order_box_->placement());
  if (!result) {
    const QString message = QString::fromStdString(result.error().message);
    order_box_->set_result(message, true);
    show_error(message);
    return false;
  }
  document_->make_ids_unique(result.value().tasks);
  QStringList ids;
  for (const TaskSpec& task : result.value().tasks)
    ids << QString::fromStdString(task.id);
  for (const OrderResult::Kill& kill : result.value().kills)
    ids << QString("kills %1").arg(QString::fromStdString(kill.task_id));
  push(new AddTasksCommand(*document_, std::move(result.value().tasks),
                           QString("Order \"%1\"").arg(order), std::move(result.value().kills),
                           normalize_order(order.toStdString())));
  const QString done = QString("\"%1\": %2").arg(order, ids.join(", "));
  order_box_->set_result(done, false);
  show_status("Order " + done);
  return true;
}

void MainWindow::select_task(int index) {
  selected_ = index >= 0 && static_cast<size_t>(index) < document_->tasks().size() ? index : -1;
  timeline_->set_selected(selected_);
  editor_->show_task(selected_);
  if (selected_ >= 0) {
    const QSignalBlocker block(task_table_->selectionModel());
    task_table_->selectRow(selected_);
  }
}

bool MainWindow::open_task_file(const fs::path& file) {
  player_->pause();
  if (Status opened = document_->open_task_file(file); !opened) {
    show_error(QString::fromStdString(opened.error().message));
    return false;
  }
  undo_.clear();
  clear_bone_filter();
  select_task(-1);
  timeline_->set_view(0.0, std::max(1.0, document_->duration()));
  add_recent("tasks", file);
  refresh_title();
  show_status("Opened " + path_text(file));
  return true;
}

bool MainWindow::save_task_file(const fs::path& file) {
  if (Status saved = document_->save_task_file(file); !saved) {
    show_error(QString::fromStdString(saved.error().message));
    return false;
  }
  undo_.setClean();
  document_->set_modified(false);
  add_recent("tasks", file);
  refresh_title();
  show_status("Saved " + path_text(file));
  return true;
}

bool MainWindow::open_scene(const fs::path& file) {
  player_->pause();
  if (Status opened = document_->open_scene(file); !opened) {
    show_error(QString::fromStdString(opened.error().message));
    return false;
  }
  clear_bone_filter();
  select_task(-1);
  add_recent("scene", file);
  if (view_ != nullptr) view_->frame_selection();
  show_status("Opened the scene " + path_text(file));
  return true;
}

bool MainWindow::export_glb(const fs::path& file) {
  if (QFileInfo(path_text(file)).suffix().compare("glb", Qt::CaseInsensitive) != 0) {
    show_error(path_text(file) + ": expected a .glb file name (the export is binary glTF)");
    return false;
  }
  if (Status exported = document_->export_glb(file, static_cast<uint32_t>(selected_character_));
      !exported) {
    show_error(QString::fromStdString(exported.error().message));
    return false;
  }
  show_status("Exported " + path_text(file));
  return true;
}

bool MainWindow::maybe_save() {
  if (!document_->modified()) return true;
  const QString question = "The task file has unsaved changes. Save them?";
  const QMessageBox::StandardButton answer =
      unsaved_handler
          ? unsaved_handler(question)
          : QMessageBox::question(this, "live-studio", question,
                                  QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel);
  if (answer == QMessageBox::Cancel) return false;
  if (answer == QMessageBox::Discard) return true;
  fs::path path = document_->task_file_path();
  if (path.empty()) {
    const QString name = ask_file("Save task file", kTaskFilter, true, "json");
    if (name.isEmpty()) return false;
    path = to_path(name);
  }
  return save_task_file(path);
}

void MainWindow::clear_bone_filter() {
  // A filter kept over another list (or another skeleton's bone indices) would hide tasks with
  // nothing on screen to say why.
  {
    const QSignalBlocker block(scene_tree_);
    scene_tree_->clearSelection();
  }
  timeline_->set_bone_filter(-1, -1);
  if (view_ != nullptr) {
    view_->set_selected_bone(-1, -1);
    view_->set_selected_object(-1);
  }
}

void MainWindow::new_document() {
  if (!maybe_save()) return;
  player_->pause();
  document_->set_task_file(TaskFile{});
  undo_.clear();
  clear_bone_filter();
  select_task(-1);
  refresh_title();
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (maybe_save()) {
    player_->pause();
    save_layout();
    event->accept();
  } else {
    event->ignore();
  }
}

QStringList MainWindow::recent_files() const {
  if (!settings_) return {};
  return settings_->value("recent").toStringList();
}

void MainWindow::add_recent(const QString& kind, const fs::path& file) {
  if (!settings_) return;
  std::error_code ignored;
  const QString entry = kind + ":" + path_text(fs::absolute(file, ignored));
  QStringList recent = recent_files();
  recent.removeAll(entry);
  recent.prepend(entry);
  while (recent.size() > kMaxRecent)
    recent.removeLast();
  settings_->setValue("recent", recent);
  rebuild_recent_menu();
}

void MainWindow::rebuild_recent_menu() {
  recent_menu_->clear();
  const QStringList recent = recent_files();
  recent_menu_->setEnabled(!recent.isEmpty());
  int number = 0;
  for (const QString& entry : recent) {
    const QString kind = entry.section(':', 0, 0);
    const QString file = entry.section(':', 1);
    // Numbered for the keyboard, the name first, the folder in the tooltip.
    QAction* action = recent_menu_->addAction(
        QString("&%1 %2 (%3)").arg(++number).arg(QFileInfo(file).fileName(), kind), this,
        [this, kind, file] {
          if (kind == "scene") {
            open_scene(to_path(file));
          } else if (maybe_save()) {
            open_task_file(to_path(file));
          }
        });
    action->setToolTip(file);
    action->setStatusTip(file);
  }
  if (recent.isEmpty()) return;
  recent_menu_->addSeparator();
  QAction* clear = recent_menu_->addAction("&Clear the list", this, [this] {
    if (settings_) settings_->remove("recent");
    rebuild_recent_menu();
  });
  clear->setObjectName("clear_recent");
}

void MainWindow::record_dialog() {
  QDialog dialog(this);
  dialog.setWindowTitle("Record bones into the library");
  auto* form = new QFormLayout(&dialog);
  auto* clip = new QLineEdit("recording", &dialog);
  auto* bones = new QLineEdit(&dialog);
  bones->setPlaceholderText("bones or groups; empty: every bone");
  auto* start = new QDoubleSpinBox(&dialog);
  auto* end = new QDoubleSpinBox(&dialog);
  for (QDoubleSpinBox* box : {start, end}) {
    box->setRange(0.0, 1e6);
    box->setSuffix(" s");
  }
  start->setValue(document_->time());
  end->setValue(document_->time() + 5.0);
  auto* save = new QLineEdit(&dialog);
  save->setPlaceholderText("optional .glb or .bvh file, in " +
                           QDir::toNativeSeparators(QDir::currentPath()) + " unless absolute");
  save->setToolTip(
      "Written when the run passes the recording's end, after each edit that changes it, and "
      "when the task file is saved (as `live run --tasks` writes it).");
  form->addRow("Clip", clip);
  form->addRow("Bones", bones);
  form->addRow("Start", start);
  form->addRow("End", end);
  form->addRow("Save as", save);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
  form->addRow(buttons);
  connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
  if (dialog.exec() != QDialog::Accepted) return;
  TaskFile::Record record;
  record.spec.clip = clip->text().trimmed().toStdString();
  for (const QString& bone : bones->text().split(',', Qt::SkipEmptyParts))
    if (!bone.trimmed().isEmpty()) record.spec.bones.push_back(bone.trimmed().toStdString());
  record.spec.start = start->value();
  record.spec.end = end->value();
  if (static_cast<size_t>(selected_character_) < document_->scene().characters.size() &&
      selected_character_ > 0)
    record.spec.character =
        document_->scene().characters[static_cast<size_t>(selected_character_)].name;
  record.save = save->text().trimmed().toStdString();
  add_record(record);
}

}  // namespace live::studio
