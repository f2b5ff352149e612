// Editors for an MCM's parameters, built from what the plugin declares (live_param_info): number
// ranges and units, choices, and for texts the scene's clips, objects or bones as the hint says.
#ifndef LIVE_STUDIO_PARAM_EDITOR_HPP
#define LIVE_STUDIO_PARAM_EDITOR_HPP

#include <QStringList>
#include <QWidget>

#include <vector>

#include "live/host/params.hpp"
#include "live/host/scene.hpp"

class QFormLayout;

namespace live::studio {

// Lets a spin box or combo box narrow to about ten characters (it asks for room for the widest
// value of its range or the longest item), so that forms fit a dock without scrolling sideways.
void make_compact(QWidget* editor);

// What the hints offer: names from the scene.
struct ParamContext {
  QStringList clips;    // the character's library
  QStringList objects;  // the scene's objects
  QStringList bones;    // the character's bones and groups
};

ParamContext param_context(const Scene& scene, int character);

// One editor widget for one declared parameter: reads and writes a ParamSet::Value.
class ParamField : public QWidget {
  Q_OBJECT

 public:
  ParamField(const live_param_info& info, const ParamContext& context, QWidget* parent = nullptr);
  const live_param_info& info() const { return info_; }
  void set_value(const ParamSet::Value& value);
  // The value in the widget; false (and `error` set) when its text does not parse.
  bool read(ParamSet::Value& value, QString* error) const;
  QWidget* editor() const { return editor_; }

 signals:
  void edited();

 private:
  const live_param_info& info_;
  QWidget* editor_ = nullptr;
  std::vector<QWidget*> numbers_;  // a short FLOAT_ARRAY as one spin box per number
};

// The form of every parameter of one MCM.
class ParamEditor : public QWidget {
  Q_OBJECT

 public:
  explicit ParamEditor(QWidget* parent = nullptr);
  // Rebuilds the form for `descriptor` (null: empty) with the declared defaults.
  void set_descriptor(const live_mcm_descriptor* descriptor, const ParamContext& context);
  void set_values(const ParamSet& values);
  // The values in the form, or the first field that does not parse.
  bool read(ParamSet& values, QString* error) const;
  const std::vector<ParamField*>& fields() const { return fields_; }
  ParamField* field(const QString& id) const;

 signals:
  void edited();

 private:
  const live_mcm_descriptor* descriptor_ = nullptr;
  QFormLayout* form_ = nullptr;
  std::vector<ParamField*> fields_;
};

// "[[0, 0, 0, 20], [0.2, 0, 0, 60]]" or "[1, 2, 3]" or "1, 2, 3": the numbers, flattened.
bool parse_number_list(const QString& text, std::vector<double>& numbers);
QString format_number_list(const std::vector<double>& numbers, uint32_t tuple_size);

}  // namespace live::studio

#endif  // LIVE_STUDIO_PARAM_EDITOR_HPP
