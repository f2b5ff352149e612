// The scene tree: each character with its bones (as the skeleton nests them), its groups and
// its clip library, and the scene's objects.
#ifndef LIVE_STUDIO_SCENE_TREE_HPP
#define LIVE_STUDIO_SCENE_TREE_HPP

#include <QTreeWidget>

#include "document.hpp"

namespace live::studio {

class SceneTree : public QTreeWidget {
  Q_OBJECT

 public:
  enum ItemKind { kCharacter = 1, kBone, kGroup, kClip, kObject, kFolder };
  // Item data roles.
  static constexpr int kKindRole = Qt::UserRole;
  static constexpr int kCharacterRole = Qt::UserRole + 1;
  static constexpr int kIndexRole = Qt::UserRole + 2;  // bone, object or clip index

  explicit SceneTree(Document& document, QWidget* parent = nullptr);

  void rebuild();
  // The clips of the running session's characters (recordings add to them).
  void refresh_clips();
  QTreeWidgetItem* bone_item(int character, int bone) const;
  void select_bone(int character, int bone);

 signals:
  // A bone was chosen (-1: none); `name` is the bone's, or a group's when a group was chosen.
  void bone_selected(int character, int bone);
  void bones_chosen(int character, const QString& names);
  void object_selected(int object);

 private:
  void selection_changed();

  Document& document_;
  std::vector<QTreeWidgetItem*> clip_folders_;
  std::vector<size_t> clip_counts_;
};

}  // namespace live::studio

#endif  // LIVE_STUDIO_SCENE_TREE_HPP
