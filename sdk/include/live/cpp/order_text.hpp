// LIVE SDK, C++ layer: order text as the host and every decision unit treat it.
//
// Header-only, C++17. The host normalises orders with normalize_order() before it hands them to
// a unit (beside the text as written), and a unit normalises its patterns with the same function,
// so that both sides agree byte for byte. The messages below are the ones both shipped units
// give, so that swapping one for the other changes no word.
#ifndef LIVE_CPP_ORDER_TEXT_HPP
#define LIVE_CPP_ORDER_TEXT_HPP

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

namespace live::sdk {

inline bool is_order_space(char c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

inline char ascii_lower(char c) {
  return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
}

// Trimmed, ASCII letters in lower case, each run of white space one space, final '.', '!' and
// spaces dropped: "Walk to the  Red Box." is "walk to the red box". Normalising twice changes
// nothing. With `origins`, origins[i] is the byte of `text` that output byte i comes from (for
// a space, the first byte of its run), so that a part of the normalised text can be mapped back
// to the text as written.
inline std::string normalize_order(std::string_view text, std::vector<size_t>* origins = nullptr) {
  std::string out;
  out.reserve(text.size());
  if (origins != nullptr) origins->clear();
  size_t space_at = std::string_view::npos;  // where the pending run of white space began
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (is_order_space(c)) {
      if (space_at == std::string_view::npos && !out.empty()) space_at = i;
      continue;
    }
    if (space_at != std::string_view::npos) {
      out += ' ';
      if (origins != nullptr) origins->push_back(space_at);
      space_at = std::string_view::npos;
    }
    out += ascii_lower(c);
    if (origins != nullptr) origins->push_back(i);
  }
  while (!out.empty() && (out.back() == '.' || out.back() == '!' || out.back() == ' ')) {
    out.pop_back();
    if (origins != nullptr) origins->pop_back();
  }
  return out;
}

// The written text behind the part [begin, end) of its normalised form, from the origins
// normalize_order() gave: match a pattern on the normalised form, then read what a placeholder
// took as the user wrote it ("Head", not "head"). Empty for an empty part.
inline std::string_view written_part(std::string_view text, const std::vector<size_t>& origins,
                                     size_t begin, size_t end) {
  end = std::min(end, origins.size());
  if (begin >= end) return {};
  return text.substr(origins[begin], origins[end - 1] + 1 - origins[begin]);
}

// A text for a message: quoted, its white space shown as single spaces, and when longer than
// `max_bytes`, cut at a character boundary with its length given:
// "walk to the red box" or "[{"mcm": "pose", ..." (120034 bytes).
inline std::string quote_for_message(std::string_view text, size_t max_bytes = 80) {
  std::string shown;
  bool space = false;
  size_t i = 0;
  for (; i < text.size() && shown.size() < max_bytes; ++i) {
    const char c = text[i];
    if (is_order_space(c)) {
      space = !shown.empty();
      continue;
    }
    if (space) shown += ' ';
    space = false;
    shown += c;
  }
  while (i < text.size() && is_order_space(text[i]))
    ++i;
  if (i < text.size()) {
    // Never end inside a UTF-8 sequence: drop continuation bytes and the lead byte before them.
    while (!shown.empty() && (static_cast<unsigned char>(shown.back()) & 0xC0) == 0x80)
      shown.pop_back();
    if (!shown.empty() && (static_cast<unsigned char>(shown.back()) & 0x80) != 0) shown.pop_back();
    return "\"" + shown + "...\" (" + std::to_string(text.size()) + " bytes)";
  }
  return "\"" + shown + "\"";
}

// The line and column (both from 1; columns in code points) of byte `offset` of `text`. A line
// ends at "\n", "\r\n" or "\r".
struct TextPlace {
  uint32_t line = 1;
  uint32_t column = 1;
};
inline TextPlace place_in_text(std::string_view text, size_t offset) {
  TextPlace place;
  offset = std::min(offset, text.size());
  for (size_t i = 0; i < offset; ++i) {
    const char c = text[i];
    if (c == '\n' || (c == '\r' && (i + 1 >= text.size() || text[i + 1] != '\n'))) {
      ++place.line;
      place.column = 1;
    } else if (c != '\r' && (static_cast<unsigned char>(c) & 0xC0) != 0x80) {
      ++place.column;
    }
  }
  return place;
}

// Levenshtein distance between two normalised names, with a cap: above `cap` it returns cap + 1
// without finishing (a suggestion only needs to know "close or not").
inline size_t name_distance(std::string_view a, std::string_view b, size_t cap) {
  if (a.size() > b.size()) std::swap(a, b);
  if (b.size() - a.size() > cap) return cap + 1;
  std::vector<size_t> row(a.size() + 1);
  for (size_t i = 0; i <= a.size(); ++i)
    row[i] = i;
  for (size_t j = 1; j <= b.size(); ++j) {
    size_t diagonal = row[0];
    row[0] = j;
    size_t best = row[0];
    for (size_t i = 1; i <= a.size(); ++i) {
      const size_t above = row[i];
      row[i] = std::min({row[i] + 1, row[i - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
      best = std::min(best, row[i]);
    }
    if (best > cap) return cap + 1;
  }
  return row[a.size()];
}

// Whether `part` is one or more whole words of `whole` ("box" of "red box").
inline bool holds_words(std::string_view whole, std::string_view part) {
  if (part.empty() || part.size() >= whole.size()) return false;
  for (size_t at = whole.find(part); at != std::string_view::npos; at = whole.find(part, at + 1)) {
    const bool starts = at == 0 || whole[at - 1] == ' ';
    const bool ends = at + part.size() == whole.size() || whole[at + part.size()] == ' ';
    if (starts && ends) return true;
  }
  return false;
}

// Whether the two names share a word of three letters or more ("blue box", "red box").
inline bool share_a_word(std::string_view a, std::string_view b) {
  for (size_t begin = 0; begin < a.size();) {
    size_t end = a.find(' ', begin);
    if (end == std::string_view::npos) end = a.size();
    const std::string_view word = a.substr(begin, end - begin);
    if (word.size() >= 3 && (holds_words(b, word) || b == word)) return true;
    begin = end + 1;
  }
  return false;
}

// The index of the candidate closest to `name`, or -1 when none is close: a few letters apart
// (a typo: at most a third of the longer name, at least 2), or sharing a word ("box" or
// "blue box" for "red box"; a typo wins over a shared word). Compared normalised, so case and
// spacing never count.
inline int closest_name(std::string_view name, const std::vector<std::string>& candidates) {
  constexpr size_t kSharedWord = std::numeric_limits<size_t>::max();  // after every typo
  const std::string wanted = normalize_order(name);
  int best = -1;
  size_t best_distance = 0;
  for (size_t i = 0; i < candidates.size(); ++i) {
    const std::string candidate = normalize_order(candidates[i]);
    const size_t longer = std::max(wanted.size(), candidate.size());
    const size_t cap = std::max<size_t>(2, longer / 3);
    size_t distance = name_distance(wanted, candidate, cap);
    if (distance > cap) {
      if (!share_a_word(wanted, candidate)) continue;
      distance = kSharedWord;
    }
    if (best < 0 || distance < best_distance) {
      best = static_cast<int>(i);
      best_distance = distance;
    }
  }
  return best;
}

// What a unit answers to an order naming an object the scene does not have: the scene's objects
// and the closest one. Words the order wrote go through quote_for_message(), so a 100 KB order
// gives a short message.
//   expected an object of the scene (stand, red box, chair), found "red bx": did you mean
//   "red box"?
inline std::string unknown_object_message(std::string_view name,
                                          const std::vector<std::string>& objects) {
  constexpr size_t kListed = 20;
  std::string list;
  for (size_t i = 0; i < objects.size() && i < kListed; ++i) {
    if (i > 0) list += ", ";
    list += objects[i];
  }
  if (objects.size() > kListed)
    list += " and " + std::to_string(objects.size() - kListed) + " more";
  std::string message = objects.empty()
                            ? std::string("expected an object of the scene (it has none)")
                            : "expected an object of the scene (" + list + ")";
  message += ", found " + quote_for_message(name);
  const int closest = closest_name(name, objects);
  if (closest >= 0) message += ": did you mean \"" + objects[static_cast<size_t>(closest)] + "\"?";
  return message;
}

}  // namespace live::sdk

#endif  // LIVE_CPP_ORDER_TEXT_HPP
