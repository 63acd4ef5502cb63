// JSON read strictly: the keys of each object tracked while nlohmann parses, a repeat refused
// with its JSON pointer and line.

#include "apogee/io/strict_json.hpp"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <utility>
#include <vector>

#include <fmt/format.h>

namespace apogee {

using nlohmann::ordered_json;

DuplicateJsonKey::DuplicateJsonKey(std::string pointer, std::string key, std::size_t line)
    : std::runtime_error(fmt::format("duplicate key at {} (line {})", pointer, line)),
      pointer_(std::move(pointer)),
      key_(std::move(key)),
      line_(line) {}

std::string json_pointer_token(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

namespace {

//! An iterator over the text that records how far nlohmann's lexer has read (it reads one
//! character at a time, and has read a key's closing quote when it reports the key).
class ReadingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  ReadingIterator(const char* at, const char** reached) : at_(at), reached_(reached) {}
  reference operator*() const { return *at_; }
  ReadingIterator& operator++() {
    *reached_ = ++at_;
    return *this;
  }
  ReadingIterator operator++(int) {
    ReadingIterator before = *this;
    ++*this;
    return before;
  }
  bool operator==(const ReadingIterator& other) const { return at_ == other.at_; }
  bool operator!=(const ReadingIterator& other) const { return at_ != other.at_; }

 private:
  const char* at_;
  const char** reached_;
};

//! The path of keys and indices where the parser is, and the keys seen in each open object.
class KeyTracker {
 public:
  KeyTracker(std::string_view text, const char* const* reached) : text_(text), reached_(reached) {}

  void on_event(ordered_json::parse_event_t event, const ordered_json& parsed) {
    using E = ordered_json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start: {
        std::string name = element_name();
        stack_.push_back({event == E::array_start, -1, {}, std::move(name)});
        break;
      }
      case E::object_end:
      case E::array_end:
        stack_.pop_back();
        break;
      case E::key:
        on_key(parsed.get<std::string>());
        break;
      case E::value:
        if (!stack_.empty() && stack_.back().is_array)
          ++stack_.back().index;
        break;
    }
  }

 private:
  struct Frame {
    bool is_array;
    long index;
    std::vector<std::string> keys;
    std::string name;  // this container's key or index in its parent
  };

  void on_key(std::string key) {
    pending_key_ = std::move(key);
    auto& keys = stack_.back().keys;
    if (std::find(keys.begin(), keys.end(), pending_key_) != keys.end()) {
      const auto read = static_cast<std::size_t>(*reached_ - text_.data());
      const std::string_view before = text_.substr(0, std::min(read, text_.size()));
      const auto line =
          1 + static_cast<std::size_t>(std::count(before.begin(), before.end(), '\n'));
      throw DuplicateJsonKey(pointer(pending_key_), pending_key_, line);
    }
    keys.push_back(pending_key_);
  }
  std::string pointer(const std::string& leaf) const {
    std::string p;
    for (std::size_t i = 1; i < stack_.size(); ++i) {
      p += '/';
      p += json_pointer_token(stack_[i].name);
    }
    p += '/';
    p += json_pointer_token(leaf);
    return p;
  }
  std::string element_name() {
    if (stack_.empty())
      return "";
    Frame& top = stack_.back();
    if (top.is_array)
      return std::to_string(++top.index);
    return pending_key_;
  }

  std::string_view text_;
  const char* const* reached_;
  std::vector<Frame> stack_;
  std::string pending_key_;
};

}  // namespace

ordered_json parse_json_unique_keys(std::string_view text,
                                    const ordered_json::parser_callback_t& also) {
  const char* reached = text.data();
  KeyTracker keys(text, &reached);
  const ordered_json::parser_callback_t callback = [&](int depth, ordered_json::parse_event_t event,
                                                       ordered_json& parsed) {
    const bool keep = !also || also(depth, event, parsed);
    keys.on_event(event, parsed);
    return keep;
  };
  return ordered_json::parse(ReadingIterator(text.data(), &reached),
                             ReadingIterator(text.data() + text.size(), &reached), callback);
}

}  // namespace apogee
