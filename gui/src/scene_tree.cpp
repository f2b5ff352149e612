#include "scene_tree.hpp"

#include <QHeaderView>

namespace live::studio {

SceneTree::SceneTree(Document& document, QWidget* parent)
    : QTreeWidget(parent), document_(document) {
  setHeaderLabels({"Scene", "Detail"});
  header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  connect(&document_, &Document::scene_changed, this, &SceneTree::rebuild);
  connect(&document_, &Document::time_changed, this, &SceneTree::refresh_clips);
  connect(this, &QTreeWidget::itemSelectionChanged, this, &SceneTree::selection_changed);
  // A double click hands a bone or group to the task editor.
  connect(this, &QTreeWidget::itemDoubleClicked, this, [this](QTreeWidgetItem* item, int) {
    const int kind = item->data(0, kKindRole).toInt();
    if (kind == kBone || kind == kGroup)
      emit bones_chosen(item->data(0, kCharacterRole).toInt(), item->text(0));
  });
  rebuild();
}

void SceneTree::rebuild() {
  const QSignalBlocker block(this);
  clear();
  clip_folders_.clear();
  clip_counts_.clear();
  const Scene& scene = document_.scene();
  auto* characters = new QTreeWidgetItem(this, {"Characters"});
  characters->setData(0, kKindRole, kFolder);
  for (size_t c = 0; c < scene.characters.size(); ++c) {
    const SceneCharacter& character = scene.characters[c];
    const int ci = static_cast<int>(c);
    auto* item = new QTreeWidgetItem(characters, {QString::fromStdString(character.name),
                                                  QString::fromStdString(character.model)});
    item->setData(0, kKindRole, kCharacter);
    item->setData(0, kCharacterRole, ci);
    auto* bones = new QTreeWidgetItem(item, {"Bones"});
    bones->setData(0, kKindRole, kFolder);
    const Skeleton& skeleton = *character.skeleton;
    std::vector<QTreeWidgetItem*> bone_items(skeleton.bone_count());
    for (uint32_t b = 0; b < skeleton.bone_count(); ++b) {
      const int32_t parent = skeleton.parents()[b];
      QTreeWidgetItem* under = parent < 0 ? bones : bone_items[static_cast<size_t>(parent)];
      auto* bone = new QTreeWidgetItem(under, {QString::fromStdString(skeleton.bone_name(b))});
      bone->setData(0, kKindRole, kBone);
      bone->setData(0, kCharacterRole, ci);
      bone->setData(0, kIndexRole, static_cast<int>(b));
      bone_items[b] = bone;
    }
    auto* groups = new QTreeWidgetItem(item, {"Groups"});
    groups->setData(0, kKindRole, kFolder);
    for (const BoneGroup& group : skeleton.groups()) {
      auto* g = new QTreeWidgetItem(groups, {QString::fromStdString(group.name),
                                             QString("%1 bones").arg(group.bones.size())});
      g->setData(0, kKindRole, kGroup);
      g->setData(0, kCharacterRole, ci);
    }
    auto* clips = new QTreeWidgetItem(item, {"Clips"});
    clips->setData(0, kKindRole, kFolder);
    clip_folders_.push_back(clips);
    clip_counts_.push_back(static_cast<size_t>(-1));
    item->setExpanded(true);
    bones->setExpanded(true);
  }
  characters->setExpanded(true);
  auto* objects = new QTreeWidgetItem(this, {"Objects"});
  objects->setData(0, kKindRole, kFolder);
  for (size_t o = 0; o < scene.objects.size(); ++o) {
    const SceneObject& object = scene.objects[o];
    auto* item = new QTreeWidgetItem(
        objects, {QString::fromStdString(object.name), QString("%1 × %2 × %3 m")
                                                           .arg(object.size.x, 0, 'g', 3)
                                                           .arg(object.size.y, 0, 'g', 3)
                                                           .arg(object.size.z, 0, 'g', 3)});
    item->setData(0, kKindRole, kObject);
    item->setData(0, kIndexRole, static_cast<int>(o));
  }
  objects->setExpanded(true);
  expandAll();
  refresh_clips();
}

void SceneTree::refresh_clips() {
  const Session& session = document_.session();
  for (size_t c = 0; c < clip_folders_.size() && c < session.scene().characters.size(); ++c) {
    const ClipLibrary& library = session.scene().characters[c].character->library;
    if (library.size() == clip_counts_[c]) continue;
    clip_counts_[c] = library.size();
    QTreeWidgetItem* folder = clip_folders_[c];
    qDeleteAll(folder->takeChildren());
    for (size_t k = 0; k < library.size(); ++k) {
      const Clip& clip = library.at(k);
      auto* item = new QTreeWidgetItem(
          folder,
          {QString::fromStdString(clip.name),
           QString("%1 s, %2 tracks").arg(clip.end_time(), 0, 'g', 3).arg(clip.tracks.size())});
      item->setData(0, kKindRole, kClip);
      item->setData(0, kCharacterRole, static_cast<int>(c));
      item->setData(0, kIndexRole, static_cast<int>(k));
    }
  }
}

QTreeWidgetItem* SceneTree::bone_item(int character, int bone) const {
  QTreeWidgetItemIterator it(const_cast<SceneTree*>(this));
  for (; *it; ++it) {
    if ((*it)->data(0, kKindRole).toInt() == kBone &&
        (*it)->data(0, kCharacterRole).toInt() == character &&
        (*it)->data(0, kIndexRole).toInt() == bone)
      return *it;
  }
  return nullptr;
}

void SceneTree::select_bone(int character, int bone) {
  QTreeWidgetItem* item = bone_item(character, bone);
  if (item == nullptr) {
    clearSelection();
    return;
  }
  setCurrentItem(item);
}

void SceneTree::selection_changed() {
  const QList<QTreeWidgetItem*> items = selectedItems();
  if (items.isEmpty()) {
    emit bone_selected(-1, -1);
    return;
  }
  QTreeWidgetItem* item = items.front();
  const int kind = item->data(0, kKindRole).toInt();
  const int character = item->data(0, kCharacterRole).toInt();
  switch (kind) {
    case kBone:
      emit bone_selected(character, item->data(0, kIndexRole).toInt());
      return;
    case kObject:
      emit bone_selected(-1, -1);
      emit object_selected(item->data(0, kIndexRole).toInt());
      return;
    default:
      emit bone_selected(-1, -1);
      return;
  }
}

}  // namespace live::studio
