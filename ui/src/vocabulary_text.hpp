#pragma once
// The session's vocabulary (common/vocabulary.hpp) as the console shows it.
#include <QString>
#include <string_view>

#include "sabci/common/vocabulary.hpp"

namespace sabci::ui {

inline QString text(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<qsizetype>(s.size())); }
template <class T>
QString nameText(const T& v) {
  return text(name(v));
}

}  // namespace sabci::ui
