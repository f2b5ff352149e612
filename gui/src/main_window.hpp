// live-studio's window: the scene tree (left), the 3D view (centre), the timeline (bottom), the
// task editor, task list, order box and plugin list (right), the transport bar, menus with the
// usual shortcuts, and undo/redo over every edit.
#ifndef LIVE_STUDIO_MAIN_WINDOW_HPP
#define LIVE_STUDIO_MAIN_WINDOW_HPP

#include <QMainWindow>
#include <QMessageBox>
#include <QUndoStack>

#include <filesystem>
#include <functional>

#include "document.hpp"

class QDockWidget;
class QSettings;
class QTableView;

namespace live::studio {

class OrderBox;
class Player;
class PluginsPanel;
class SceneTree;
class TaskEditor;
class TaskListModel;
class TimelineWidget;
class TransportBar;
class View3D;

struct StudioOptions {
  // The 3D view needs OpenGL; without it (QT_QPA_PLATFORM=offscreen cannot run one) the centre
  // shows a placeholder.
  bool gl_view = true;
  // Keep recent files, the window's layout and whether Getting started was shown between
  // starts: in `settings_file` (an INI file; tests point it at a temporary folder) when set,
  // else in the user's settings (QSettings "LIVE" / "live-studio"). False: read and write none.
  bool remember = true;
  QString settings_file;
};

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  explicit MainWindow(const PluginRegistry& plugins, StudioOptions options = {},
                      QWidget* parent = nullptr);
  ~MainWindow() override;

  Document& document() { return *document_; }
  QUndoStack& undo_stack() { return undo_; }
  Player& player() { return *player_; }
  TimelineWidget* timeline() const { return timeline_; }
  TaskEditor* editor() const { return editor_; }
  SceneTree* scene_tree() const { return scene_tree_; }
  OrderBox* order_box() const { return order_box_; }
  PluginsPanel* plugins_panel() const { return plugins_panel_; }
  TaskListModel* task_list() const { return task_model_; }
  View3D* view() const { return view_; }
  // The whole window as shown, the 3D view included (QWidget::grab() leaves a native child
  // window such as the view out).
  QImage screenshot();
  TransportBar* transport() const { return transport_; }
  // An action by its object name ("add_task", "kill_task", "remove_task", "undo", "redo",
  // "open_tasks", "save_tasks", ...).
  QAction* action(const QString& name) const;

  // The GUI's own actions, as the menus, buttons and timeline call them. Each edit is one undo
  // step; a refused edit shows the host's message and changes nothing.
  bool add_task(const TaskSpec& spec);
  bool apply_task(int index, const TaskSpec& spec);
  bool set_task_times(int index, double start, double end);
  bool kill_task(int index);
  bool remove_task(int index);
  bool add_record(const TaskFile::Record& record);  // a bare `save` name gets .glb
  bool send_order(const QString& unit, const QString& order);
  void select_task(int index);
  int selected_task() const { return selected_; }

  bool open_task_file(const std::filesystem::path& file);
  bool save_task_file(const std::filesystem::path& file);
  bool open_scene(const std::filesystem::path& file);
  bool export_glb(const std::filesystem::path& file);
  // Asks about unsaved work; false when the user cancels.
  bool maybe_save();

  // Dialogs go through these, so tests can answer them.
  std::function<void(const QString& message)> error_handler;
  std::function<QMessageBox::StandardButton(const QString& question)> unsaved_handler;
  std::function<QString(const QString& caption, const QString& filter, bool save)> file_handler;
  const QString& last_error() const { return last_error_; }
  QStringList recent_files() const;
  // Help > Getting started: shows and raises its dock.
  void show_getting_started();
  QDockWidget* getting_started_dock() const { return help_dock_; }
  // Help > About: a box that does not block (tests find it among the window's children).
  void show_about();

 protected:
  void closeEvent(QCloseEvent* event) override;
  void showEvent(QShowEvent* event) override;

 private:
  void build_actions();
  void build_docks();
  void show_error(const QString& message);
  // A success in the status bar, in place of any earlier error.
  void show_status(const QString& message);
  // Every edit goes through here: pushed onto the undo stack, and said in the status bar.
  void push(QUndoCommand* command);
  void add_recent(const QString& kind, const std::filesystem::path& file);
  void rebuild_recent_menu();
  void refresh_title();
  void record_dialog();
  void build_help_menu();
  // The window's geometry and the docks' and toolbars' places, in the settings.
  void save_layout();
  void restore_layout();
  void new_document();
  void clear_bone_filter();
  // A file from the user (or file_handler); a name to save gets `default_suffix` when it has
  // none.
  QString ask_file(const QString& caption, const QString& filter, bool save,
                   const QString& default_suffix = {});

  StudioOptions options_;
  std::unique_ptr<Document> document_;
  QUndoStack undo_;
  Player* player_ = nullptr;
  TimelineWidget* timeline_ = nullptr;
  TaskEditor* editor_ = nullptr;
  SceneTree* scene_tree_ = nullptr;
  OrderBox* order_box_ = nullptr;
  PluginsPanel* plugins_panel_ = nullptr;
  TaskListModel* task_model_ = nullptr;
  QTableView* task_table_ = nullptr;
  View3D* view_ = nullptr;
  QWidget* view_container_ = nullptr;  // shows view_ among the widgets
  TransportBar* transport_ = nullptr;
  class QMenu* recent_menu_ = nullptr;
  int selected_ = -1;
  int selected_character_ = 0;
  QString last_error_;
  std::unique_ptr<QSettings> settings_;  // null when options_.remember is false
  QDockWidget* help_dock_ = nullptr;
  QByteArray default_layout_;  // as built, for View > Reset layout
  bool shown_once_ = false;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_MAIN_WINDOW_HPP
