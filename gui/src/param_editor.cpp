#include "param_editor.hpp"

#include <QAbstractSpinBox>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QRegularExpression>
#include <QSpinBox>

#include <climits>
#include <cmath>

namespace live::studio {

namespace {

// A FLOAT_ARRAY of at most this many numbers in one element gets one spin box per number.
constexpr uint32_t kMaxSpinNumbers = 4;

QString text_of(const char* text) {
  return text == nullptr ? QString() : QString::fromUtf8(text);
}

QDoubleSpinBox* number_box(const live_param_info& info, QWidget* parent) {
  auto* box = new QDoubleSpinBox(parent);
  box->setDecimals(4);
  const double low = std::isfinite(info.min_value) ? info.min_value : -1e9;
  const double high = std::isfinite(info.max_value) ? info.max_value : 1e9;
  box->setRange(low, high);
  box->setSingleStep(high - low > 20 ? 1.0 : 0.05);
  if (info.unit != nullptr && info.unit[0] != '\0') box->setSuffix(" " + text_of(info.unit));
  return box;
}

bool short_array(const live_param_info& info) {
  const uint32_t tuple = info.tuple_size == 0 ? 1 : info.tuple_size;
  return info.type == LIVE_PARAM_FLOAT_ARRAY && info.min_count == 1 && info.max_count == 1 &&
         tuple <= kMaxSpinNumbers;
}

}  // namespace

void make_compact(QWidget* editor) {
  constexpr int kCharacters = 10;
  if (auto* box = qobject_cast<QComboBox*>(editor)) {
    box->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
    box->setMinimumContentsLength(kCharacters);
  } else if (qobject_cast<QAbstractSpinBox*>(editor) != nullptr) {
    // Room for the digits, the arrows and the frame; a longer value scrolls within the box.
    editor->setMinimumWidth(editor->fontMetrics().horizontalAdvance(QString(kCharacters - 2, '0')) +
                            32);
  }
}

ParamContext param_context(const Scene& scene, int character) {
  ParamContext context;
  for (const SceneObject& object : scene.objects)
    context.objects << QString::fromStdString(object.name);
  if (character >= 0 && static_cast<size_t>(character) < scene.characters.size()) {
    const SceneCharacter& c = scene.characters[static_cast<size_t>(character)];
    for (const std::string& name : c.character->library.names())
      context.clips << QString::fromStdString(name);
    for (const BoneGroup& group : c.skeleton->groups())
      context.bones << QString::fromStdString(group.name);
    for (uint32_t b = 0; b < c.skeleton->bone_count(); ++b)
      context.bones << QString::fromStdString(c.skeleton->bone_name(b));
  }
  return context;
}

bool parse_number_list(const QString& text, std::vector<double>& numbers) {
  numbers.clear();
  QString flat = text;
  flat.replace(QRegularExpression("[\\[\\]]"), " ");
  const QStringList parts = flat.split(QRegularExpression("[,\\s]+"), Qt::SkipEmptyParts);
  for (const QString& part : parts) {
    bool ok = false;
    const double value = part.toDouble(&ok);
    if (!ok || !std::isfinite(value)) return false;
    numbers.push_back(value);
  }
  return true;
}

QString format_number_list(const std::vector<double>& numbers, uint32_t tuple_size) {
  const uint32_t tuple = tuple_size == 0 ? 1 : tuple_size;
  QStringList elements;
  for (size_t i = 0; i < numbers.size(); i += tuple) {
    QStringList element;
    for (size_t k = i; k < std::min(numbers.size(), i + tuple); ++k)
      element << QString::number(numbers[k], 'g', 10);
    elements << (tuple > 1 ? "[" + element.join(", ") + "]" : element.join(", "));
  }
  return "[" + elements.join(", ") + "]";
}

ParamField::ParamField(const live_param_info& info, const ParamContext& context, QWidget* parent)
    : QWidget(parent), info_(info) {
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  setToolTip(text_of(info.description));
  switch (info.type) {
    case LIVE_PARAM_BOOL: {
      auto* box = new QCheckBox(this);
      connect(box, &QCheckBox::toggled, this, &ParamField::edited);
      editor_ = box;
      break;
    }
    case LIVE_PARAM_INT: {
      auto* box = new QSpinBox(this);
      const double low = std::max<double>(INT_MIN, info.min_value);
      const double high = std::min<double>(INT_MAX, info.max_value);
      box->setRange(static_cast<int>(low), static_cast<int>(high));
      if (info.unit != nullptr && info.unit[0] != '\0') box->setSuffix(" " + text_of(info.unit));
      connect(box, &QSpinBox::valueChanged, this, &ParamField::edited);
      editor_ = box;
      break;
    }
    case LIVE_PARAM_FLOAT: {
      auto* box = number_box(info, this);
      connect(box, &QDoubleSpinBox::valueChanged, this, &ParamField::edited);
      editor_ = box;
      break;
    }
    case LIVE_PARAM_CHOICE: {
      auto* box = new QComboBox(this);
      for (uint32_t c = 0; c < info.choice_count; ++c)
        box->addItem(text_of(info.choices[c]));
      connect(box, &QComboBox::currentTextChanged, this, &ParamField::edited);
      editor_ = box;
      break;
    }
    case LIVE_PARAM_STRING: {
      const QStringList* names = info.hint == LIVE_PARAM_HINT_CLIP     ? &context.clips
                                 : info.hint == LIVE_PARAM_HINT_OBJECT ? &context.objects
                                 : info.hint == LIVE_PARAM_HINT_BONE   ? &context.bones
                                                                       : nullptr;
      if (names != nullptr) {
        // Editable: a clip recorded later, or an object of another scene, is still allowed.
        auto* box = new QComboBox(this);
        box->setEditable(true);
        box->addItems(*names);
        connect(box, &QComboBox::currentTextChanged, this, &ParamField::edited);
        editor_ = box;
      } else {
        auto* line = new QLineEdit(this);
        connect(line, &QLineEdit::textEdited, this, &ParamField::edited);
        editor_ = line;
      }
      break;
    }
    case LIVE_PARAM_FLOAT_ARRAY: {
      if (short_array(info)) {
        const uint32_t tuple = info.tuple_size == 0 ? 1 : info.tuple_size;
        for (uint32_t k = 0; k < tuple; ++k) {
          auto* box = number_box(info, this);
          connect(box, &QDoubleSpinBox::valueChanged, this, &ParamField::edited);
          layout->addWidget(box);
          make_compact(box);
          numbers_.push_back(box);
        }
        editor_ = numbers_.front();
        return;
      }
      auto* line = new QLineEdit(this);
      line->setPlaceholderText(info.tuple_size > 1 ? "[[a, b, ...], ...]" : "[a, b, ...]");
      connect(line, &QLineEdit::textEdited, this, &ParamField::edited);
      editor_ = line;
      break;
    }
    case LIVE_PARAM_STRING_LIST:
    default: {
      auto* line = new QLineEdit(this);
      line->setPlaceholderText("a, b, ...");
      connect(line, &QLineEdit::textEdited, this, &ParamField::edited);
      editor_ = line;
      break;
    }
  }
  layout->addWidget(editor_);
  make_compact(editor_);
}

void ParamField::set_value(const ParamSet::Value& value) {
  const QSignalBlocker block(this);
  switch (info_.type) {
    case LIVE_PARAM_BOOL:
      static_cast<QCheckBox*>(editor_)->setChecked(value.number != 0.0);
      return;
    case LIVE_PARAM_INT:
      static_cast<QSpinBox*>(editor_)->setValue(static_cast<int>(std::lround(value.number)));
      return;
    case LIVE_PARAM_FLOAT:
      static_cast<QDoubleSpinBox*>(editor_)->setValue(value.number);
      return;
    case LIVE_PARAM_CHOICE:
      static_cast<QComboBox*>(editor_)->setCurrentText(QString::fromStdString(value.text));
      return;
    case LIVE_PARAM_STRING:
      if (auto* box = qobject_cast<QComboBox*>(editor_))
        box->setCurrentText(QString::fromStdString(value.text));
      else
        static_cast<QLineEdit*>(editor_)->setText(QString::fromStdString(value.text));
      return;
    case LIVE_PARAM_FLOAT_ARRAY:
      if (!numbers_.empty()) {
        for (size_t k = 0; k < numbers_.size(); ++k)
          static_cast<QDoubleSpinBox*>(numbers_[k])
              ->setValue(k < value.numbers.size() ? value.numbers[k] : 0.0);
      } else {
        static_cast<QLineEdit*>(editor_)->setText(
            format_number_list(value.numbers, info_.tuple_size));
      }
      return;
    default: {
      QStringList texts;
      for (const std::string& text : value.texts)
        texts << QString::fromStdString(text);
      static_cast<QLineEdit*>(editor_)->setText(texts.join(", "));
      return;
    }
  }
}

bool ParamField::read(ParamSet::Value& value, QString* error) const {
  value.id = info_.id;
  value.type = info_.type;
  switch (info_.type) {
    case LIVE_PARAM_BOOL:
      value.number = static_cast<QCheckBox*>(editor_)->isChecked() ? 1.0 : 0.0;
      return true;
    case LIVE_PARAM_INT:
      value.number = static_cast<QSpinBox*>(editor_)->value();
      return true;
    case LIVE_PARAM_FLOAT:
      value.number = static_cast<QDoubleSpinBox*>(editor_)->value();
      return true;
    case LIVE_PARAM_CHOICE:
      value.text = static_cast<QComboBox*>(editor_)->currentText().toStdString();
      return true;
    case LIVE_PARAM_STRING:
      if (auto* box = qobject_cast<QComboBox*>(editor_))
        value.text = box->currentText().toStdString();
      else
        value.text = static_cast<QLineEdit*>(editor_)->text().toStdString();
      return true;
    case LIVE_PARAM_FLOAT_ARRAY: {
      value.numbers.clear();
      if (!numbers_.empty()) {
        for (QWidget* box : numbers_)
          value.numbers.push_back(static_cast<QDoubleSpinBox*>(box)->value());
        return true;
      }
      const QString text = static_cast<QLineEdit*>(editor_)->text();
      if (!parse_number_list(text, value.numbers)) {
        if (error != nullptr)
          *error = QString("params.%1: expected numbers such as [1, 2, 3], found \"%2\"")
                       .arg(text_of(info_.id), text);
        return false;
      }
      return true;
    }
    default: {
      value.texts.clear();
      const QStringList parts =
          static_cast<QLineEdit*>(editor_)->text().split(',', Qt::SkipEmptyParts);
      for (const QString& part : parts)
        if (!part.trimmed().isEmpty()) value.texts.push_back(part.trimmed().toStdString());
      return true;
    }
  }
}

ParamEditor::ParamEditor(QWidget* parent) : QWidget(parent) {
  form_ = new QFormLayout(this);
  form_->setContentsMargins(0, 0, 0, 0);
  // A row too wide for the dock puts its field under its label rather than cutting either.
  form_->setRowWrapPolicy(QFormLayout::WrapLongRows);
}

void ParamEditor::set_descriptor(const live_mcm_descriptor* descriptor,
                                 const ParamContext& context) {
  while (form_->rowCount() > 0)
    form_->removeRow(0);
  fields_.clear();
  descriptor_ = descriptor;
  if (descriptor == nullptr) return;
  for (uint32_t i = 0; i < descriptor->param_count; ++i) {
    const live_param_info& info = descriptor->params[i];
    auto* field = new ParamField(info, context, this);
    field->setObjectName(QString("param_") + info.id);
    connect(field, &ParamField::edited, this, &ParamEditor::edited);
    QString label = text_of(info.name);
    if (info.flags & LIVE_PARAM_FLAG_REQUIRED) label += " *";
    form_->addRow(label, field);
    fields_.push_back(field);
  }
  set_values(ParamSet::defaults(*descriptor));
}

void ParamEditor::set_values(const ParamSet& values) {
  for (ParamField* field : fields_) {
    if (const ParamSet::Value* value = values.find(field->info().id)) field->set_value(*value);
  }
}

bool ParamEditor::read(ParamSet& values, QString* error) const {
  if (descriptor_ == nullptr) {
    values = ParamSet();
    return true;
  }
  values = ParamSet::defaults(*descriptor_);
  for (ParamField* field : fields_) {
    ParamSet::Value* value = values.find(field->info().id);
    if (value == nullptr || !field->read(*value, error)) return false;
  }
  return true;
}

ParamField* ParamEditor::field(const QString& id) const {
  for (ParamField* field : fields_)
    if (text_of(field->info().id) == id) return field;
  return nullptr;
}

}  // namespace live::studio
